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


# ------------------------------------ the collocation's periodic recursion
def _cyclic_reference(M, c):
    """The periodic solution of x_{k+1} = M_k x_k + c_k (x_K = x_0) from one
    dense solve of the whole cyclic block system: an independent algorithm."""
    K, m, _ = M.shape
    A = np.eye(K * m)
    for k in range(K):
        j = (k + 1) % K
        A[j * m : (j + 1) * m, k * m : (k + 1) * m] -= M[k]
    rhs = np.zeros(K * m)
    for k in range(K):
        j = (k + 1) % K
        rhs[j * m : (j + 1) * m] += c[k]
    return np.linalg.solve(A, rhs).reshape(K, m)


@pytest.mark.parametrize("m", [2, 3])
@pytest.mark.parametrize("with_c", [True, False])
def test_periodic_recursion_against_the_cyclic_system(m, with_c):
    # the 2-state path runs on Python floats, the others on arrays: both must
    # give the monodromy M_{K-1} ... M_0 and the periodic solution
    from functools import reduce

    from nhswim.steady._collocation import _periodic_recursion

    rng = np.random.default_rng(7 + m)
    K = 6
    M = 0.6 * rng.standard_normal((K, m, m))
    c = rng.standard_normal((K, m)) if with_c else None
    P, x = _periodic_recursion(M, c)
    P_ref = reduce(lambda acc, Mk: Mk @ acc, M, np.eye(m))
    np.testing.assert_allclose(P, P_ref, rtol=0, atol=1e-13)
    if not with_c:
        assert x is None
        return
    np.testing.assert_allclose(x, _cyclic_reference(M, c), rtol=0, atol=1e-12)


def test_periodic_recursion_refuses_a_unit_multiplier():
    from nhswim.steady._collocation import _periodic_recursion

    # every M_k the identity: P = I and I - P is singular
    M = np.tile(np.eye(2), (4, 1, 1))
    with pytest.raises(np.linalg.LinAlgError, match="singular"):
        _periodic_recursion(M, np.ones((4, 2)))


# ------------------------------------------------ the real-vector argument
def test_real_vector_accepts_numbers_and_names_the_bad_entry():
    from nhswim.steady._arguments import real_vector

    # arrays of ints and floats, lists, tuples and nested lists flatten to floats
    np.testing.assert_array_equal(real_vector("a", np.array([1, 2])), [1.0, 2.0])
    assert real_vector("a", np.array([1, 2])).dtype == np.float64
    np.testing.assert_array_equal(real_vector("a", [0.5, 2]), [0.5, 2.0])
    np.testing.assert_array_equal(real_vector("a", ((1.0,), (3,))), [1.0, 3.0])
    np.testing.assert_array_equal(real_vector("a", 0.25), [0.25])
    # refused: strings, bytes, mappings, None (TypeError, the name given)
    for bad in ("0.1", b"0.1", {"a": 1}, None):
        with pytest.raises(TypeError, match=r"^a must be a sequence of real numbers, got "):
            real_vector("a", bad)
    # a non-number entry is named with its index; booleans are not numbers
    with pytest.raises(TypeError, match=r"a\[1\]"):
        real_vector("a", [0.1, "x"])
    with pytest.raises(TypeError, match=r"a\[0\]"):
        real_vector("a", [True, 0.2])
    # the first non-finite entry is named with its index and value
    with pytest.raises(ValueError, match=r"^a: entry 2 = inf is out of range: must be finite$"):
        real_vector("a", [0.1, 0.2, np.inf, np.nan])
    with pytest.raises(ValueError, match=r"^a: entry 0 = nan is out of range"):
        real_vector("a", np.array([np.nan, 1.0]))


# ------------------------------------------- arclength step-size control
def test_arclength_steps_grow_by_half_up_to_max_step_on_a_straight_branch():
    # On the straight branch w = 2 mu the secant predictor is exact, so every
    # correction converges at once and each step is 1.5 times the last, capped
    # at max_step: increments of s (the weighted arclength, sqrt(dw^2 + dmu^2)
    # here) 0.05, 0.075, 0.1125, 0.16875, then 0.2 to the end; the tangent's
    # mu component is 1/sqrt(5) all along and no fold is reported.
    import casadi as ca

    from nhswim.steady import ArclengthSolver

    w, mu, p = ca.SX.sym("w"), ca.SX.sym("mu"), ca.SX.sym("p", 0, 1)
    solver = ArclengthSolver(ca.Function("G", [w, mu, p], [w - 2 * mu]))
    pts, reason = solver.follow(
        (np.array([0.0]), 0.0),
        (np.array([0.02]), 0.01),
        lambda m: m >= 1.0,
        step=0.05,
        min_step=1e-4,
        max_step=0.2,
    )
    assert reason == "reached the end of the parameter range"
    ds = np.diff([q.s for q in pts])
    assert ds[0] == pytest.approx(math.sqrt(5) * 0.01, abs=1e-12)
    np.testing.assert_allclose(ds[1:5], [0.05, 0.075, 0.1125, 0.16875], rtol=0, atol=1e-10)
    np.testing.assert_allclose(ds[5:], 0.2, rtol=0, atol=1e-10)
    # mu passes 1 on the first point past it: 0.01 + (0.05 + ... + 0.2 k) / sqrt(5)
    assert pts[-2].mu < 1.0 <= pts[-1].mu
    assert len(pts) == 2 + 4 + math.ceil(
        (math.sqrt(5) * (1.0 - 0.01) - (0.05 + 0.075 + 0.1125 + 0.16875)) / 0.2
    )
    for q in pts[2:]:
        assert q.w[0] == pytest.approx(2 * q.mu, abs=1e-10)
        assert q.tangent_mu == pytest.approx(1 / math.sqrt(5), abs=1e-12)
        assert q.events == []
