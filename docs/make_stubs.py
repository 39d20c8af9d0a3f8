"""Write the API pages' stub files (``docs/reference``, ``docs/cfd/reference``).

The stubs are committed so that a documentation build never writes into the
source tree. Run this after adding or removing a public name on an API page::

    python docs/make_stubs.py          # rewrite the stubs
    python docs/make_stubs.py --check  # exit 1 if a stub is missing, stale or extra

The stubs are what ``sphinx-autogen`` writes with the templates in
``docs/_templates``.
"""

from __future__ import annotations

import argparse
import filecmp
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
#: API page -> the folder its autosummary toctree names
PAGES = {"api.rst": "reference", os.path.join("cfd", "api.rst"): os.path.join("cfd", "reference")}


def _autogen(page: str, out: str) -> None:
    subprocess.run(
        [
            sys.executable,
            "-m",
            "sphinx.ext.autosummary.generate",
            "--templates",
            os.path.join(HERE, "_templates"),
            "--output-dir",
            out,
            os.path.join(HERE, page),
        ],
        check=True,
        stdout=subprocess.DEVNULL,
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare, write nothing")
    args = parser.parse_args(argv)
    stale = []
    for page, folder in PAGES.items():
        target = os.path.join(HERE, folder)
        with tempfile.TemporaryDirectory() as tmp:
            _autogen(page, tmp)
            new = set(os.listdir(tmp))
            old = set(os.listdir(target)) if os.path.isdir(target) else set()
            differ = sorted(
                (new ^ old)
                | {
                    f
                    for f in new & old
                    if not filecmp.cmp(os.path.join(tmp, f), os.path.join(target, f), shallow=False)
                }
            )
            if args.check:
                stale += [os.path.join(folder, f) for f in differ]
                continue
            if os.path.isdir(target):
                shutil.rmtree(target)
            shutil.copytree(tmp, target)
            print(f"{folder}: {len(new)} stubs ({len(differ)} changed)")
    if stale:
        print("stale API stubs (run python docs/make_stubs.py):", *stale, sep="\n  ")
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
