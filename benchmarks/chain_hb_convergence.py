"""Convergence of a chain swimmer's harmonic balance with the number of harmonics H.

For three chains (the built-in ``three-link`` slot chain, the slot car
written as a chain, and a free two-link swimmer whose biased joint turns it),
the balance with H harmonics is compared with the collocation orbit of
:func:`nhswim.steady.chain_orbit` on its default mesh (40 elements of degree
4) and on a finer one (80 elements of degree 6). Errors: the mean speed's
(absolute, m/s), the heading change per stroke's (rad), and the largest
difference of the reduced states on 64 regular times of the stroke (in
their own units: rad, m/s).

Run: ``python benchmarks/chain_hb_convergence.py`` (under a minute). Prints
the table as reStructuredText.
"""

from __future__ import annotations

import argparse

import numpy as np
import pandas as pd

from nhswim import Params, harmonic_balance
from nhswim.model import (
    ChainModel,
    ChainSpec,
    Fin,
    Joint,
    Link,
    LinkDrag,
    load_swimmer,
    slot_car_spec,
)
from nhswim.steady import chain_orbit

HARMONICS = (1, 2, 3, 4, 6, 8, 12)
TIMES = 64


def turning() -> ChainModel:
    """A free head whose tail swings about a 0.2 rad bias: it swims in a circle."""
    return ChainModel(
        ChainSpec(
            links=[Link(0.667, 5.0, 1.25), Link(0.333, 0.1, 0.002)],
            joints=[Joint(amplitude=0.3, bias=0.2)],
            fins=[Fin(1)],
            drags=[LinkDrag(0, 1.0, 1.5, "axial", rotational=0.5)],
            head="free",
            name="turning",
        )
    )


def chains() -> dict[str, ChainModel]:
    return {
        "three-link": ChainModel(load_swimmer("three-link")),
        "slotcar": ChainModel(slot_car_spec(Params.table1())),
        "turning": turning(),
    }


def state_error(hb, orbit) -> float:
    frame = orbit.sample(TIMES)
    Z = hb.states(frame["t"].to_numpy())
    return max(float(np.max(np.abs(frame[n].to_numpy() - Z[i]))) for i, n in enumerate(hb.names))


def convergence_table(harmonics=HARMONICS) -> pd.DataFrame:
    rows = []
    for name, model in chains().items():
        default = chain_orbit(model)
        fine = chain_orbit(model, elements=80, degree=6, initial=None)
        prev = None
        for H in harmonics:
            hb = harmonic_balance(model, H, initial=prev)
            prev = hb
            rows.append(
                {
                    "swimmer": name,
                    "H": H,
                    "N": hb.samples,
                    "mean_speed": hb.mean_speed,
                    "speed_err": abs(hb.mean_speed - default.mean_speed),
                    "delta_err": abs(hb.heading_change - default.heading_change),
                    "state_err": state_error(hb, default),
                    "speed_err_fine": abs(hb.mean_speed - fine.mean_speed),
                    "state_err_fine": state_error(hb, fine),
                    "iterations": hb.iterations,
                    "solver": hb.solver,
                }
            )
    return pd.DataFrame(rows)


def rst(table: pd.DataFrame) -> str:
    cols = [
        ("swimmer", "swimmer", "{}"),
        ("H", "H", "{}"),
        ("N", "N", "{}"),
        ("mean_speed", "mean speed [m/s]", "{:.6f}"),
        ("speed_err", "speed err", "{:.1e}"),
        ("delta_err", "Delta err [rad]", "{:.1e}"),
        ("state_err", "state err", "{:.1e}"),
        ("speed_err_fine", "speed err (fine)", "{:.1e}"),
        ("state_err_fine", "state err (fine)", "{:.1e}"),
    ]
    cells = [[fmt.format(r[c]) for c, _, fmt in cols] for r in table.to_dict("records")]
    widths = [max(len(h), *(len(row[i]) for row in cells)) for i, (_, h, _) in enumerate(cols)]
    rule = "  ".join("=" * w for w in widths)
    head = "  ".join(h.ljust(w) for (_, h, _), w in zip(cols, widths, strict=True))
    lines = [rule, head.rstrip(), rule]
    lines += [
        "  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip() for row in cells
    ]
    lines.append(rule)
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=None, help="also write the table to this CSV file")
    args = parser.parse_args(argv)
    table = convergence_table()
    if args.out:
        table.to_csv(args.out, index=False)
    print(rst(table))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
