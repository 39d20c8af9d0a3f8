"""Start-up time of the command line and of the package imports, best of N fresh processes.

Usage::

    python benchmarks/startup.py              # best of 5
    python benchmarks/startup.py --repeat 9 --json startup.json

Each command runs in a new interpreter (``sys.executable``), so what is
timed is what a user waits for: interpreter start, imports and, for the
CLI, building the parser. The wall time of the fastest run is reported
(the others include waiting for a core on a busy machine), with the
modules among NumPy, SciPy, pandas, Matplotlib and CasADi that the command
left imported.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

HEAVY = ("numpy", "scipy", "pandas", "matplotlib", "casadi")

#: name -> Python code run with ``python -c``
COMMANDS = {
    "python (bare interpreter)": "pass",
    "import nhswim": "import nhswim",
    "import nhswim.cfd": "import nhswim.cfd",
    "nhswim --version": "from nhswim.cli import main; main(['--version'])",
    "nhswim --help": "from nhswim.cli import main; main(['--help'])",
    "nhswim simulate --help": "from nhswim.cli import main; main(['simulate', '--help'])",
    "nhswim cfd run --help": "from nhswim.cli import main; main(['cfd', 'run', '--help'])",
}


def _probe(code: str) -> str:
    """``code`` followed by a report of the heavy modules it imported (on stderr)."""
    report = (
        "import sys as _s; _s.stderr.write('HEAVY=' + ','.join(m for m in "
        f"{HEAVY!r} if m in _s.modules) + '\\n')"
    )
    return f"try:\n    {code}\nexcept SystemExit:\n    pass\nfinally:\n    {report}\n"


def time_command(code: str, repeat: int) -> dict:
    """Best wall time (s) of ``repeat`` fresh interpreters running ``code``; what it imported."""
    best = float("inf")
    heavy = ""
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = subprocess.run(
            [sys.executable, "-c", _probe(code)], capture_output=True, text=True, check=True
        )
        best = min(best, time.perf_counter() - t0)
        heavy = next(
            (line[6:] for line in out.stderr.splitlines() if line.startswith("HEAVY=")), ""
        )
    return {"best_wall_s": best, "heavy_modules": [m for m in heavy.split(",") if m]}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="fresh processes per command")
    parser.add_argument("--json", metavar="FILE", help="also write the table as JSON")
    args = parser.parse_args(argv)
    if args.repeat < 1:
        parser.error(f"--repeat {args.repeat} is not an integer in [1, inf)")
    rows = {name: time_command(code, args.repeat) for name, code in COMMANDS.items()}
    width = max(map(len, rows))
    print(f"{'command':{width}s}  best of {args.repeat} (s)  heavy modules imported")
    for name, r in rows.items():
        print(f"{name:{width}s}  {r['best_wall_s']:8.3f}         {', '.join(r['heavy_modules'])}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({"repeat": args.repeat, "python": sys.version, "rows": rows}, fh, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
