"""Readable printing of the symbolic equations (plain text and LaTeX).

CasADi prints expressions as graphs with shared sub-expressions (``@1=...``),
which is exact but hard to read. For display the expression graph is
converted to SymPy (an optional dependency, ``pip install nhswim[symbolic]``)
and simplified there; the numerics never go through SymPy.
"""

from __future__ import annotations

import functools

import casadi as ca

__all__ = ["to_sympy", "format_equations"]

_UNARY = {
    ca.OP_NEG: lambda sp, a: -a,
    ca.OP_SIN: lambda sp, a: sp.sin(a),
    ca.OP_COS: lambda sp, a: sp.cos(a),
    ca.OP_TAN: lambda sp, a: sp.tan(a),
    ca.OP_SQ: lambda sp, a: a**2,
    ca.OP_SQRT: lambda sp, a: sp.sqrt(a),
    ca.OP_EXP: lambda sp, a: sp.exp(a),
    ca.OP_LOG: lambda sp, a: sp.log(a),
    ca.OP_FABS: lambda sp, a: sp.Abs(a),
    ca.OP_SIGN: lambda sp, a: sp.sign(a),
    ca.OP_INV: lambda sp, a: 1 / a,
    ca.OP_TWICE: lambda sp, a: 2 * a,
    ca.OP_ASIN: lambda sp, a: sp.asin(a),
    ca.OP_ACOS: lambda sp, a: sp.acos(a),
    ca.OP_ATAN: lambda sp, a: sp.atan(a),
}
_BINARY = {
    ca.OP_ADD: lambda sp, a, b: a + b,
    ca.OP_SUB: lambda sp, a, b: a - b,
    ca.OP_MUL: lambda sp, a, b: a * b,
    ca.OP_DIV: lambda sp, a, b: a / b,
    ca.OP_POW: lambda sp, a, b: a**b,
    ca.OP_CONSTPOW: lambda sp, a, b: a**b,
    ca.OP_ATAN2: lambda sp, a, b: sp.atan2(a, b),
    ca.OP_IF_ELSE_ZERO: lambda sp, a, b: sp.Piecewise((b, sp.Ne(a, 0)), (0, True)),
    ca.OP_NE: lambda sp, a, b: sp.Ne(a, b),
}

#: How the package's symbol names are typeset.
_LATEX_NAMES = {
    "theta": r"\theta",
    "phi": r"\phi",
    "phi_dot": r"\dot\phi",
    "phi_ddot": r"\ddot\phi",
    "m1": "m_1",
    "m2": "m_2",
    "J1": "J_1",
    "J2": "J_2",
    "l1": "l_1",
    "l2": "l_2",
}


_LOCALS: dict = {}


def _import_sympy():
    try:
        import sympy
    except ImportError as exc:  # pragma: no cover - exercised without sympy
        raise ImportError("readable equations need SymPy: pip install 'nhswim[symbolic]'") from exc
    return sympy


def to_sympy(expr: ca.SX):
    """Convert a scalar CasADi ``SX`` expression to a SymPy expression.

    Parameters
    ----------
    expr : casadi.SX
        A scalar expression.

    Returns
    -------
    sympy.Expr
        The same expression; each CasADi symbol becomes a real SymPy symbol
        of the same name.

    Raises
    ------
    ValueError
        When ``expr`` is not a scalar.
    ImportError
        When SymPy is not installed.

    See Also
    --------
    nhswim.model.format_equations : Prints the slot-car equations with it.

    Examples
    --------
    CasADi keeps ``(x^2 - 1) / (x - 1)`` as it is; SymPy cancels it to
    ``x + 1``:

    >>> import casadi as ca
    >>> import sympy
    >>> from nhswim.model import to_sympy
    >>> x = ca.SX.sym("x")
    >>> e = to_sympy((x**2 - 1) / (x - 1))
    >>> e, sympy.cancel(e)
    ((x**2 - 1)/(x - 1), x + 1)
    >>> to_sympy(2.0 * x * ca.sqrt(ca.fabs(x)))  # the 3/2-power drag law
    2*x*sqrt(Abs(x))
    """
    sp = _import_sympy()
    expr = ca.SX(expr)
    if expr.numel() != 1:
        raise ValueError(f"expr must be scalar, got shape {expr.shape}")
    cache: dict[int, object] = {}
    symbols: dict[str, object] = {}

    def conv(e):
        key = e.element_hash()
        if key in cache:
            return cache[key]
        if e.is_symbolic():
            name = e.name()
            out = symbols.setdefault(name, sp.Symbol(name, real=True))
        elif e.is_constant():
            val = float(e)
            out = (
                sp.Integer(int(val))
                if val.is_integer()
                else sp.nsimplify(val, rational=False, tolerance=1e-15)
            )
        else:
            op = e.op()
            if op in _UNARY:
                out = _UNARY[op](sp, conv(e.dep(0)))
            elif op in _BINARY:
                out = _BINARY[op](sp, conv(e.dep(0)), conv(e.dep(1)))
            else:
                raise NotImplementedError(f"CasADi operation {op} has no SymPy translation")
        cache[key] = out
        return out

    return conv(expr)


#: Expressions with more operations than this are printed as derived:
#: SymPy's simplification time grows steeply with size (the general
#: ``m2, J2 != 0`` equations would take minutes).
SIMPLIFY_MAX_OPS = 2000


@functools.lru_cache(maxsize=64)
def _simplified(text: str, small: tuple[str, ...] | None):
    sp = _import_sympy()
    e = sp.sympify(text, locals=_LOCALS)
    if small is not None:
        gens = sorted(
            (s for s in e.free_symbols if s.name in small), key=lambda s: small.index(s.name)
        )
        if not gens:
            return sp.factor(e)
        poly = sp.Poly(sp.expand(e), *gens)
        terms = [
            sp.factor(c) * sp.Mul(*[g**k for g, k in zip(gens, mon, strict=True)])
            for mon, c in sorted(poly.terms(), key=lambda mc: (sum(mc[0]), mc[0]))
        ]
        return sp.Add(*terms, evaluate=False)
    if sp.count_ops(e) > SIMPLIFY_MAX_OPS:
        return e
    return sp.simplify(e)


def _latex_lines(sp, e, names, per_line: int = 3) -> str:
    """LaTeX of ``e``; a long sum is broken into aligned lines of a few terms."""
    if not isinstance(e, sp.Add) or len(e.args) <= per_line + 1:
        return sp.latex(e, symbol_names=names)
    terms = list(e.args)
    pieces = []
    for k, term in enumerate(terms):
        text = sp.latex(term, symbol_names=names)
        if k > 0:
            text = text[1:].lstrip() if text.startswith("-") else text
            text = ("- " if sp.latex(term, symbol_names=names).startswith("-") else "+ ") + text
        pieces.append(text)
    lines = [" ".join(pieces[i : i + per_line]) for i in range(0, len(pieces), per_line)]
    return " \\\\\n&\\quad ".join(lines)


def format_equations(eqs, style: str = "text", simplify: bool = True) -> str:
    """Format the reduced slot-car equations ``vdot``, ``thetadot``, ``lambda``.

    Parameters
    ----------
    eqs : SlotCarEquations
        Full or truncated equations.
    style : {"text", "latex"}
        Plain text (SymPy's string form, or CasADi's when SymPy is missing)
        or LaTeX (``align`` environment body).
    simplify : bool
        Simplify (full model) or expand (truncated model) before printing.

    Returns
    -------
    str
        One line per equation (``vdot``, ``thetadot``, ``lambda``).

    Raises
    ------
    ValueError
        On an unknown ``style``.
    ImportError
        For ``style="latex"`` without SymPy.

    See Also
    --------
    nhswim.model.to_sympy : The conversion to SymPy.
    nhswim.SlotCarEquations : ``str()`` and ``latex()`` call this.
    nhswim.SlotCarModel : ``equations()`` gives the equations to print.

    Examples
    --------
    The linear truncation of the head's turning rate,
    ``-(v sin(theta + phi) + l2 phi_dot) / (l1 cos(phi) + l2)`` to first
    order in the angles and rates, and of the forward acceleration
    (drag only). Printed as derived here: simplifying (the default) takes
    from a fraction of a second for these to most of a minute for the full
    equations.

    >>> from nhswim import Params, SlotCarModel
    >>> from nhswim.model import format_equations
    >>> eqs = SlotCarModel(Params.table1()).equations().truncated(1)
    >>> for line in format_equations(eqs, simplify=False).splitlines()[:2]:
    ...     print(line)
    vdot = -D/m1
    thetadot = -(l2*phi_dot + v*(phi + theta))/(l1 + l2)
    """
    if style not in ("text", "latex"):
        raise ValueError(f"style = {style!r}: allowed values are 'text' and 'latex'")
    rows = (("vdot", r"\dot v"), ("thetadot", r"\dot\theta"), ("lambda", r"\lambda"))
    try:
        sp = _import_sympy()
    except ImportError:
        if style == "latex":
            raise
        return "\n".join(f"{k} = {eqs.expressions[k]}" for k, _ in rows)
    small = tuple(eqs.small) if eqs.order is not None else None
    out = []
    for key, tex in rows:
        e = to_sympy(eqs.expressions[key])
        if simplify:
            e = _simplified(sp.srepr(e), small)
        if style == "text":
            out.append(f"{key} = {e}")
        else:
            names = {s: _LATEX_NAMES.get(s.name, s.name) for s in e.free_symbols}
            out.append(f"{tex} &= {_latex_lines(sp, e, names)}")
    return ("\n" if style == "text" else " \\\\\n").join(out)
