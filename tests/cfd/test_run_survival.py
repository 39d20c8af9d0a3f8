"""Run folders that survive people: two processes on one folder, signals, a cut
series, edited or copied folders, full disks, leftover temporaries, and progress.

Made the way it happens: real processes started with :class:`subprocess.Popen`,
real SIGTERM/SIGINT/SIGKILL, a file size limit for a full disk, a copied
folder.  The cases are the small cavity (``--n 32``) and Taylor-Green box;
every run that is stopped and continued ends bit-identical to an uninterrupted
one.
"""

from __future__ import annotations

import fcntl
import json
import os
import pty
import resource
import shutil
import signal
import socket
import struct
import subprocess
import sys
import termios
import time

import numpy as np
import pytest

from nhswim.cfd import RunLocked
from nhswim.cfd.runs import _lock
from nhswim.cfd.runs import _runfolder as rf
from nhswim.cfd.runs.run import read_series, resume, run_case, run_status

CLI = [sys.executable, "-m", "nhswim.cli"]
CAVITY = ["cavity", "--n", "32", "--series-every", "1"]


def _env():
    """The test's environment: the subprocesses import the nhswim that the tests do."""
    return dict(os.environ)


def _cli(*argv, **kw):
    return subprocess.run([*CLI, *argv], capture_output=True, text=True, env=_env(), **kw)


def _popen(*argv, **kw):
    return subprocess.Popen(
        [*CLI, *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=_env(),
        **kw,
    )


def _one_line(err: str, *words: str) -> None:
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err, (w, err)


def _wait_for(cond, timeout=120.0, proc=None):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if cond():
            return
        if proc is not None:
            assert proc.poll() is None, proc.communicate()
        time.sleep(0.02)
    raise AssertionError("timed out")


def _heartbeat(folder):
    try:
        return json.loads((folder / "status.json").read_text())["heartbeat"]
    except (OSError, ValueError, KeyError):
        return None


def _dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


# ---- 1. one process per folder -----------------------------------------------------------
def test_two_resumes_at_once_one_is_refused_and_the_series_is_whole(
    tmp_path, assert_identical_runs
):
    ref, f = tmp_path / "ref", tmp_path / "F"
    for folder in (ref, f):
        _cli("cfd", "run", *CAVITY, str(folder), "--t-end", "6", "--max-steps", "30", check=True)
    _cli("cfd", "resume", str(ref), check=True)
    procs = [_popen("cfd", "resume", str(f)) for _ in range(2)]
    outs = [p.communicate(timeout=300) for p in procs]
    codes = sorted(p.returncode for p in procs)
    assert codes == [0, 2], outs
    err = next(e for (_, e), p in zip(outs, procs, strict=True) if p.returncode == 2)
    winner = next(p for p in procs if p.returncode == 0)
    _one_line(err, "is being run by", f"pid {winner.pid}", socket.gethostname(), "run.lock")
    assert_identical_runs(ref, f)
    assert not (f / "run.lock").exists()  # released


def test_two_runs_at_once_on_a_new_folder(tmp_path, assert_identical_runs):
    ref, f = tmp_path / "ref", tmp_path / "F"
    _cli("cfd", "run", *CAVITY, str(ref), "--t-end", "5", check=True)
    procs = [_popen("cfd", "run", *CAVITY, str(f), "--t-end", "5") for _ in range(2)]
    outs = [p.communicate(timeout=300) for p in procs]
    assert sorted(p.returncode for p in procs) == [0, 2], outs
    err = next(e for (_, e), p in zip(outs, procs, strict=True) if p.returncode == 2)
    assert "is being run by" in err or "already holds a run" in err, err
    _one_line(err)
    assert_identical_runs(ref, f)


def test_a_held_lock_refuses_run_resume_and_overwrite_naming_the_holder(tmp_path):
    f = tmp_path / "F"
    run_case("taylor-green-box", f, n=16, t_end=1.0, max_steps=3, progress=False)
    with _lock.RunLock(f, "a test"):  # held by this (live) process
        for argv in (
            ["resume", str(f)],
            ["resume", str(f), "--force-unlock"],  # a live process here is never overridden
            ["run", "taylor-green-box", str(f), "--overwrite"],
            ["run", "taylor-green-box", str(f)],
        ):
            r = _cli("cfd", *argv)
            assert r.returncode == 2, r
            _one_line(r.stderr, "is being run by", f"pid {os.getpid()}", "a test", "kill")
        st = run_status(f)
        assert st["lock"]["held"] is True and st["lock"]["pid"] == os.getpid()
    assert resume(f, progress=False, max_steps=1)["step"] == 4


def test_stale_and_foreign_locks(tmp_path, capsys):
    f = tmp_path / "F"
    run_case("taylor-green-box", f, n=16, t_end=1.0, max_steps=3, progress=False)
    base = {
        "host": socket.gethostname(),
        "started": "then",
        "command": "nhswim cfd run",
        "folder": rf.folder_identity(f),
        "token": "x",
    }
    lock = f / "run.lock"
    # a dead process on this host: taken over, with a line saying so
    lock.write_text(json.dumps({**base, "pid": _dead_pid()}))
    assert run_status(f)["lock"]["held"] is False
    assert resume(f, progress=False, max_steps=1)["step"] == 4
    assert "took over the stale lock" in capsys.readouterr().err
    assert not lock.exists()
    # another host with a recent heartbeat: refused, unless --force-unlock
    lock.write_text(json.dumps({**base, "pid": 1, "host": "elsewhere.invalid"}))
    with pytest.raises(RunLocked, match="elsewhere.invalid.*--force-unlock"):
        resume(f, progress=False, max_steps=1)
    r = _cli("cfd", "resume", str(f), "--max-steps", "1")
    assert r.returncode == 2
    _one_line(r.stderr, "elsewhere.invalid", "--force-unlock")
    r = _cli("cfd", "resume", str(f), "--max-steps", "1", "--force-unlock")
    assert r.returncode == 0, r.stderr
    # another host whose heartbeat is older than stale_after_s: taken over
    lock.write_text(json.dumps({**base, "pid": 1, "host": "elsewhere.invalid"}))
    old = time.time() - rf.STALE_AFTER_S - 5
    os.utime(lock, (old, old))
    assert resume(f, progress=False, max_steps=1)["step"] == 6
    # an empty lock file (killed between creating and writing it): refused while fresh
    lock.write_text("")
    with pytest.raises(RunLocked, match="unreadable"):
        resume(f, progress=False, max_steps=1)
    old = time.time() - 60
    os.utime(lock, (old, old))
    assert resume(f, progress=False, max_steps=1)["step"] == 7


def _copy_live(src, dst):
    """Copy a folder that is being written, as ``cp -r`` does: a file gone by the time
    it is read (an atomic write's temporary, renamed meanwhile) is left out."""

    def copy(s, d):
        try:
            shutil.copy2(s, d)
        except FileNotFoundError:
            pass

    shutil.copytree(src, dst, copy_function=copy)


def test_a_copy_of_a_live_runs_folder_is_its_own_run(tmp_path):
    f, g = tmp_path / "F", tmp_path / "G"
    # one checkpoint, written at once; after it only the status and the series change
    argv = ["--t-end", "1000", "--checkpoint-every", "1000000", "--first-checkpoint", "0"]
    proc = _popen("cfd", "run", *CAVITY, str(f), *argv)
    try:
        _wait_for(lambda: (f / "checkpoints" / "latest.json").exists(), proc=proc)
        _copy_live(f, g)  # lock, status and all, while the original runs
        assert run_status(f)["state"] == "running"
        st = run_status(g)
        assert st["state"] == "interrupted" and "copied from" in st["interrupted"]
        assert st["lock"]["held"] is False
        r = _cli("cfd", "resume", str(g), "--max-steps", "5")
        assert r.returncode == 0, r.stderr
        # the original is still refused
        r = _cli("cfd", "resume", str(f))
        assert r.returncode == 2 and f"pid {proc.pid}" in r.stderr
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.communicate()
    assert run_status(g)["state"] == "stopped"


# ---- 2. signals --------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("sig", "code"), [(signal.SIGTERM, 143), (signal.SIGINT, 130)], ids=["SIGTERM", "SIGINT"]
)
def test_a_signal_finishes_the_step_and_leaves_a_resumable_run(
    tmp_path, sig, code, assert_identical_runs
):
    f, ref = tmp_path / "F", tmp_path / "ref"
    # no checkpoint before the signal: every 10^6 steps, the first after 10^5 s
    argv = [*CAVITY, str(f), "--t-end", "1000", "--checkpoint-every", "1000000"]
    proc = _popen("cfd", "run", *argv, "--first-checkpoint", "100000")
    _wait_for(lambda: _heartbeat(f) is not None, proc=proc)
    first = _heartbeat(f)  # written before the case is built, and again when it steps
    _wait_for(lambda: _heartbeat(f) != first, proc=proc)
    time.sleep(1.0)  # some steps, all still buffered
    assert not (f / "checkpoints").exists() and not (f / "series.csv").exists()
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == code, err
    assert err.splitlines()[-1].endswith(f"continue with: nhswim cfd resume {f}"), err
    assert signal.Signals(sig).name in err and "Traceback" not in err
    st = run_status(f)
    assert st["state"] == "interrupted" and signal.Signals(sig).name in st["message"]
    step = st["checkpoint"]["step"]
    assert step > 0 and st["resume_from"]["steps_to_redo"] == 0
    assert read_series(f)["step"].tolist() == list(range(1, step + 1))  # flushed
    assert not (f / "run.lock").exists()
    # the continued run equals an uninterrupted one
    r = _cli("cfd", "resume", str(f), "--max-steps", "7")
    assert r.returncode == 0, r.stderr
    _cli(
        "cfd", "run", *CAVITY, str(ref), "--t-end", "1000", "--max-steps", str(step + 7), check=True
    )
    assert_identical_runs(ref, f)


def test_a_first_checkpoint_by_wall_time_makes_a_killed_run_resumable(tmp_path):
    f = tmp_path / "F"
    argv = [*CAVITY, str(f), "--t-end", "1000", "--checkpoint-every", "1000000"]
    proc = _popen("cfd", "run", *argv, "--first-checkpoint", "0.5")
    _wait_for(lambda: (f / "checkpoints" / "latest.json").exists(), proc=proc)
    proc.send_signal(signal.SIGKILL)
    proc.communicate()
    st = run_status(f)
    assert st["state"] == "interrupted" and st["resume_from"]["step"] > 0
    assert resume(f, progress=False, max_steps=2)["state"] == "stopped"


def test_refusals_name_the_next_command(tmp_path):
    f = tmp_path / "F"
    run_case("taylor-green-box", f, n=16, t_end=1.0, max_steps=3, progress=False)
    r = _cli("cfd", "run", "taylor-green-box", str(f))
    assert r.returncode == 2
    _one_line(r.stderr, f"nhswim cfd resume {f}", "--overwrite")
    shutil.rmtree(f / "checkpoints")  # e.g. killed before the first checkpoint
    r = _cli("cfd", "run", "taylor-green-box", str(f))
    assert r.returncode == 2
    _one_line(r.stderr, "no checkpoint", "--overwrite")
    r = _cli("cfd", "resume", str(f))
    assert r.returncode == 2
    _one_line(r.stderr, f"nhswim cfd run taylor-green-box {f}", "--overwrite")
    r = _cli("cfd", "run", "taylor-green-box", str(f), "--n", "16", "--t-end", "0.2", "--overwrite")
    assert r.returncode == 0, r.stderr


# ---- 3. a cut series ---------------------------------------------------------------------
OPTS = {"n": 16, "t_end": 1.0, "checkpoint_every": 7, "series_every": 1}


@pytest.fixture
def stopped(tmp_path):
    """An uninterrupted run ``a`` and a run ``b`` stopped at step 10."""
    a, b = tmp_path / "a", tmp_path / "b"
    run_case("taylor-green-box", a, progress=False, **OPTS)
    run_case("taylor-green-box", b, progress=False, max_steps=10, **OPTS)
    return a, b


@pytest.mark.parametrize("cut", ["to 5 characters", "mid-row"])
def test_a_partial_last_row_is_dropped_with_a_warning(stopped, cut, checkpoint_fields):
    a, b = stopped
    path = b / "series.csv"
    lines = path.read_text().splitlines(keepends=True)
    last = lines[-1]
    lines[-1] = last[:5] if cut == "to 5 characters" else last[: len(last) // 2]
    path.write_text("".join(lines))
    st = run_status(b)  # never raises
    assert "line 11 is a partial row" in st["series_problem"]
    assert st["last"]["step"] == 9
    r = _cli("cfd", "status", str(b))
    assert r.returncode == 0 and "series_problem" in r.stdout
    with pytest.warns(RuntimeWarning, match="partial row"):
        assert read_series(b)["step"].tolist() == list(range(1, 10))
    r = _cli("cfd", "resume", str(b))
    assert r.returncode == 0, r.stderr
    assert [ln for ln in r.stderr.splitlines() if "partial row" in ln] == [
        f"nhswim.cfd resume: {path} line 11 is a partial row ({lines[-1][:40]!r}), dropped"
    ]
    # the row of step 10 is lost (the checkpoint's); nothing is glued
    steps = read_series(b)["step"].tolist()
    assert steps == [*range(1, 10), *range(11, steps[-1] + 1)]
    fa, _ = checkpoint_fields(a)
    fb, _ = checkpoint_fields(b)
    assert all(np.array_equal(fa[k], fb[k]) for k in fa)


def test_a_bad_row_before_the_checkpoint_is_refused_naming_file_and_line(stopped):
    _, b = stopped
    path = b / "series.csv"
    lines = path.read_text().splitlines(keepends=True)
    lines[4] = lines[4][:10] + "\n"  # a row of step 4 cut short
    path.write_text("".join(lines))
    r = _cli("cfd", "resume", str(b))
    assert r.returncode == 2
    _one_line(r.stderr, f"{path} line 5", "fields")
    assert path.read_text() == "".join(lines)  # untouched
    st = run_status(b)
    assert "line 5" in st["series_problem"] and st["last"]["step"] == 3
    with pytest.raises(ValueError, match="line 5"):
        read_series(b)


def test_bad_rows_after_the_checkpoint_are_cut_away(stopped, assert_identical_runs):
    a, b = stopped
    # the run went on past its checkpoint (step 10) and its last rows are garbled
    path = b / "series.csv"
    lines = path.read_text().splitlines(keepends=True)
    extra = [lines[-1].replace(",10,", ",11,", 1), "garbage\n", lines[-1][:7]]
    path.write_text("".join(lines + extra))
    assert resume(b, progress=False)["state"] == "finished"
    assert_identical_runs(a, b)


# ---- 4. leftovers, full disks ----------------------------------------------------------------
def test_leftover_temporaries_are_removed_on_the_next_start(stopped, assert_identical_runs):
    a, b = stopped
    junk = [
        b / "checkpoints" / ".chk_00000014.npz.k3j4x_8a.tmp",
        b / "checkpoints" / ".chk_00000014.1a2b3c4d.part.npz",
        b / ".status.9f8e7d6c.part.json",
    ]
    for p in junk:
        p.write_bytes(b"half a file")
    (b / "checkpoints" / "notes.txt").write_text("mine")
    resume(b, progress=False)
    assert not any(p.exists() for p in junk)
    assert (b / "checkpoints" / "notes.txt").exists()
    assert_identical_runs(a, b)


def _limited(nbytes):
    def pre():
        resource.setrlimit(resource.RLIMIT_FSIZE, (nbytes, nbytes))

    return pre


def test_a_full_disk_names_the_file_and_leaves_a_consistent_status(tmp_path):
    f = tmp_path / "F"
    # files above 4 kB cannot be written (EFBIG, as ENOSPC would be): the first
    # checkpoint fails
    r = subprocess.run(
        [*CLI, "cfd", "run", *CAVITY, str(f), "--t-end", "1", "--checkpoint-every", "5"],
        capture_output=True,
        text=True,
        env=_env(),
        preexec_fn=_limited(4096),
    )
    assert r.returncode == 1
    _one_line(r.stderr, "OSError", str(f / "checkpoints" / "chk_00000005.npz"))
    st = json.loads((f / "status.json").read_text())
    assert st["state"] == "failed" and "chk_00000005.npz" in st["message"]
    assert run_status(f)["state"] == "failed"
    assert not (f / "run.lock").exists()
    assert [p.name for p in (f / "checkpoints").iterdir()] == []  # no temporary left


def test_a_full_disk_before_the_start_leaves_no_running_status(tmp_path, monkeypatch):
    import errno

    from nhswim.cfd.runs import run as run_module

    f = tmp_path / "F"
    real = run_module._write_json

    def full(path, obj):
        if path.name == "config.json":
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        real(path, obj)

    monkeypatch.setattr(run_module, "_write_json", full)
    with pytest.raises(OSError, match="No space left") as info:
        run_case("taylor-green-box", f, n=16, t_end=1.0, progress=False)
    assert info.value.filename == str(f / "config.json")
    st = json.loads((f / "status.json").read_text())
    assert st["state"] == "failed" and "config.json" in st["message"]
    assert not (f / "run.lock").exists()
    monkeypatch.setattr(run_module, "_write_json", real)
    assert run_case("taylor-green-box", f, n=16, t_end=0.2, progress=False)["state"] == "finished"


# ---- 6. progress ---------------------------------------------------------------------------------
def _on_a_terminal(argv, timeout=300):
    """Exit status, stdout and what ``nhswim argv`` wrote to stderr, a terminal."""
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 40, 200, 0, 0))
    proc = subprocess.Popen(
        [*CLI, *argv], stdout=subprocess.PIPE, stderr=slave, env=_env(), text=True
    )
    os.close(slave)
    err = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:
            break
        if not chunk:
            break
        err += chunk
    os.close(master)
    out = proc.stdout.read()
    proc.wait(timeout=timeout)
    return proc.returncode, out, err.decode("utf-8", "replace")


def test_progress_on_a_terminal_with_json_and_none_with_no_progress(tmp_path):
    code, out, err = _on_a_terminal(
        ["cfd", "run", *CAVITY, str(tmp_path / "a"), "--t-end", "2", "--json"]
    )
    assert code == 0 and json.loads(out)["state"] == "finished"
    assert "t=2/2" in err and "100%" in err
    code, out, err = _on_a_terminal(
        ["cfd", "run", *CAVITY, str(tmp_path / "b"), "--t-end", "2", "--json", "--no-progress"]
    )
    assert code == 0 and json.loads(out)["state"] == "finished" and err.strip() == ""
    code, out, err = _on_a_terminal(["cfd", "verify", "cavity", "--n", "16", "--json"])
    assert code == 0 and "max|du/dt|" in err and json.loads(out)


def test_slot_car_progress_shows_periods_speed_and_distance_to_steady():
    from nhswim.cfd import SlotCarCase, slotcar_config
    from nhswim.cfd.runs._progress import RunProgress

    cfg = slotcar_config("case4", resolution="C0", max_periods=100, min_periods=5)
    car = SlotCarCase(cfg)
    car.flow.rotation.speed = 0.61  # as after a few periods
    # periods whose relative speed change halves each period, 0.1 / 2^k, and whose
    # force ratio |mean F_x| / amplitude, 0.2 * 0.7^k, is already below its tolerance
    change = 0.1 * 0.5 ** np.arange(8)
    u = 0.6 * np.cumprod(1 - change)
    car._periods = [
        {"period": k, "U_mean": u[k], "fx_mean": 0.02 * 0.7**k, "fx_amplitude": 0.1}
        for k in range(8)
    ]
    st = car.swim_status()
    assert st["steady"] is False
    assert st["distance"] == pytest.approx(change[-1] / cfg["speed_tol"])  # 1.56
    # 0.1 / 2^k reaches 5e-4 at k = log2(200) = 7.64: one more period, then two
    # more to make the three consecutive steady ones
    assert st["periods_to_go"] == 3 and st["expected_end"] == pytest.approx(11 * car.period)
    text = car.progress_text()
    # the bound on the distance to the limit speed (here 0.09 % against 0.5 %) comes first
    assert text.startswith("periods=8 U=0.6100 steady: bound 8.9e-04/0.005 dU ")
    assert f"/{car.cfg['speed_tol']:g}" in text and f"/{car.cfg['force_tol']:g}" in text
    import nhswim.cfd.runs._progress as progress_module

    bar = RunProgress(False, car, 0.0, 100.0)
    s = car.initial_state()
    s.t = 8.0
    # 8 periods in 80 s: 10 s a period (the clock frozen, so that a loaded
    # machine cannot move the estimates)
    clock = progress_module.time.monotonic
    progress_module.time.monotonic = lambda: bar.wall0 + 80.0  # type: ignore[assignment]
    try:
        line = bar.text(s)
    finally:
        progress_module.time.monotonic = clock  # type: ignore[assignment]
    assert "ETA 0:30 to steady (est.)" in line and "limit in 15:20" in line
    car._periods = car._periods[:2]  # too few periods to extrapolate
    assert "ETA ? (steady swimming not yet in sight)" in RunProgress(False, car, 0.0, 100.0).text(s)


def test_a_signal_before_the_first_step_leaves_a_checkpoint_of_step_0(tmp_path, monkeypatch):
    # SIGTERM while the case is being built (e.g. compiling): the run stops at once
    from nhswim.cfd import RunInterrupted
    from nhswim.cfd.runs import run as run_module

    real = run_module.build_case

    def build(cfg):
        os.kill(os.getpid(), signal.SIGTERM)
        return real(cfg)

    monkeypatch.setattr(run_module, "build_case", build)
    f = tmp_path / "F"
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(RunInterrupted) as info:
        run_case("taylor-green-box", f, n=16, t_end=1.0, progress=False)
    assert info.value.step == 0 and info.value.exit_code == 143
    assert signal.getsignal(signal.SIGTERM) is before  # restored
    assert run_status(f)["state"] == "interrupted"
    assert (f / "checkpoints" / "chk_00000000.npz").exists()
    monkeypatch.setattr(run_module, "build_case", real)
    assert resume(f, progress=False, max_steps=2)["step"] == 2


def test_a_full_disk_at_the_start_of_a_resume_keeps_the_folder_resumable(
    stopped, monkeypatch, assert_identical_runs
):
    import errno

    from nhswim.cfd.runs import run as run_module

    a, b = stopped
    real = run_module._write_json

    def full(path, obj):
        if path.name == "config.json":
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        real(path, obj)

    monkeypatch.setattr(run_module, "_write_json", full)
    with pytest.raises(OSError, match="No space left"):
        resume(b, progress=False)
    st = run_status(b)
    assert st["state"] == "failed" and "config.json" in st["message"]
    assert "config_edited" not in st  # the record still matches the file
    monkeypatch.setattr(run_module, "_write_json", real)
    resume(b, progress=False)
    assert_identical_runs(a, b)
