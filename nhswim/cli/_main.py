"""The ``nhswim`` command-line interface: the parser and the dispatcher.

Subcommands are registered by the module that owns them (:mod:`nhswim.cli`'s
``_model``, ``_steady`` and ``_validate``, and ``nhswim.cfd``'s own ``_cli``); this module only
builds the parser, turns user errors into one line on stderr with exit
status 2, and dispatches.
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Sequence

from nhswim.cli._types import GridRange, Number, UsageError, _fmt, check_caps

__all__ = ["main", "build_parser", "UsageError"]


class HelpFormatter(argparse.HelpFormatter):
    """Help with each option's allowed range and default, where there is one to show.

    ``argparse.ArgumentDefaultsHelpFormatter`` writes ``(default: None)``
    for options whose absence means "the preset's value" or "not written";
    this one writes the default only when it is a value and the help text
    does not already say it, and the range of a checked number (with its
    size cap) when the help text does not state one.
    """

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if action.nargs == 0 or text is argparse.SUPPRESS:
            return text
        parts = []
        t = action.count if isinstance(action, GridRange) else action.type
        if isinstance(t, Number) and not re.search(r"in [\[(]", text):
            cap = f", at most {_fmt(t.cap)} without --allow-large" if t.cap is not None else ""
            if isinstance(action, GridRange):
                parts.append(f"START and STOP {action.value.range_text}; N {t.range_text}{cap}")
            else:
                parts.append(f"{t.range_text}{cap}")
        default = action.default
        if not (default is None or default is argparse.SUPPRESS or "default" in text):
            if isinstance(default, list | tuple):
                shown = " ".join(f"{v:g}" if isinstance(v, float) else str(v) for v in default)
            else:
                shown = f"{default:g}" if isinstance(default, float) else str(default)
            parts.append(f"default: {shown}")
        if not parts or not action.option_strings:
            return text
        return f"{text} ({'; '.join(parts)})".replace("%", "%%").replace("%%(", "%(")


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit status 2."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str):  # noqa: D102 - argparse API
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())}\n")


def _top_parser() -> tuple[argparse.ArgumentParser, argparse._SubParsersAction]:
    """The ``nhswim`` parser with ``--version`` and no subcommand yet."""
    from nhswim import __version__

    parser = _Parser(
        prog="nhswim",
        description="Nonholonomic low-order swimming model and its CFD reference.",
    )
    parser.add_argument(
        "--version", action="version", version=f"nhswim {__version__}", help="print the version"
    )
    sub = parser.add_subparsers(
        dest="command", metavar="COMMAND", parser_class=_Parser, help="what to run"
    )
    sub.required = True
    return parser, sub


def _build() -> argparse.ArgumentParser:
    """The parser with every subcommand."""
    # imported here, not with this module: ``nhswim --version`` needs none of them
    from nhswim.cfd._cli import register as register_cfd
    from nhswim.cli import _model, _steady, _validate

    parser, sub = _top_parser()
    _model.register(sub)
    _steady.register(sub)
    _validate.register(sub)
    register_cfd(sub)
    return parser


def build_parser() -> argparse.ArgumentParser:
    """Build the full ``nhswim`` argument parser with every subcommand.

    Returns
    -------
    argparse.ArgumentParser
        The parser of :func:`nhswim.cli.main`; its errors are one line on
        stderr and exit status 2.

    See Also
    --------
    nhswim.cli.main : Parses with it and runs the subcommand.

    Notes
    -----
    Building it imports none of the solvers nor CasADi, SciPy, pandas or
    Matplotlib: the subcommands import what they run when they run.

    Examples
    --------
    Options not given take the preset's values (Table 1 by default):

    >>> from nhswim.cli import build_parser
    >>> args = build_parser().parse_args(["simulate", "--a", "0.3", "--periods", "20"])
    >>> args.command, args.preset, args.a, args.periods, args.samples_per_period
    ('simulate', 'table1', 0.3, 20, 64)
    """
    return _build()


def _parser_for(argv: Sequence[str]) -> argparse.ArgumentParser:
    """The parser ``main`` needs for ``argv``: as little as answers it."""
    if argv and argv[0] == "--version":  # the version action runs before anything else
        return _top_parser()[0]
    return _build()


def _prog(args: argparse.Namespace) -> str:
    sub = getattr(args, "cfd_command", None)
    return f"nhswim {args.command}" + (f" {sub}" if sub else "")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``nhswim`` console script.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; ``sys.argv[1:]`` when omitted.

    Returns
    -------
    int
        Exit status: 0 on success, 2 on a usage error (bad option, bad
        path, a size above its cap), 1 on a solver failure or an error
        while writing the results, 130 when interrupted.

    See Also
    --------
    nhswim.cli.build_parser : The options of every subcommand.
    nhswim.simulate : What ``nhswim simulate`` runs.

    Examples
    --------
    ``nhswim simulate --periods 3 --json``, three strokes of the Table 1
    swimmer, far from steady:

    >>> import contextlib, io, json
    >>> from nhswim.cli import main
    >>> out = io.StringIO()
    >>> with contextlib.redirect_stdout(out):
    ...     status = main(["simulate", "--periods", "3", "--json"])
    >>> summary = json.loads(out.getvalue())
    >>> status, summary["periods"], summary["steady"], summary["params"]["a"]
    (0, 3, False, 0.2)

    A stroke too wide for the fin constraint is a usage error: with
    Table 1's half lengths, ``l1 cos(a) + l2`` vanishes at
    ``a = acos(-l2 / l1) = 2.09353 rad``:

    >>> err = io.StringIO()
    >>> with contextlib.redirect_stderr(err):
    ...     status = main(["simulate", "--a", "3.0"])
    >>> status
    2
    >>> print(err.getvalue().strip())
    nhswim simulate: error: a = 3.0 is out of range: ... it must be < 2.09353 rad
    """
    from nhswim._provenance import set_command

    words = sys.argv[1:] if argv is None else list(argv)
    set_command(words)
    parser = _parser_for(words)
    args = parser.parse_args(words)
    check_caps(parser, args)
    prog = _prog(args)
    try:
        return int(args.func(args) or 0)
    except BrokenPipeError:  # output piped into e.g. `head`
        sys.stderr.close()
        return 0
    except (UsageError, ValueError) as exc:
        print(f"{prog}: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
    except MemoryError:
        print(f"{prog}: MemoryError: out of memory (use smaller sizes)", file=sys.stderr)
        return 1
    except OSError as exc:  # a file that could not be written after the computation
        name = f" {exc.filename}" if exc.filename else ""
        print(f"{prog}: OSError:{name} {exc.strerror or exc}", file=sys.stderr)
        return 1
    except Exception as exc:  # solver failures: one line, not a traceback
        from nhswim._errors import NhswimError

        if isinstance(exc, NhswimError):
            print(f"{prog}: {type(exc).__name__}: {exc}", file=sys.stderr)
            return 1
        raise
