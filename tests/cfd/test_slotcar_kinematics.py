"""Slot-car kinematics in the CFD frame: the fin's angle of attack against the knife edge."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from nhswim.cfd.slotcar.geometry import (
    FinMotion,
    RotationState,
    SlotCarGeometry,
    angle_of_attack,
    strouhal_numbers,
    zero_aoa_location,
)


def _knife_edge_theta(geo, a, speed, t_end):
    """theta(t) of the low-order model's constraint at mid body 2 (written in the model's form).

    xdot1 sin(theta + phi) + thetadot (l1 cos phi + l2) + l2 phidot = 0, with
    l1 = L1/2, l2 = L2/2, xdot1 the swimming speed.
    """
    l1, l2 = geo.L1 / 2, geo.L2 / 2
    w = 2 * math.pi

    def rhs(t, y):
        phi, phid = a * math.sin(w * t), a * w * math.cos(w * t)
        return [-(speed(t) * math.sin(y[0] + phi) + l2 * phid) / (l1 * math.cos(phi) + l2)]

    return solve_ivp(rhs, (0, t_end), [0.05], rtol=1e-12, atol=1e-14, dense_output=True)


def test_knife_edge_motion_has_zero_aoa_at_mid_body_2():
    geo = SlotCarGeometry()
    a = 0.3
    speed = lambda t: 0.3 + 0.05 * math.sin(2 * math.pi * t + 0.4)  # noqa: E731
    sol = _knife_edge_theta(geo, a, speed, 2.0)
    rot = RotationState()
    fin = FinMotion(geo, rot, a, 1.0)
    worst_alpha, worst_lnh = 0.0, 0.0
    for t in np.linspace(0.05, 2.0, 97):
        th = float(sol.sol(t)[0])
        om = float(_rhs_value(sol, geo, a, speed, t))
        rot.theta, rot.omega = th, om
        k = fin.kinematics(t)
        alpha = angle_of_attack(k, speed(t), np.array([geo.L2 / 2]))[0]
        worst_alpha = max(worst_alpha, abs(alpha))
        lnh = zero_aoa_location(k, speed(t))
        if math.isfinite(lnh):
            worst_lnh = max(worst_lnh, abs(lnh - geo.L2 / 2))
    assert worst_alpha < 1e-9
    assert worst_lnh < 1e-8


def _rhs_value(sol, geo, a, speed, t):
    l1, l2 = geo.L1 / 2, geo.L2 / 2
    w = 2 * math.pi
    phi, phid = a * math.sin(w * t), a * w * math.cos(w * t)
    th = float(sol.sol(t)[0])
    return -(speed(t) * math.sin(th + phi) + l2 * phid) / (l1 * math.cos(phi) + l2)


def test_aoa_of_a_straight_tow_and_a_pure_heave():
    geo = SlotCarGeometry()
    rot = RotationState()
    fin = FinMotion(geo, rot, 0.0, 1.0)  # no stroke, no rotation: towed straight
    s = np.linspace(0, geo.L2, 5)
    assert np.allclose(angle_of_attack(fin.kinematics(0.3), 0.5, s), 0.0, atol=1e-15)
    # body 1 turning at omega about the anchor with U = 0: the joint moves normal to
    # the chord at (L1/2) omega; every point of body 2 gains s omega: alpha = +-90 deg
    rot.omega = 1.0
    k = fin.kinematics(0.0)
    alpha = angle_of_attack(k, 0.0, np.array([0.1]))[0]
    assert abs(abs(alpha) - math.pi / 2) < 1e-12
    assert zero_aoa_location(k, 0.0) == pytest.approx(-geo.L1 / 2)


def test_fin_body_follows_body_2():
    geo = SlotCarGeometry(fin_length=0.5, fin_leading_edge=0.5)
    rot = RotationState(theta=0.1)
    fin = FinMotion(geo, rot, 0.2, 1.0)
    body = fin.fin()
    t = 0.25  # phi = a
    e2 = np.array([math.cos(0.3), math.sin(0.3)])
    hinge = geo.L1 / 2 * np.array([math.cos(0.1), math.sin(0.1)])
    le = hinge + geo.fin_start * e2
    te = hinge + (geo.fin_start + geo.fin_chord) * e2
    d = body.sdf(np.array([le[0], te[0]]), np.array([le[1], te[1]]), t)
    assert np.all(np.abs(d) < 2e-4)
    mid = hinge + (geo.fin_start + 0.3 * geo.fin_chord) * e2
    assert body.sdf(np.array([mid[0]]), np.array([mid[1]]), t)[0] < -0.009


def test_geometry_validation_and_strouhal():
    with pytest.raises(ValueError, match="fin must end on body 2"):
        SlotCarGeometry(fin_length=0.6, fin_leading_edge=0.5)
    with pytest.raises(ValueError, match="mass"):
        SlotCarGeometry(mass=0.0)
    st = strouhal_numbers(1.0, 0.3, 0.5, 1 / 3)
    assert st["St"] == pytest.approx(2 * math.sin(0.3) / 3 / 0.5)
    assert st["St_fixed_Am"] == pytest.approx(2 * math.sin(0.2) / 3 / 0.5)
