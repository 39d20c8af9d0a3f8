"""The command line's parser is built without the solvers' libraries.

Each check runs in a fresh interpreter and reads its ``sys.modules``: the
subcommands of :mod:`nhswim.cli` (``_model``, ``_steady``, ``_validate``)
and of ``nhswim cfd`` register their options from light modules only, the
heavy imports happen inside the command handlers.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import nhswim

#: What building the parser must not import.
HEAVY = (
    "casadi",
    "scipy",
    "pandas",
    "matplotlib",
    "numpy",
    "nhswim.cfd.flow.solver",
    "nhswim.cfd.runs.cases",
)


def _loaded_after(code: str) -> list[str]:
    """The modules of :data:`HEAVY` that ``code`` leaves imported, in a fresh interpreter."""
    root = str(Path(nhswim.__file__).resolve().parents[1])
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [root, env.get("PYTHONPATH")]))
    report = f"import json, sys\nprint(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))"
    probe = f"{code}\n{report}"
    out = subprocess.run(
        [sys.executable, "-c", probe], env=env, capture_output=True, text=True, check=True
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_registering_the_low_order_subcommands_imports_no_solver():
    code = (
        "import argparse\n"
        "from nhswim.cli import _model, _steady, _validate\n"
        "sub = argparse.ArgumentParser().add_subparsers()\n"
        "for m in (_model, _steady, _validate):\n"
        "    m.register(sub)\n"
        "assert set(sub.choices) == {'simulate', 'periodic', 'hb', 'sweep', 'calibrate', "
        "'validate'}, sorted(sub.choices)\n"
    )
    assert _loaded_after(code) == []


@pytest.mark.parametrize(
    "argv",
    [
        ["--version"],
        ["--help"],
        ["simulate", "--help"],
        ["sweep", "--help"],
        ["cfd", "--help"],
        ["cfd", "run", "--help"],
    ],
)
def test_main_answers_help_and_version_without_the_solvers(argv):
    code = (
        "import contextlib, io\n"
        "from nhswim.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    try:\n"
        f"        main({argv!r})\n"
        "    except SystemExit as exc:\n"
        "        assert exc.code == 0, exc.code\n"
    )
    assert _loaded_after(code) == []


def test_the_full_parser_imports_no_solver():
    code = (
        "import nhswim.cli\n"
        "parser = nhswim.cli.build_parser()\n"
        "sub = parser._subparsers._group_actions[0]\n"
        "assert 'cfd' in sub.choices and 'simulate' in sub.choices, sorted(sub.choices)\n"
    )
    assert _loaded_after(code) == []
