#!/usr/bin/env -S uv run --script
# /// script
# dependencies = ["nox>=2025.2.9"]
# ///
"""Developer tasks: ``nox -s tests``, ``lint``, ``docs``, ``benchmarks``.

Each session installs the package into its own virtual environment, so the
sessions test what a user installs (``.ci/run`` is the CI entry point).
"""

from __future__ import annotations

import nox

nox.needs_version = ">=2025.2.9"
nox.options.default_venv_backend = "uv|virtualenv"

PYTHON = ["3.11", "3.12", "3.13"]


@nox.session(python=PYTHON)
def tests(session: nox.Session) -> None:
    """The test suite (doctests included) on the installed package."""
    session.install(".[test]")
    session.run("python", "-P", "-m", "pytest", "-q", *session.posargs)


@nox.session
def lint(session: nox.Session) -> None:
    """ruff (lint and format check) and mypy on the model half."""
    session.install("ruff>=0.5", "mypy>=1.10", "pandas-stubs", ".")
    session.run("ruff", "check", "nhswim", "tests", "studies", "benchmarks")
    session.run("ruff", "format", "--check", "nhswim", "tests", "studies", "benchmarks")
    session.run("mypy")


@nox.session
def docs(session: nox.Session) -> None:
    """The Sphinx site with warnings as errors."""
    session.install(".[docs]")
    session.run(
        "sphinx-build",
        "-W",
        "-n",
        "--keep-going",
        "-q",
        "-b",
        "html",
        "docs",
        "docs/_build/html",
        env={"MPLBACKEND": "Agg"},
    )


@nox.session(default=False)
def benchmarks(session: nox.Session) -> None:
    """The low-order benchmarks (IDAS vs SciPy, verification, steady map, HB)."""
    session.install(".[test]")
    for script in ("work_precision", "verify_low_order", "steady_map", "hb_convergence"):
        session.run("python", f"benchmarks/{script}.py", env={"MPLBACKEND": "Agg"})


if __name__ == "__main__":
    nox.main()
