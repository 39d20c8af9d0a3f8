"""Run-folder faults: a killed run, corrupt/missing checkpoints, a garbage or unsafe
pointer, an edited config.json (issue 10, part 5).

Each fault is made the way it happens (a real SIGKILL, flipped bytes, a deleted
file, an edit) on the tiny Taylor-Green box of ``test_cfd_run_cli.py``; a resume
that falls back must end bit-identical to an uninterrupted run, and every refusal
must reach the command line as exit status 2 with one line and no traceback.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

import pytest

from nhswim.cfd import CheckpointError
from nhswim.cfd.runs import _runfolder as rf
from nhswim.cfd.runs.run import resume, run_case, run_status

OPTS = {"n": 16, "t_end": 1.0, "checkpoint_every": 7, "series_every": 3}


def _main(argv, capsys):
    """Exit status and captured output of ``nhswim argv``."""
    from nhswim.cli import main

    try:
        code = main(argv)
    except SystemExit as e:
        code = int(e.code)
    return code, capsys.readouterr()


def _refused(argv, capsys, *words):
    """The CLI refuses: exit 2, one line on stderr naming ``words``, no traceback."""
    code, out = _main(argv, capsys)
    assert code == 2, out
    assert out.err.count("\n") == 1 and "Traceback" not in out.err, out.err
    for w in words:
        assert w in out.err, (w, out.err)
    return out.err


@pytest.fixture
def runs(tmp_path):
    """An uninterrupted run ``a`` and a run ``b`` stopped at step 10 (checkpoints 7, 10)."""
    a, b = tmp_path / "a", tmp_path / "b"
    run_case("taylor-green-box", a, progress=False, **OPTS)
    r = run_case("taylor-green-box", b, progress=False, max_steps=10, **OPTS)
    assert r["step"] == 10
    names = sorted(p.name for p in (b / "checkpoints").iterdir())
    assert names == [
        "chk_00000007.npz",
        "chk_00000007.npz.sha256",
        "chk_00000010.npz",
        "chk_00000010.npz.sha256",
        "latest.json",
    ]
    return a, b


def _flip(path):
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF
    path.write_bytes(bytes(data))


# ---- 1. kill -9: status tells a dead run from a live one ------------------------------
def test_killed_run_is_reported_interrupted_and_resumes(tmp_path, capsys):
    f = tmp_path / "k"
    argv = [
        "cfd",
        "run",
        "taylor-green-box",
        str(f),
        "--n",
        "32",
        "--t-end",
        "1000",
        "--checkpoint-every",
        "5",
        "--series-every",
        "5",
    ]
    proc = subprocess.Popen(
        [sys.executable, "-m", "nhswim.cli", *argv],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.time() + 120
        while time.time() < deadline:
            if (f / "checkpoints" / "latest.json").exists() and len(
                list((f / "checkpoints").glob("chk_*.npz"))
            ) >= 2:
                break
            assert proc.poll() is None, "the run ended early"
            time.sleep(0.05)
        st = run_status(f)  # alive: running, and nobody else may write the folder
        assert st["state"] == "running" and st["liveness"]["alive"] is True
        assert st["process"]["pid"] == proc.pid
        assert st["process"]["host"] == socket.gethostname()
        with pytest.raises(ValueError, match="is being run"):
            resume(f, progress=False)
        _refused(["cfd", "resume", str(f)], capsys, "is being run", str(proc.pid))
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    raw = json.loads((f / "status.json").read_text())
    assert raw["state"] == "running"  # what the killed process left
    st = run_status(f)
    assert st["state"] == "interrupted" and st["recorded_state"] == "running"
    assert "is gone" in st["interrupted"] and str(proc.pid) in st["interrupted"]
    # the last recorded step and the checkpoint a resume starts from
    # (the kill may land after a checkpoint file and its checksum are written but
    # before latest.json names it: a resume then starts from that newer, verified one)
    ck = json.loads((f / "checkpoints" / "latest.json").read_text())
    rf_step = st["resume_from"]["step"]
    assert st["step"] == max(raw["step"], rf_step) >= 5
    assert rf_step >= ck["step"]
    assert st["resume_from"]["file"] == f"chk_{rf_step:08d}.npz"
    assert (f / "checkpoints" / st["resume_from"]["file"]).exists()
    assert st["resume_from"]["steps_to_redo"] == st["step"] - rf_step
    code, out = _main(["cfd", "status", str(f), "--json"], capsys)
    assert code == 0 and json.loads(out.out)["state"] == "interrupted"
    code, out = _main(["cfd", "status", str(f)], capsys)
    assert code == 0 and "state: interrupted" in out.out
    r = resume(f, progress=False, max_steps=2)
    assert r["state"] == "stopped" and r["step"] == rf_step + 2


def test_liveness_rules(runs):
    _, b = runs
    st = json.loads((b / "status.json").read_text())
    host, now = socket.gethostname(), time.time()
    # another host: only the heartbeat can tell; stale after stale_after_s
    other = {**st, "state": "running", "process": {"pid": 1, "host": "elsewhere.invalid"}}
    assert rf.liveness({**other, "heartbeat": now - 5}, now)["alive"] is True
    old = rf.liveness({**other, "heartbeat": now - rf.STALE_AFTER_S - 1}, now)
    assert old["alive"] is False and "heartbeat" in old["reason"]
    # this host: a pid that no process has, or one reused by another process
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    gone = {**st, "state": "running", "heartbeat": now, "process": {"pid": dead.pid, "host": host}}
    assert rf.liveness(gone, now)["alive"] is False
    if rf._proc_start(os.getpid()) is not None:  # Linux: a reused pid
        reused = {"pid": os.getpid(), "host": host, "proc_start": "1"}
        assert rf.liveness({**gone, "process": reused}, now)["alive"] is False
    # a live process on this host is never declared dead, even with an old heartbeat
    me = {"pid": os.getpid(), "host": host, "proc_start": rf._proc_start(os.getpid())}
    stalled = rf.liveness({**gone, "process": me, "heartbeat": now - 10**6}, now)
    assert stalled["alive"] is True and "stalled" in stalled["reason"]
    # run_status and resume with a run on another host
    (b / "status.json").write_text(json.dumps({**other, "heartbeat": time.time()}))
    assert run_status(b)["state"] == "running"
    with pytest.raises(ValueError, match="is being run"):
        resume(b, progress=False)
    (b / "status.json").write_text(json.dumps({**other, "heartbeat": now - 10**4}))
    assert run_status(b)["state"] == "interrupted"
    assert resume(b, progress=False, max_steps=1)["step"] == 11


def test_killed_after_a_checkpoint_before_its_status(runs):
    # status.json says step 8, but the step-10 checkpoint was written after it
    _, b = runs
    st = json.loads((b / "status.json").read_text())
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    st.update(state="running", step=8, process={"pid": dead.pid, "host": socket.gethostname()})
    (b / "status.json").write_text(json.dumps(st))
    out = run_status(b)
    assert out["state"] == "interrupted" and out["step"] == 10
    assert out["resume_from"] == {
        "file": "chk_00000010.npz",
        "step": 10,
        "passed_over": [],
        "steps_to_redo": 0,
    }


# ---- 2. a corrupt or missing latest checkpoint: fall back to the newest that verifies --
@pytest.mark.parametrize("fault", ["corrupt", "missing"])
def test_resume_falls_back_to_the_newest_verified_checkpoint(
    runs, fault, capsys, assert_identical_runs
):
    a, b = runs
    latest = b / "checkpoints" / "chk_00000010.npz"
    if fault == "corrupt":
        _flip(latest)
    else:
        latest.unlink()
    st = run_status(b)
    assert st["resume_from"]["file"] == "chk_00000007.npz"
    assert st["resume_from"]["steps_to_redo"] == 3
    capsys.readouterr()
    r = resume(b, progress=False)
    err = capsys.readouterr().err
    reason = "corrupt (SHA-256 mismatch)" if fault == "corrupt" else "is missing"
    assert r["state"] == "finished"
    assert r["fallback"]["file"] == "chk_00000007.npz" and r["fallback"]["step"] == 7
    assert r["fallback"]["steps_lost"] == 3  # 10 - 7: no more than that
    assert reason in r["fallback"]["rejected"][0]
    assert err.count("\n") == 1 and "chk_00000010.npz" in err and "chk_00000007.npz" in err
    assert "3 steps" in err
    assert json.loads((b / "status.json").read_text())["fallback"] == r["fallback"]
    if fault == "corrupt":  # kept as evidence, out of the way
        assert (b / "checkpoints" / "chk_00000010.npz.rejected").exists()
    assert_identical_runs(a, b)


def test_nothing_verifies_is_refused_with_exit_2(runs, capsys):
    _, b = runs
    for p in (b / "checkpoints").glob("chk_*.npz"):
        _flip(p)
    with pytest.raises(CheckpointError, match="no checkpoint .* verifies"):
        resume(b, progress=False)
    _refused(
        ["cfd", "resume", str(b)],
        capsys,
        "chk_00000010.npz",
        "chk_00000007.npz",
        "SHA-256 mismatch",
    )


def test_a_checkpoint_without_recorded_checksum_is_not_used(runs, capsys, assert_identical_runs):
    # killed between a checkpoint and its checksum: the previous one is used
    a, b = runs
    (b / "checkpoints" / "chk_00000010.npz.sha256").unlink()
    meta = json.loads((b / "checkpoints" / "latest.json").read_text())
    data = (b / "checkpoints" / "chk_00000007.npz").read_bytes()
    meta.update(file="chk_00000007.npz", step=7, sha256=hashlib.sha256(data).hexdigest())
    (b / "checkpoints" / "latest.json").write_text(json.dumps(meta))
    r = resume(b, progress=False)
    assert r["fallback"]["step"] == 7 and "no recorded SHA-256" in r["fallback"]["rejected"][0]
    assert_identical_runs(a, b)


# ---- 3. a garbage latest.json -------------------------------------------------------------
def test_garbage_pointer_is_named_and_the_checkpoints_are_scanned(
    runs, capsys, assert_identical_runs
):
    a, b = runs
    ptr = b / "checkpoints" / "latest.json"
    ptr.write_bytes(b"\x00{not json")
    st = run_status(b)
    assert str(ptr) in st["checkpoint_problem"] and "not valid JSON" in st["checkpoint_problem"]
    assert st["resume_from"]["file"] == "chk_00000010.npz"
    capsys.readouterr()
    r = resume(b, progress=False)
    assert "latest.json is not valid JSON" in capsys.readouterr().err
    assert r["fallback"]["step"] == 10 and r["fallback"]["steps_lost"] == 0
    assert_identical_runs(a, b)


@pytest.mark.parametrize("text", ["\x00{not json", "[1, 2]", '{"file": "chk_00000010.npz"}'])
def test_garbage_pointer_with_nothing_to_scan_names_the_file(runs, capsys, text):
    _, b = runs
    for p in (b / "checkpoints").glob("*.sha256"):
        p.unlink()  # a folder of an older version: only latest.json held the checksum
    ptr = b / "checkpoints" / "latest.json"
    ptr.write_text(text)
    with pytest.raises(CheckpointError, match="latest.json"):
        resume(b, progress=False)
    _refused(["cfd", "resume", str(b)], capsys, str(ptr))


# ---- 4. an edited config.json ---------------------------------------------------------------
@pytest.mark.parametrize(("key", "value"), [("nu", 0.2), ("t_end", 2.0), ("extra", 1)])
def test_edited_config_is_refused_naming_the_fields(runs, capsys, key, value):
    _, b = runs
    path = b / "config.json"
    original = path.read_bytes()
    cfg = json.loads(original)
    cfg[key] = value
    edited = json.dumps(cfg, indent=2).encode()
    path.write_bytes(edited)
    assert run_status(b)["config_edited"] == [key]
    with pytest.raises(ValueError, match=f"config.json was edited.*{key}: written"):
        resume(b, progress=False)
    _refused(["cfd", "resume", str(b)], capsys, "config.json was edited", f"{key}: written")
    assert path.read_bytes() == edited  # not rewritten
    path.write_bytes(original)  # restored: resumes, and a change goes through the option
    assert resume(b, progress=False, t_end=1.2)["t"] == pytest.approx(1.2)
    assert json.loads(path.read_text())["t_end"] == 1.2
    assert "config_edited" not in run_status(b)


@pytest.mark.parametrize("record", ["older status.json", "no status.json", "no record at all"])
def test_edited_config_is_refused_without_the_status_record(runs, capsys, record):
    # an older status.json (no record), a deleted one, and neither status.json nor
    # latest.json: the edit is refused all the same, run options (t_end) included
    _, b = runs
    if record == "older status.json":
        st = json.loads((b / "status.json").read_text())
        del st["config"], st["process"]  # status.json as an older version wrote it
        (b / "status.json").write_text(json.dumps(st))
    else:
        (b / "status.json").unlink()
    if record == "no record at all":
        (b / "checkpoints" / "latest.json").unlink()
    path = b / "config.json"
    original = path.read_text()
    cfg = json.loads(original)
    for key, value in (("t_end", 8.0), ("nu", 0.2)):
        path.write_text(json.dumps({**cfg, key: value}))
        with pytest.raises(ValueError, match=f"config.json was edited.*{key}: written"):
            resume(b, progress=False)
        _refused(["cfd", "resume", str(b)], capsys, "config.json was edited", "nhswim cfd resume")
        assert json.loads(path.read_text())[key] == value  # not rewritten
    path.write_text(original)
    assert resume(b, progress=False, t_end=1.2)["t"] == pytest.approx(1.2)
    # the change made through resume is the run's own: no status.json needed to know it
    (b / "status.json").unlink()
    assert resume(b, progress=False)["state"] == "finished"
    assert json.loads(path.read_text())["t_end"] == 1.2


def test_unreadable_config_is_refused(runs, capsys):
    _, b = runs
    (b / "config.json").write_text("{")
    _refused(["cfd", "resume", str(b)], capsys, "config.json cannot be read as JSON")


# ---- 5. latest.json names only checkpoints inside the folder ---------------------------------
@pytest.mark.parametrize(
    "name",
    [
        "../../outside.npz",
        "../chk_00000010.npz",
        "chk_00000010.npz/../../../outside.npz",
        "/etc/hostname",
        "sub/chk_00000010.npz",
        "chk_10.npz",
        "..",
        "",
        10,
        None,
    ],
)
def test_pointer_outside_the_checkpoint_folder_is_refused(runs, tmp_path, capsys, name):
    _, b = runs
    # a valid checkpoint outside the folder, with its right checksum: never read
    outside = tmp_path / "outside.npz"
    shutil.copy(b / "checkpoints" / "chk_00000010.npz", outside)
    ptr = b / "checkpoints" / "latest.json"
    meta = json.loads(ptr.read_text())
    meta.update(file=name, sha256=hashlib.sha256(outside.read_bytes()).hexdigest())
    ptr.write_text(json.dumps(meta))
    with pytest.raises(CheckpointError, match="not a checkpoint of this folder"):
        resume(b, progress=False)
    _refused(["cfd", "resume", str(b)], capsys, str(ptr), "not a checkpoint of this folder")
    st = run_status(b)  # status reports it instead of failing
    assert "not a checkpoint of this folder" in st["checkpoint_problem"]
    assert "checkpoint" not in st
    assert (b / "checkpoints" / "chk_00000010.npz").exists()  # nothing renamed or removed


def test_overwrite_removes_the_old_runs_checkpoints(runs):
    _, b = runs
    run_case("taylor-green-box", b, progress=False, overwrite=True, max_steps=3, **OPTS)
    names = sorted(p.name for p in (b / "checkpoints").glob("chk_*"))
    assert names == ["chk_00000003.npz", "chk_00000003.npz.sha256"]
