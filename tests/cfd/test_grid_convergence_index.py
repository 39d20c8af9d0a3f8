"""Observed order, Richardson extrapolation and GCI (``grid_convergence_index``)."""

from __future__ import annotations

import math

import pytest

from nhswim.cfd import grid_convergence_index


@pytest.mark.parametrize("p", [0.8, 1.0, 1.5, 2.0, 3.0])
@pytest.mark.parametrize("h", [(0.01, 0.02, 0.04), (0.01, 0.014, 0.025), (1.0, 1.5, 1.8)])
def test_an_exact_power_law_gives_its_order_and_limit(p, h):
    # f(h) = f0 + C h^p is the model the method assumes: it must come back exactly
    f0, c = 0.25, -0.7 / h[2] ** p
    g = grid_convergence_index([f0 + c * x**p for x in h], h)
    assert g["monotone"] is True
    assert g["order"] == pytest.approx(p, rel=1e-10)
    assert g["extrapolated"] == pytest.approx(f0, rel=1e-10)
    f1 = f0 + c * h[0] ** p
    # the index is the safety factor times the fine grid's true relative error
    assert g["gci_fine"] == pytest.approx(1.25 * abs(f1 - f0) / abs(f1), rel=1e-9)
    assert g["r21"] == pytest.approx(h[1] / h[0]) and g["r32"] == pytest.approx(h[2] / h[1])


def test_the_asymptotic_ratio_is_one_when_the_errors_are_small():
    h = (0.001, 0.002, 0.004)
    g = grid_convergence_index([1.0 + 0.01 * x**2 for x in h], h)
    assert g["asymptotic"] == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize(
    "values",
    [
        (0.171, 0.092, 0.023),  # changes that grow with refinement
        (1.0, 1.1, 1.05),  # oscillating
        (1.0, 1.1, 1.1),  # the coarse pair agrees, the fine pair not
    ],
)
def test_no_order_without_monotone_shrinking_changes(values):
    g = grid_convergence_index(values, (1.0, 2.0, 4.0))
    assert g["monotone"] is False
    assert all(math.isnan(g[k]) for k in ("order", "extrapolated", "gci_fine", "asymptotic"))
    assert g["change_fine"] == pytest.approx(abs(values[1] - values[0]) / values[0])


def test_three_equal_values_are_converged():
    g = grid_convergence_index((0.5, 0.5, 0.5), (1.0, 2.0, 4.0))
    assert g["monotone"] is True and g["extrapolated"] == 0.5 and g["gci_fine"] == 0.0


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"values": (1.0, 2.0), "spacings": (1.0, 2.0, 3.0)}, "three entries"),
        ({"values": (1.0, math.nan, 2.0), "spacings": (1.0, 2.0, 3.0)}, "values"),
        ({"values": (1.0, 2.0, 3.0), "spacings": (2.0, 1.0, 3.0)}, "spacings"),
        ({"values": (1.0, 2.0, 3.0), "spacings": (0.0, 1.0, 3.0)}, "spacings"),
        ({"values": (1.0, 2.0, 3.0), "spacings": (1.0, 2.0, 3.0), "safety": 0.5}, "safety"),
    ],
)
def test_bad_input_is_refused_by_name(kwargs, field):
    with pytest.raises(ValueError, match=field):
        grid_convergence_index(**kwargs)
