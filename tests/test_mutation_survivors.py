"""Tests for real gaps left by the mutation run of the model half (issue 10 part 9).

``mutmut`` (configured in ``pyproject.toml``, numbers in
docs/verification.rst) let these changes through; each test below fails
on one of them, against a value derived by hand in its comment.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from nhswim import Params, blasius_drag_coefficient
from nhswim.integrate._stroke import periodic_extrema, stroke_peaks

UNIT = dict(rho=1.0, A_f=1.0, nu=1.0, L=1.0)


# ------------------------------------------------------- the drag coefficient
@pytest.mark.parametrize("field", ["k", "rho", "A_f", "nu", "L"])
def test_blasius_refuses_a_zero_input(field):
    # zero is out of range as much as a negative value (mutant: x < 0)
    with pytest.raises(ValueError, match=rf"^{field} = 0.0 is out of range: must be > 0$"):
        blasius_drag_coefficient(**{"k": 1.0, **UNIT, field: 0.0})


def test_blasius_near_the_top_of_the_float_range():
    # k rho = 1e310 overflows, the result 1e10 * 1e300 * 1e-10 = 1e300 does not
    # (ln 1e300 = 690.8 < ln(max float) = 709.8); a wrong log_b sends it to the error
    b = blasius_drag_coefficient(k=1e10, rho=1e300, A_f=1e-10, nu=1.0, L=1.0)
    assert b == pytest.approx(1e300, rel=1e-12)


@pytest.mark.parametrize(
    "inputs, field, decade",
    [
        # k rho = 1e318: the message gives the decade of b, 318
        (dict(k=1e308, rho=1e10), "k", 318),
        # b = 1e10 * 1e200 * sqrt(1e200) = 1e310: rho's factor 1e200 beats nu's 1e100
        (dict(k=1e10, rho=1e200, nu=1e200), "rho", 310),
        # b = 1e300 / sqrt(1e-308) = 1e454: L's factor 1e154 beats the three 1e100
        (dict(k=1e100, rho=1e100, A_f=1e100, L=1e-308), "L", 454),
    ],
)
def test_blasius_overflow_message_names_the_input_and_the_decade(inputs, field, decade):
    with pytest.raises(ValueError, match=rf"^{field} = .* overflows \(about 10\^{decade}\)"):
        blasius_drag_coefficient(**{"k": 1.0, **UNIT, **inputs})


# --------------------------------------------------------- the stroke bound
def test_stroke_bound_of_a_long_head():
    # l1 = 2 l2: the fin arm l1 cos(a) + l2 vanishes at a = acos(-1/2) = 2 pi / 3
    p = Params.table1()
    l2 = p.l2
    assert Params.table1(l1=2 * l2, a=2.09).a == 2.09  # 2.0900 < 2.0944: allowed
    with pytest.raises(ValueError, match=r"^a = 2.1 is out of range: .* must be < 2.0944 rad"):
        Params.table1(l1=2 * l2, a=2.1)
    # the arm counts as vanishing below 1e-9 (l1 + l2): a = acos((arm - l2) / l1)
    # for an arm of 5e-10 (l1 + l2) is refused, for 2e-9 (l1 + l2) allowed
    l1 = 2 * l2
    for frac, refused in ((5e-10, True), (2e-9, False)):
        a = math.acos((frac * (l1 + l2) - l2) / l1)
        if refused:
            with pytest.raises(ValueError, match="vanishes on the stroke"):
                Params.table1(l1=l1, a=a)
        else:
            assert Params.table1(l1=l1, a=a).a == a


# ------------------------------------------------------------ stroke peaks
def test_periodic_extrema_of_three_samples():
    # samples 0, 1, 0: interpolant 1/3 + (2/3) cos(2 pi (s - 1) / 3), whose
    # minimum -1/3 lies between samples (not the smallest sample, 0)
    hi, lo = periodic_extrema([0.0, 1.0, 0.0])
    assert hi == pytest.approx(1.0, abs=1e-14)
    assert lo == pytest.approx(-1.0 / 3.0, abs=1e-12)


def test_periodic_extrema_counts_the_nyquist_cosine_once():
    # (-1)^j on 8 points is cos(pi s): extrema +-1 (counted twice it would be 2 cos)
    hi, lo = periodic_extrema((-1.0) ** np.arange(8))
    assert (hi, lo) == pytest.approx((1.0, -1.0), abs=1e-14)


def test_stroke_peaks_of_a_biased_stroke():
    # theta = -0.1 + 0.2 sin: largest |theta| is 0.3 (at the trough), half the
    # peak-to-peak excursion 0.2
    t = np.arange(64) / 64
    peak, amplitude = stroke_peaks(-0.1 + 0.2 * np.sin(2 * np.pi * t))
    assert peak == pytest.approx(0.3, rel=1e-12)
    assert amplitude == pytest.approx(0.2, rel=1e-12)


# ----------------------------------------------------------- the CFD preset
def test_cfd_matched_preset_is_the_documented_one():
    # body length 2 l1 + 2 l2 = 1, one tail beat per unit time, a massless tail;
    # drag: Blasius 1.328 rho A_f sqrt(nu / L) with rho = 1, A_f = L = l2 and
    # the re3 viscosity nu = 2 (2 l2) sin(a) / 5.1e3 = 2.5944e-5
    p = Params.cfd_matched()
    assert 2 * p.l1 + 2 * p.l2 == pytest.approx(1.0, rel=1e-15) and p.l2 == 0.1665
    assert (p.m1, p.J1, p.m2, p.J2, p.a) == (0.068, 0.003, 0.0, 0.0, 0.2)
    assert p.omega == pytest.approx(2 * math.pi, rel=1e-15)
    nu = 2 * 0.333 * math.sin(0.2) / 5.1e3
    assert nu == pytest.approx(2.5944e-5, rel=1e-4)
    assert p.drag == pytest.approx(1.328 * 0.1665 * math.sqrt(nu / 0.1665), rel=1e-14)


def test_physical_drag_on_a_given_base():
    # every field but drag comes from base; a base that is not a Params is refused
    base = Params.cfd_matched()
    p = Params.with_physical_drag(rho=2.0, A_f=0.1, nu=1e-4, L=0.5, base=base)
    assert (p.m1, p.J1, p.l1, p.omega) == (base.m1, base.J1, base.l1, base.omega)
    assert p.drag == pytest.approx(1.328 * 2.0 * 0.1 * math.sqrt(1e-4 / 0.5), rel=1e-14)
    with pytest.raises(TypeError, match=r"^base must be a nhswim.Params or None, got dict$"):
        Params.with_physical_drag(rho=2.0, A_f=0.1, nu=1e-4, L=0.5, base={"a": 0.1})


# ------------------------------------------------- Floquet integrator cache
def test_floquet_integrator_is_cached_per_tolerance():
    # The monodromy integrator is cached on the model; a second call with
    # other tolerances must build its own (mutant: key = None reused the
    # first). Reference: the multipliers of a fresh model at the tight
    # tolerances. A loose first call must not leak into the tight one.
    from nhswim import SlotCarModel, periodic_orbit
    from nhswim.steady import floquet_multipliers

    fresh = SlotCarModel(Params.table1())
    x0 = periodic_orbit(fresh, elements=10, degree=4, solver="newton").initial_state
    tight, _ = floquet_multipliers(fresh, x0)

    model = SlotCarModel(Params.table1())
    loose, _ = floquet_multipliers(model, x0, rtol=1e-3, atol=1e-3)
    again, _ = floquet_multipliers(model, x0)
    tight, loose, again = (np.sort(np.abs(m)) for m in (tight, loose, again))
    assert np.max(np.abs(loose - tight)) > 1e-8  # the loose call really is different
    np.testing.assert_allclose(again, tight, rtol=0, atol=1e-13)
