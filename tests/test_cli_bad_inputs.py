"""Every ``nhswim`` subcommand refuses bad input: exit 2, one line, no traceback.

The table of bad values is generated from the parsers: every option that
takes a value must carry a range check (a :class:`~nhswim.cli._types.Number`,
a :class:`~nhswim.cli._types.GridRange`, ``choices``, a checked path type) or
be listed in ``FREE_TEXT`` with the reason it is checked elsewhere, so an
option added without validation fails :func:`test_every_value_option_is_checked`.
Each numeric option then gets NaN, +-inf, a non-number, a value below and
above its range (or above its size cap), and for integers a fraction.

The computations themselves are replaced by a sentinel that raises
:class:`Computed`: a bad input must be refused before any of them starts,
and a good one (``--allow-large`` past a cap) must reach one.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from nhswim.cfd import _cli as cfd_cli
from nhswim.cli import _model as cli_model
from nhswim.cli import build_parser, main
from nhswim.cli._types import GridRange, Number, existing_dir, existing_file, write_atomic


class Computed(BaseException):  # noqa: N818 - a sentinel, not an error
    """Raised by the stand-ins of the solvers: a computation was started."""


def _started(*args, **kwargs):
    raise Computed


#: Entry points that start a computation (or build a model), by module.
_COMPUTE = {
    "nhswim.integrate": ("simulate", "simulate_chain"),
    "nhswim.steady": ("periodic_orbit", "harmonic_balance", "sweep", "calibrate_drag",
                      "chain_orbit"),
    "nhswim.model": ("SlotCarModel", "ChainModel"),
    "nhswim.validation": ("read_run", "validate"),
    "nhswim.cfd.runs.run": ("run_case", "resume", "run_status"),
    "nhswim.cfd.runs.bracket": ("bracket_speed",),
    "nhswim.cfd.backend.bench": ("bench_step", "bench_ib"),
    "nhswim.cfd.verification.flows": ("taylor_green_space", "taylor_green_errors", "cavity_errors"),
    "nhswim.cfd.verification.immersed": ("cylinder_flow",),
}  # fmt: skip


@pytest.fixture
def no_compute(monkeypatch):
    """Replace every solver entry point by :func:`_started`."""
    import importlib

    for module, names in _COMPUTE.items():
        mod = importlib.import_module(module)
        for name in names:
            monkeypatch.setattr(mod, name, _started)


@pytest.fixture
def folder(tmp_path):
    d = tmp_path / "existing"
    d.mkdir()
    return d


def _prefixes(folder: Path) -> dict[tuple[str, ...], list[str]]:
    """Arguments that make each subcommand's call complete (required options, positionals)."""
    return {
        ("simulate",): [],
        ("periodic",): [],
        ("hb",): [],
        ("sweep",): [],
        ("calibrate",): ["--target-speed", "0.5"],
        ("validate",): [str(folder)],
        ("cfd", "verify"): ["cavity"],
        ("cfd", "run"): ["cavity", str(folder / "new-run")],
        ("cfd", "resume"): [str(folder)],
        ("cfd", "status"): [str(folder)],
        ("cfd", "bench"): ["--nx", "64", "--ny", "32"],
        ("cfd", "bracket"): ["case4", str(folder / "bracket"), "--below", "0.1", "--above", "0.2"],
    }


#: Value-taking options with no range check in the parser, and where they are checked.
FREE_TEXT = {
    "swimmer": "a built-in name or a TOML file, checked by nhswim.model.load_swimmer",
    "resolution": "cfd run: the allowed names depend on the case (checked by case_config)",
    "folder": "cfd run: the run folder to create, checked by run_case before computing",
}
#: Checked types that are not numbers: output paths (checked before computing by
#: check_output_file/check_output_dir), existing folders/files, NAME=VALUE, resolutions.
PATH_AND_TEXT_TYPES = (Path, existing_dir, existing_file, cli_model.initial_item,
                       cfd_cli._resolution)  # fmt: skip


def _leaves(parser=None, path=()):
    """``(path, subparser)`` for every subcommand, ``cfd`` ones included."""
    parser = parser or build_parser()
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        yield path, parser
        return
    for name, p in subs[0].choices.items():
        yield from _leaves(p, (*path, name))


LEAVES = dict(_leaves())


def _value_actions(p):
    for a in p._actions:
        if a.nargs == 0 or isinstance(a, argparse._HelpAction | argparse._SubParsersAction):
            continue
        yield a


def _run(argv, capsys) -> tuple[int, str]:
    """Exit status and stderr of ``nhswim argv`` in this process."""
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 1
    return code, capsys.readouterr().err


def _assert_refused(argv, code_err, option) -> str:
    """Exit 2, one line on stderr naming ``option``, no traceback; returns the line."""
    code, err = code_err
    assert code == 2, (argv, err)
    assert len(err.strip().splitlines()) == 1, (argv, err)
    assert "Traceback" not in err, err
    assert option in err, (argv, err)
    return err


def test_every_subcommand_is_in_the_table(folder):
    assert set(LEAVES) == set(_prefixes(folder))


def test_every_option_has_help_and_no_default_none(capsys):
    for path, p in LEAVES.items():
        for a in p._actions:
            assert a.help and a.help != argparse.SUPPRESS, (path, a.dest)
        with pytest.raises(SystemExit) as info:
            main([*path, "--help"])
        assert info.value.code == 0
        text = capsys.readouterr().out
        assert "(default: None)" not in text, path
        assert "default: False" not in text, path


def test_version(capsys):
    from nhswim import __version__

    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"nhswim {__version__}"


def test_every_value_option_is_checked():
    unchecked, unbounded = [], []
    for path, p in LEAVES.items():
        for a in _value_actions(p):
            numbers = [a.value, a.count] if isinstance(a, GridRange) else [a.type]
            if all(isinstance(t, Number) for t in numbers):
                if not all(math.isfinite(t.hi) or t.cap is not None for t in numbers):
                    unbounded.append(f"nhswim {' '.join(path)} {a.option_strings}")
                continue
            if a.choices:
                continue
            if a.type in PATH_AND_TEXT_TYPES or a.dest in FREE_TEXT:
                continue
            unchecked.append(f"nhswim {' '.join(path)} {a.option_strings or a.dest}")
    assert not unchecked, f"options that take a value with no range check: {unchecked}"
    assert not unbounded, f"numeric options with no upper bound or size cap: {unbounded}"


def test_every_size_cap_can_be_lifted():
    """A subcommand with a capped option offers --allow-large (the message names it)."""
    for path, p in LEAVES.items():
        capped = [a for a in _value_actions(p)
                  if (isinstance(a.type, Number) and a.type.cap is not None)
                  or (isinstance(a, GridRange) and a.count.cap is not None)]  # fmt: skip
        if capped:
            assert any("--allow-large" in a.option_strings for a in p._actions), path


def _bad_numbers(t: Number) -> list[str]:
    bad = ["nan", "inf", "-inf", "abc", "1e400"]
    if math.isfinite(t.lo):
        bad.append(repr(t.lo - 1.0) if t.kind is float else str(int(t.lo) - 1))
        if t.lo_open:
            bad.append(repr(t.lo))
    if math.isfinite(t.hi):
        bad.append(f"{t.hi * 10 + 1:g}" if t.hi > 0 else "1")
    else:  # huge: refused by the size cap (every option has a bound or a cap)
        bad.append(str(int(t.cap or 0) * 10 + 10))
    if t.kind is int:
        bad.append("2.5")
    return bad


def _cases(folder: Path):
    """``(argv, option)`` for every bad value of every numeric option and choice."""
    prefixes = _prefixes(folder)
    for path, p in LEAVES.items():
        base = [*path, *prefixes[path]]
        for a in _value_actions(p):
            if not a.option_strings:
                continue
            opt = a.option_strings[0]
            n = a.nargs if isinstance(a.nargs, int) else 1
            if isinstance(a, GridRange):
                good = ["0.5", "0.5", "2"]
                for i, t in enumerate((a.value, a.value, a.count)):
                    for b in _bad_numbers(t):
                        vals = list(good)
                        vals[i] = b
                        yield [*base, opt, *vals], opt
            elif isinstance(a.type, Number):
                for b in _bad_numbers(a.type):
                    yield [*base, opt, *([b] * n)], opt
            elif a.choices:
                yield [*base, opt, "no-such-choice"], opt


def test_bad_values_of_every_option_exit_2(folder, no_compute, capsys):
    cases = list(_cases(folder))
    assert len(cases) > 400  # every subcommand's options, not a handful
    for argv, option in cases:
        _assert_refused(argv, _run(argv, capsys), option)


def test_allow_large_lifts_each_cap(folder, no_compute, capsys):
    """Past the cap with --allow-large, the call reaches the computation."""
    prefixes = _prefixes(folder)
    reached = 0
    for path, p in LEAVES.items():
        for a in _value_actions(p):
            t = a.count if isinstance(a, GridRange) else a.type
            if not (isinstance(t, Number) and t.cap is not None and t.cap + 1 <= t.hi):
                continue
            if path in {("cfd", "resume"), ("cfd", "run")}:
                continue  # the stand-in needs a real run folder; the cap check is the same
            opt, big = a.option_strings[0], str(int(t.cap) + 1)
            vals = ["0.5", "0.5", big] if isinstance(a, GridRange) else [big]
            argv = [*path, *prefixes[path], opt, *vals]
            code, err = _run(argv, capsys)
            assert code == 2 and "--allow-large" in err and opt in err, (argv, err)
            with pytest.raises(Computed):
                main([*argv, "--allow-large"])
            reached += 1
    assert reached >= 6


#: The cases named in the issue, and the path and combination checks: (argv, option).
ISSUE_CASES = [
    (["simulate", "--out-dir", "/proc/forbidden"], "--out-dir"),
    (["simulate", "--out", "/proc/forbidden/x.csv"], "--out"),
    (["simulate", "--plot", "/proc/forbidden/x.png"], "--plot"),
    (["periodic", "--out", "/proc/forbidden/x.csv"], "--out"),
    (["sweep", "--out", "/proc/forbidden/x.csv"], "--out"),
    (["simulate", "--out", "/dev/null"], "--out"),
    (["simulate", "--omega", "1e300"], "--omega"),
    (["simulate", "--periods", "100000000"], "--periods"),
    (["simulate", "--periods", "100000", "--samples-per-period", "1000"], "--periods"),
    (["hb", "--harmonics", "100"], "--harmonics"),
    (["hb", "--harmonics", "100000"], "--harmonics"),
    (["sweep", "--a-range", "0.1", "0.2", "1e12"], "--a-range"),
    (["sweep", "--a-range", "0.1", "0.2", "1000", "--omega-range", "1", "2", "1000"],
     "--a-range"),
    (["sweep", "--elements", "2000", "--degree", "9"], "--elements"),
    (["periodic", "--elements", "1000000"], "--elements"),
    (["periodic", "--elements", "2000", "--degree", "9"], "--elements"),
    (["cfd", "bench", "--nx", "100000", "--ny", "100000"], "--nx"),
    (["cfd", "bench", "--nx", "2000", "--ny", "100000"], "--nx"),
    (["cfd", "resume", "/nonexistent"], "folder"),
    (["cfd", "status", "/nonexistent"], "folder"),
    (["cfd", "run", "cavity", "x", "--options", "/nonexistent.json"], "--options"),
    (["cfd", "run", "cavity", "x", "--t-end", "1e6", "--snapshot-interval", "1e-3"],
     "--snapshot-interval"),
    (["validate", "/nonexistent"], "RUNDIR"),
    (["calibrate", "--target-speed", "0.5", "--drag-range", "3", "1"], "--drag-range"),
    (["simulate", "--initial", "v=1"], "--initial"),
    (["simulate", "--swimmer", "sleigh", "--plot", "x.png"], "--plot"),
    (["simulate", "--swimmer", "sleigh", "--initial", "x_dot=nan"], "--initial"),
    (["simulate", "--swimmer", "sleigh", "--initial", "x_dot"], "--initial"),
]  # fmt: skip


@pytest.mark.parametrize("argv, option", ISSUE_CASES, ids=[" ".join(a) for a, _ in ISSUE_CASES])
def test_issue_cases_exit_2(argv, option, no_compute, capsys):
    if "/proc/forbidden" in " ".join(argv) and not Path("/proc").is_dir():
        pytest.skip("needs a /proc that refuses new files")
    _assert_refused(argv, _run(argv, capsys), option)


def test_outputs_are_never_folders_devices_or_link_targets(tmp_path, no_compute, capsys):
    target = tmp_path / "outside.csv"
    target.write_text("keep me\n")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    for argv, option in [
        (["simulate", "--out", str(link)], "--out"),
        (["simulate", "--out", str(tmp_path)], "--out"),
        (["simulate", "--out-dir", str(a_file)], "--out-dir"),
        (["periodic", "--out", str(link)], "--out"),
        (["sweep", "--out", str(link)], "--out"),
        (["sweep", "--out", str(tmp_path / "map.xlsx")], "--out"),
        (["simulate", "--out", str(tmp_path / "missing" / "deeper" / "x.txt")], "--out"),
    ]:
        _assert_refused(argv, _run(argv, capsys), option)
    assert link.is_symlink() and target.read_text() == "keep me\n"
    assert not (tmp_path / "missing").exists()  # nothing created for a refused call


def test_parquet_without_pyarrow_is_refused_before_computing(tmp_path, no_compute, capsys):
    import importlib.util

    if importlib.util.find_spec("pyarrow") or importlib.util.find_spec("fastparquet"):
        pytest.skip("a Parquet engine is installed")
    for argv, option in [
        (["sweep", "--out", str(tmp_path / "map.parquet")], "--out"),
        (["cfd", "run", "cavity", str(tmp_path / "r"), "--parquet"], "--parquet"),
    ]:
        assert "pyarrow" in _assert_refused(argv, _run(argv, capsys), option)


def test_write_atomic_replaces_only_regular_files(tmp_path):
    old = tmp_path / "old.csv"
    old.write_text("old\n")
    write_atomic(old, lambda tmp: tmp.write_text("new\n"))
    assert old.read_text() == "new\n" and sorted(os.listdir(tmp_path)) == ["old.csv"]
    link = tmp_path / "link.csv"
    link.symlink_to(old)
    from nhswim.cli import UsageError

    with pytest.raises(UsageError):
        write_atomic(link, lambda tmp: tmp.write_text("through the link\n"))
    assert old.read_text() == "new\n"

    def fails(tmp):
        tmp.write_text("half")
        raise OSError("disk full")

    with pytest.raises(OSError):
        write_atomic(old, fails)
    assert old.read_text() == "new\n" and sorted(os.listdir(tmp_path)) == ["link.csv", "old.csv"]


#: Real processes: the console script's exit status and stderr, nothing stubbed.
SUBPROCESS_CASES = [
    (["simulate", "--periods", "100000000"], "--periods"),
    (["hb", "--harmonics", "100000"], "--harmonics"),
    (["cfd", "resume", "/nonexistent"], "folder"),
    (["cfd", "run", "cavity", "/proc/forbidden"], "folder"),
    (["cfd", "run", "cavity", "{a_file}"], "folder"),
    (["cfd", "bench", "--nx", "100000", "--ny", "100000"], "--nx"),
]


def test_subprocess_cases(tmp_path):
    a_file = tmp_path / "a_file"
    a_file.write_text("not a folder\n")
    procs = []
    for argv, option in SUBPROCESS_CASES:  # started together: the imports dominate
        argv = [s.format(a_file=a_file) for s in argv]
        if "/proc/forbidden" in argv and not Path("/proc").is_dir():
            continue
        cmd = [sys.executable, "-m", "nhswim.cli", *argv]
        procs.append((argv, option, subprocess.Popen(cmd, stdout=subprocess.PIPE,
                      stderr=subprocess.PIPE, text=True, cwd=tmp_path)))  # fmt: skip
    for argv, option, proc in procs:
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 2, (argv, err)
        assert len(err.strip().splitlines()) == 1, err
        assert "Traceback" not in err and option in err, err
    assert a_file.read_text() == "not a folder\n"
