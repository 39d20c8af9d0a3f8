"""CFD snapshots follow CF-1.8: time coordinate, cell bounds, units; they hold the solver state.

Independent references: the time series (``series.csv``, written by the run loop
with 17 significant digits) for the exact time and step of each snapshot; the
checkpoint of a separate run stopped at the snapshot's step for the fields; the
analytic Taylor-Green vortex for their values within the scheme's error.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.io import netcdf_file

import nhswim
from nhswim.cfd.runs.cases import taylor_green_exact
from nhswim.cfd.runs.run import read_series, run_case

NU = 0.1
# 16 x 16 cells on the stretched box [0, pi]^2: adaptive steps of about 0.075
OPTS = {"n": 16, "t_end": 0.5, "series_every": 1, "checkpoint_every": 1000}
INTERVAL = 0.2


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cf") / "r"
    run_case("taylor-green-box", folder, progress=False, snapshot_interval=INTERVAL, **OPTS)
    snaps = sorted((folder / "snapshots").glob("snap_*.nc"))
    return folder, read_series(folder), snaps


def _attrs(path):
    with netcdf_file(path, mmap=False) as nc:
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in nc._attributes.items()}


def test_snapshots_land_on_first_step_past_each_output_time(run):
    _, series, snaps = run
    t = series["t"].to_numpy()
    # expected from the series alone: the first step at or past 0.2 and 0.4, and the last
    expected = [int(series["step"][np.argmax(t >= k * INTERVAL)]) for k in (1, 2)]
    expected.append(int(series["step"].iloc[-1]))
    assert [int(_attrs(p)["step"]) for p in snaps] == expected
    for p, req in zip(snaps, (0.2, 0.4, OPTS["t_end"]), strict=True):
        a = _attrs(p)
        row = series[series["step"] == a["step"]].iloc[0]
        assert a["time"] == row["t"]  # exact: a double, not the old float32 attribute
        assert a["requested_time"] == pytest.approx(req, abs=1e-15)
        # taken at the first step at or past the requested time: 0 <= offset < dt
        assert a["time_offset"] == a["time"] - a["requested_time"]
        assert 0.0 <= a["time_offset"] < row["dt"]
    assert _attrs(snaps[-1])["time_offset"] == 0.0  # the last step lands on t_end


def test_several_output_times_in_one_step_write_one_snapshot(tmp_path):
    # an interval shorter than the step: every step writes one snapshot, which records
    # the last output time the step passed (the last step's is the end of the run)
    dt_out = 0.02
    run_case("taylor-green-box", tmp_path / "r", progress=False, snapshot_interval=dt_out, **OPTS)
    series = read_series(tmp_path / "r")
    snaps = sorted((tmp_path / "r" / "snapshots").glob("snap_*.nc"))
    assert len(snaps) == len(series)
    for p, (_, row) in zip(snaps[:-1], series.iterrows(), strict=False):
        a = _attrs(p)
        assert a["step"] == row["step"]
        assert a["requested_time"] == pytest.approx(
            math.floor(row["t"] / dt_out) * dt_out, abs=1e-14
        )
        assert 0.0 <= a["time_offset"] < dt_out


def test_fields_are_the_solver_state_at_the_snapshot(run, tmp_path):
    _, series, snaps = run
    snap = snaps[0]
    step = int(_attrs(snap)["step"])
    # a separate run stopped at that step: its checkpoint is the discrete state
    other = tmp_path / "stopped"
    run_case("taylor-green-box", other, progress=False, max_steps=step, **OPTS)
    meta = json.loads((other / "checkpoints" / "latest.json").read_text())
    assert meta["step"] == step
    with np.load(other / "checkpoints" / meta["file"], allow_pickle=False) as z:
        u, v, p = (np.array(z[k]) for k in ("u", "v", "p"))
    with netcdf_file(snap, mmap=False) as nc:
        got = {k: np.array(nc.variables[k][:]) for k in ("u", "v", "p", "vorticity", "x", "y")}
        t = float(nc.variables["time"][0])
    assert t == meta["t"]
    for k in ("u", "v", "p", "vorticity"):
        assert got[k].shape == (1, 16, 16), k  # (time, y, x)
    # face values averaged to the cell centres, (x, y) arrays transposed to (y, x)
    assert np.array_equal(got["u"][0], (0.5 * (u[1:] + u[:-1])).T)
    assert np.array_equal(got["v"][0], (0.5 * (v[:, 1:] + v[:, :-1])).T)
    assert np.array_equal(got["p"][0], p.T)
    # the analytic vortex at the recorded time, within the scheme's error at 16 cells
    # (measured: 7.8e-3 for u and v, 2.0e-3 for p, 3.3e-2 for the vorticity)
    x, y = np.meshgrid(got["x"], got["y"])
    ue, ve, pe = taylor_green_exact(x, y, t, NU)
    we = 2.0 * np.sin(x) * np.sin(y) * math.exp(-2.0 * NU * t)
    assert np.abs(got["u"][0] - ue).max() < 0.015
    assert np.abs(got["v"][0] - ve).max() < 0.015
    pc = got["p"][0] - got["p"][0].mean()  # pressure up to a constant in the closed box
    assert np.abs(pc - (pe - pe.mean())).max() < 0.005
    assert np.abs(got["vorticity"][0] - we).max() < 0.06
    assert np.abs(we).max() > 1.5  # a field to compare, not zeros


def test_xarray_reads_time_coordinates_bounds_and_units(run):
    xr = pytest.importorskip("xarray", reason="xarray not installed (a test extra)")
    _, series, snaps = run
    ds = xr.open_dataset(snaps[1])
    try:
        step = int(ds.attrs["step"])
        t_series = float(series.loc[series["step"] == step, "t"].iloc[0])
        # the time coordinate: a float in the nondimensional time unit, not decoded
        assert ds["time"].dims == ("time",) and ds.sizes["time"] == 1
        assert ds["time"].dtype == np.float64
        assert float(ds["time"][0]) == t_series
        assert ds["time"].attrs["units"] == "s"
        # no standard_name "time" / axis "T": CF would then require a reference time
        assert "standard_name" not in ds["time"].attrs and "axis" not in ds["time"].attrs
        assert "L/U" in ds["time"].attrs["long_name"]
        # cell centres and their edges on the stretched box [0, pi]^2
        for name in ("x", "y"):
            c = ds[name].values
            b = ds[f"{name}_bounds"].values
            assert name in ds.coords and ds[name].attrs["units"] == "m"
            assert ds[name].attrs["bounds"] == f"{name}_bounds"
            assert "axis" not in ds[name].attrs  # ParaView would take it for lon/lat
            assert b.shape == (16, 2)
            assert b[0, 0] == 0.0 and b[-1, 1] == pytest.approx(math.pi, abs=1e-14)
            assert np.array_equal(b[1:, 0], b[:-1, 1])  # contiguous cells
            assert np.allclose(c, b.mean(axis=1), rtol=0, atol=1e-15)
            widths = np.diff(b, axis=1)[:, 0]
            assert widths.max() / widths.min() > 1.2  # the stretched grid, not uniform
        units = {"u": "m s-1", "v": "m s-1", "p": "m2 s-2", "vorticity": "s-1"}
        for name, unit in units.items():
            assert ds[name].dims == ("time", "y", "x")
            assert ds[name].attrs["units"] == unit
            assert ds[name].attrs["long_name"]
        assert set(ds.data_vars) == set(units) | {"x_bounds", "y_bounds"}
        assert ds.attrs["Conventions"] == "CF-1.8"
        assert nhswim.__version__ in ds.attrs["source"]
        assert "taylor-green-box" in ds.attrs["title"]
        assert ds.attrs["history"] and "nondimensional" in ds.attrs["comment"]
        # CF bounds: decode_coords="all" makes them coordinates of x and y
        with xr.open_dataset(snaps[1], decode_coords="all") as full:
            assert {"x_bounds", "y_bounds"} <= set(full.coords)
    finally:
        ds.close()
    # the snapshots of a run combine along their time coordinate
    parts = [xr.open_dataset(p) for p in snaps]
    try:
        both = xr.concat(
            parts,
            dim="time",
            data_vars="minimal",
            coords="minimal",
            compat="override",
            join="exact",
        )
        steps = [int(_attrs(p)["step"]) for p in snaps]
        want = [float(series.loc[series["step"] == s, "t"].iloc[0]) for s in steps]
        assert list(both["time"].values) == want
        assert both["u"].shape == (len(snaps), 16, 16)
    finally:
        for part in parts:
            part.close()


def test_body_snapshot_holds_the_solid_fraction(tmp_path):
    # the initial state of the cylinder case, written directly: the solid fraction
    # integrates over the cells (widths from the bounds) to the disc's area pi/4
    from nhswim.cfd.runs.cases import build_case, case_config
    from nhswim.cfd.runs.run import write_snapshot

    solver, s = build_case(case_config("cylinder", resolution=8))
    path = write_snapshot(tmp_path / "snap.nc", solver, s, case="cylinder")
    with netcdf_file(path, mmap=False) as nc:
        chi = nc.variables["solid_fraction"]
        assert chi.dimensions == ("time", "y", "x")
        assert chi.units == b"1" and b"solid fraction" in chi.long_name
        dx = np.diff(nc.variables["x_bounds"][:], axis=1)[:, 0]
        dy = np.diff(nc.variables["y_bounds"][:], axis=1)[:, 0]
        area = float((chi[0] * np.outer(dy, dx)).sum())
        assert "requested_time" not in nc._attributes  # not given: not recorded
    assert area == pytest.approx(math.pi / 4, rel=0.015)  # 0.9 % off at 8 cells per D
