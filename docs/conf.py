"""Sphinx configuration for the nhswim documentation."""

from __future__ import annotations

import os
from importlib.metadata import version as _version

os.environ.setdefault("MPLBACKEND", "Agg")

project = "nhswim"
author = "nhswim developers"
copyright = "2026, nhswim developers"
release = _version("nhswim")
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.intersphinx",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    # MathJax served from the built site, not from a CDN: the docs read offline
    "sphinx-mathjax-offline",
]

# Every cross-reference must resolve (CI also passes -n): a broken link is an
# error, not a silent plain-text fallback.
nitpicky = True

# The API pages' stub files are committed (docs/reference, docs/cfd/reference)
# so that a build never writes into the source tree; regenerate them with
# ``python docs/make_stubs.py`` after adding a public name (a missing stub is
# a build warning, hence an error in CI).
autosummary_generate = False
autodoc_typehints = "none"
autodoc_default_options = {"member-order": "bysource"}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()

# Intersphinx without the network: the inventories are committed under
# docs/_inventories, written by ``python docs/make_inventories.py`` from the
# installed packages (docs/_inventories/README.md), each paired with the
# documentation of the version it was written for.
_INV = os.path.join(os.path.dirname(os.path.abspath(__file__)), "_inventories")
intersphinx_mapping = {
    "python": ("https://docs.python.org/3.11/", os.path.join(_INV, "python.inv")),
    "numpy": ("https://numpy.org/doc/2.4/", os.path.join(_INV, "numpy.inv")),
    "scipy": ("https://docs.scipy.org/doc/scipy-1.17.1/", os.path.join(_INV, "scipy.inv")),
    "pandas": (
        "https://pandas.pydata.org/pandas-docs/version/3.1.2/",
        os.path.join(_INV, "pandas.inv"),
    ),
    "matplotlib": ("https://matplotlib.org/3.11.2/", os.path.join(_INV, "matplotlib.inv")),
}

# Names that no committed inventory holds: CasADi publishes no Sphinx
# inventory and its API pages have no per-object addresses, and the optional
# dependencies (pyarrow, dask, tqdm, numba, xarray) are not linked. Each entry
# is a target nitpicky may leave unresolved.
nitpick_ignore_regex = [
    (r"py:.*", r"casadi(\..*)?"),
    (r"py:.*", r"(pyarrow|dask|distributed|tqdm|numba|xarray|threadpoolctl)(\..*)?"),
]

templates_path = ["_templates"]
exclude_patterns = ["_build", "_inventories", "Thumbs.db", ".DS_Store"]

html_theme = "pydata_sphinx_theme"
html_title = "nhswim"
html_static_path = ["_static"]
html_css_files = ["nhswim.css"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    # the six top-level sections (index.rst) all in the navigation bar
    "header_links_before_dropdown": 6,
}
# the top-level pages without sub-pages have no section navigation to show
html_sidebars = {"references": [], "development": []}
mathjax3_config = {"tex": {"macros": {"dd": r"\mathrm{d}"}}}


# --- generated content -------------------------------------------------------
# The theory page shows the equations as the package prints them and the
# gallery shows the studies' figures: both are produced at build time by the
# package itself, so the pages cannot drift from the code. They are written
# into the build folder, never into the source tree; pages name them through
# the ``{generated}`` prefix, which is replaced by the relative path to that
# folder when a page is read.
#
# Each study is cached: it reruns only when its key changes (the study's
# script, the package's version and code (docstrings aside), the committed data the
# studies read, and the keys of the studies it reads from). Force a rerun of
# every study with ``NHSWIM_DOCS_RERUN=1``; put the folder elsewhere (to share
# it between build folders) with ``NHSWIM_DOCS_CACHE=DIR``.
import contextlib  # noqa: E402
import hashlib  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402

_HERE = os.path.dirname(os.path.abspath(__file__))
_ROOT = os.path.dirname(_HERE)

#: the studies in the order they run, each with the studies whose output it reads
_STUDIES: dict[str, tuple[str, ...]] = {
    "varied_a_xdot_full": (),
    "varied_a_lambda_ss": (),
    "thrust_vs_stroke": (),
    "varied_a_theta_ss": (),
    "frequency_response": (),
    "hb_accuracy": (),
    "chain_phase_lag": (),
    "free_vs_slot_head": (),
    "optimal_gait": (),
    "validation_fig7": (),
    "validation_fig8_9": (),
    "validation_figA1": (),
    "validation_fig10": (),
    "validation_table2": (),
    "validation_summary": (
        "validation_fig7",
        "validation_fig8_9",
        "validation_figA1",
        "validation_fig10",
        "validation_table2",
    ),
    "validation_fn_gap": (),
    "cfd_convergence": (),
    "cfd_grid_convergence": (),
    "cfd_bracket": (),
    "landing_figure": (),
    "cfd_performance": (),
}
#: committed data that studies read (hashed into every key)
_DATA_DIRS = ("docs/validation/_static", "docs/cfd/_static")


def _generated_dir(app) -> str:
    return os.environ.get("NHSWIM_DOCS_CACHE") or os.path.join(app.doctreedir, "nhswim-generated")


def _tree_digest(root: str, suffixes: tuple[str, ...]) -> str:
    h = hashlib.sha256()
    for base, dirs, files in sorted(os.walk(root)):
        dirs.sort()
        for name in sorted(files):
            if name.endswith(suffixes):
                path = os.path.join(base, name)
                h.update(os.path.relpath(path, root).encode())
                h.update(_file_digest(path).encode())
    return h.hexdigest()


def _code_digest(package_dir: str) -> str:
    """Digest of the package's code with docstrings left out.

    A docstring edit does not change what a study computes, so it does not
    make the studies rerun; any change to the code does.
    """
    import ast

    h = hashlib.sha256()
    for base, dirs, files in sorted(os.walk(package_dir)):
        dirs.sort()
        for name in sorted(f for f in files if f.endswith(".py")):
            path = os.path.join(base, name)
            with open(path, "rb") as fh:
                tree = ast.parse(fh.read())
            for node in ast.walk(tree):
                body = getattr(node, "body", None)
                if (
                    isinstance(body, list)
                    and body
                    and isinstance(body[0], ast.Expr)
                    and isinstance(body[0].value, ast.Constant)
                    and isinstance(body[0].value.value, str)
                ):
                    body[0] = ast.Pass()
            h.update(os.path.relpath(path, package_dir).encode())
            h.update(ast.dump(tree).encode())
    return h.hexdigest()


def _file_digest(path: str) -> str:
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


def _write_equations(gen: str) -> None:
    from nhswim import Params, SlotCarModel

    model = SlotCarModel(Params.table1())
    blocks = {
        "equations_full.tex": model.equations().latex(),
        "equations_cubic.tex": model.truncated().equations().latex(),
        "equations_full.txt": str(model.equations()),
        "equations_cubic.txt": str(model.truncated().equations()),
    }
    for name, text in blocks.items():
        with open(os.path.join(gen, name), "w") as fh:
            if name.endswith(".tex"):
                body = "\n".join("   " + line for line in text.splitlines())
                fh.write(".. math::\n\n   \\begin{aligned}\n" + body + "\n   \\end{aligned}\n")
            else:
                fh.write(".. code-block:: text\n\n")
                fh.write("\n".join("   " + line for line in text.splitlines()) + "\n")


def _run_studies(gen: str) -> None:
    import runpy

    from sphinx.util import logging

    import nhswim

    log = logging.getLogger("nhswim.docs")
    out = os.path.join(gen, "studies")
    cache = os.path.join(gen, "cache")
    os.makedirs(out, exist_ok=True)
    os.makedirs(cache, exist_ok=True)
    common = hashlib.sha256()
    common.update(nhswim.__version__.encode())
    common.update(_code_digest(os.path.dirname(nhswim.__file__)).encode())
    for d in _DATA_DIRS:
        common.update(_tree_digest(os.path.join(_ROOT, d), (".csv", ".json")).encode())
    rerun = os.environ.get("NHSWIM_DOCS_RERUN", "") not in ("", "0")
    keys: dict[str, str] = {}
    for study, deps in _STUDIES.items():
        script = os.path.join(_ROOT, "studies", f"{study}.py")
        h = hashlib.sha256(common.digest())
        h.update(_file_digest(script).encode())
        for dep in deps:
            h.update(keys[dep].encode())
        keys[study] = h.hexdigest()
        record_path = os.path.join(cache, f"{study}.json")
        if not rerun and os.path.exists(record_path):
            with open(record_path) as fh:
                record = json.load(fh)
            files = record.get("files", {})
            if record.get("key") == keys[study] and all(
                os.path.exists(os.path.join(out, f)) and _file_digest(os.path.join(out, f)) == d
                for f, d in files.items()
            ):
                log.info("nhswim docs: study %s is up to date (cached)", study)
                continue
        before = {f: os.stat(os.path.join(out, f)).st_mtime_ns for f in os.listdir(out)}
        start = time.perf_counter()
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            runpy.run_path(script, run_name="nhswim_docs")["run"](out)
        written = sorted(
            f for f in os.listdir(out) if before.get(f) != os.stat(os.path.join(out, f)).st_mtime_ns
        )
        with open(os.path.join(cache, f"{study}.log"), "w") as fh:
            fh.write(printed.getvalue())
        record = {
            "key": keys[study],
            "files": {f: _file_digest(os.path.join(out, f)) for f in written},
        }
        tmp = record_path + ".tmp"
        with open(tmp, "w") as fh:
            json.dump(record, fh, indent=1)
        os.replace(tmp, record_path)
        log.info("nhswim docs: study %s ran in %.1f s", study, time.perf_counter() - start)


def _generate(app) -> None:
    gen = _generated_dir(app)
    os.makedirs(gen, exist_ok=True)
    _write_equations(gen)
    _run_studies(gen)


def _point_at_generated(app, docname: str, source: list[str]) -> None:
    """Replace ``{generated}/`` by the path from the page to the generated folder.

    Only the prefix followed by a slash is replaced, so that a page can name
    the prefix itself.
    """
    if "{generated}/" in source[0]:
        page_dir = os.path.dirname(os.path.join(app.srcdir, docname))
        rel = os.path.relpath(_generated_dir(app), page_dir).replace(os.sep, "/")
        source[0] = source[0].replace("{generated}/", rel + "/")


# --- source pages' links back to the API pages --------------------------------
# viewcode gives each highlighted module one "documented as" module name, that
# of the first object it met (``nhswim`` for ``nhswim.model._mechanics``,
# through ``nhswim.Mechanism``), and builds every "[docs]" link of the page
# from it, so an object of the same file documented under another module
# (``nhswim.model.ConstrainedEquations``) got the anchor
# ``#nhswim.ConstrainedEquations``, which no page has.  The module each object
# was documented under is recorded here and the links are rewritten with it.
import re as _re  # noqa: E402


def _record_documented_module(app, doctree) -> None:
    from sphinx import addnodes
    from sphinx.ext.viewcode import _get_full_modname

    seen = getattr(app.env, "_nhswim_documented_as", None)
    if seen is None:
        seen = app.env._nhswim_documented_as = {}
    for objnode in doctree.findall(addnodes.desc):
        if objnode.get("domain") != "py":
            continue
        for signode in objnode:
            if not isinstance(signode, addnodes.desc_signature):
                continue
            module, fullname = signode.get("module"), signode.get("fullname")
            if not module or not fullname:
                continue
            source = _get_full_modname(module, fullname)
            if source:
                seen.setdefault((source, fullname), module)


def _merge_documented_module(app, env, docnames, other) -> None:
    seen = getattr(env, "_nhswim_documented_as", None)
    if seen is None:
        seen = env._nhswim_documented_as = {}
    for key, module in getattr(other, "_nhswim_documented_as", {}).items():
        seen.setdefault(key, module)


_BACKLINK = _re.compile(r'(<a class="viewcode-back" href="[^"#]*#)([^"]+)(")')


def _viewcode_pages(app):
    from sphinx.ext import viewcode

    seen = getattr(app.env, "_nhswim_documented_as", {})
    modules = getattr(app.env, "_viewcode_modules", {})
    for pagename, context, template in viewcode.collect_pages(app):
        modname = pagename.removeprefix(viewcode.OUTPUT_DIRNAME + "/").replace("/", ".")
        entry = modules.get(modname)
        if entry and "body" in context:
            refname = entry[3]

            def fix(m, modname=modname, refname=refname):
                name = m.group(2).removeprefix(refname + ".")
                module = seen.get((modname, name), refname)
                return f"{m.group(1)}{module}.{name}{m.group(3)}"

            context["body"] = _BACKLINK.sub(fix, context["body"])
        yield pagename, context, template


def setup(app):
    app.connect("builder-inited", _generate)
    app.connect("source-read", _point_at_generated)
    app.connect("doctree-read", _record_documented_module)
    app.connect("env-merge-info", _merge_documented_module)
    from sphinx.ext import viewcode

    listeners = app.events.listeners.get("html-collect-pages", [])
    for listener in list(listeners):
        if listener.handler is viewcode.collect_pages:
            app.disconnect(listener.id)
    app.connect("html-collect-pages", _viewcode_pages)
