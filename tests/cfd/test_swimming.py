"""Period analysis of a swimmer's series, on synthetic series with known answers."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from nhswim.cfd.slotcar.geometry import FinMotion, RotationState, SlotCarGeometry
from nhswim.cfd.slotcar.swimming import (
    aoa_snapshots,
    extrapolated_speed,
    period_table,
    phase_resolved,
    steady_state,
    swim_numbers,
)


def _series(n_periods=12, decay=0.5):
    # non-uniform steps; U relaxes to 0.25 like exp(-t/decay); fx = drag excess + 2f oscillation
    rng = np.random.default_rng(3)
    dt = rng.uniform(0.002, 0.006, size=int(n_periods / 0.004) + 10)
    t = np.concatenate([[0.0], np.cumsum(dt)])
    t = t[t <= n_periods + 1e-9]
    u = 0.25 + 0.75 * np.exp(-t / decay) + 0.01 * np.sin(4 * np.pi * t)
    fx = 0.3 * np.exp(-t / decay) + 0.02 * np.cos(4 * np.pi * t)
    theta = 0.07 * np.sin(2 * np.pi * t - 0.3)
    return pd.DataFrame(
        {
            "t": t,
            "U": u,
            "fx": fx,
            "theta": theta,
            "omega": 0.07 * 2 * np.pi * np.cos(2 * np.pi * t - 0.3),
            "F_n": 0.015 * np.sin(2 * np.pi * t),
            "L_NH": 0.16 + 0 * t,
            "L_cp": 0.2
            + 0.05 * np.sin(4 * np.pi * t)
            + np.where(np.abs(np.sin(2 * np.pi * t)) < 0.01, 5.0, 0.0),
        }
    )


def test_period_table_means_and_amplitudes():
    df = _series()
    tab = period_table(df, 1.0)
    assert list(tab["period"]) == list(range(11))  # the last period is incomplete by rounding
    last = tab.iloc[-1]
    k = last["period"]
    exact_u = 0.25 + 0.75 * 0.5 * (math.exp(-k / 0.5) - math.exp(-(k + 1) / 0.5))
    assert last["U_mean"] == pytest.approx(exact_u, abs=1e-6)
    assert last["theta_amplitude"] == pytest.approx(0.07, rel=1e-3)
    assert last["F_n_amplitude"] == pytest.approx(0.015, rel=1e-3)
    assert last["fx_amplitude"] == pytest.approx(0.02, rel=1e-3)
    assert last["L_NH_mean"] == pytest.approx(0.16)
    # L_cp = 0.2 + 0.05 sin(4 pi t) / (weight |F_n| ~ |sin 2 pi t|): the |F_n|-weighted mean
    # of the symmetric oscillation is 0.2, and a spike where F_n ~ 0 barely counts
    assert last["L_cp_mean"] == pytest.approx(0.2, abs=2e-3)
    with pytest.raises(ValueError, match="column"):
        period_table(df.drop(columns="fx"), 1.0)


def test_steady_detection_finds_the_first_qualifying_periods():
    tab = period_table(_series(), 1.0)
    st = steady_state(tab, force_tol=0.05, speed_tol=1e-3, n_periods=2)
    # exact period means of the synthetic series: fx and U relax like exp(-2 t)
    k = np.arange(11)
    decay = 0.5 * (np.exp(-2 * k) - np.exp(-2 * (k + 1)))
    ratio = 0.3 * decay / 0.02
    u = 0.25 + 0.75 * decay
    change = np.abs(np.r_[np.nan, np.diff(u) / u[:-1]])
    ok = (ratio <= 0.05) & (change <= 1e-3)
    first = next(i for i in range(10) if ok[i] and ok[i + 1])
    assert st["steady"] and st["period"] == first
    assert not steady_state(tab.iloc[:3])["steady"]
    # a minimum run length defers the verdict to the first qualifying run that ends after it
    n_min = first + 4
    late = steady_state(tab, force_tol=0.05, speed_tol=1e-3, n_periods=2, min_periods=n_min)
    assert late["steady"] and late["period"] == n_min - 2 and late["min_periods"] == n_min
    assert not steady_state(
        tab, force_tol=0.05, speed_tol=1e-3, n_periods=2, min_periods=len(tab) + 1
    )["steady"]
    with pytest.raises(ValueError, match="min_periods"):
        steady_state(tab, min_periods=0)


def test_phase_resolved_and_numbers():
    df = _series()
    w = phase_resolved(df, 1.0, samples=50)
    assert len(w) == 50 and w["t"].iloc[0] == pytest.approx(10.0)
    n = swim_numbers(0.25, 2.5e-5, 1.0, 0.3, 1.0, 1 / 3)
    assert n["Re_L"] == pytest.approx(1e4)
    assert n["St"] == pytest.approx(2 * math.sin(0.3) / 3 / 0.25)


def test_aoa_snapshots_ten_instants():
    df = _series()
    motion = FinMotion(SlotCarGeometry(), RotationState(), 0.2, 1.0)
    snap = aoa_snapshots(df, motion, 1.0, n=10)
    assert snap["instant"].nunique() == 10 and snap["s"].nunique() == 41
    assert np.all(np.abs(snap["alpha"]) < math.pi)
    assert motion.rotation.theta == 0.0  # state restored


def test_extrapolated_speed_recovers_a_geometric_approach():
    k = np.arange(30)
    tab = pd.DataFrame({"U_mean": 0.12 + 0.5 * 0.9**k})
    ex = extrapolated_speed(tab, spacing=5)
    assert ex["U_s_extrapolated"] == pytest.approx(0.12, rel=1e-10)
    assert ex["ratio"] == pytest.approx(0.9, rel=1e-10)
    gap = 0.5 * 0.9**29
    assert ex["periods_to_1pct"] == pytest.approx(math.log(0.0012 / gap) / math.log(0.9))
    wobbly = pd.DataFrame({"U_mean": 0.12 + 0.01 * (-1.0) ** k})
    assert math.isnan(extrapolated_speed(wobbly, spacing=5)["U_s_extrapolated"])
