"""Code generator: expression trees -> Python functions over numpy arrays or floats.

The tree is compiled by building a Python ``ast`` tree from these nodes only
(spec text never reaches ``compile``): each declared name becomes a local
variable read from the argument arrays, each function the numpy (or, on the
1-D fast path, the float) form of its :data:`~.functions.FUNCTIONS` entry,
bound in a globals mapping without builtins. The result runs at the speed of
hand-written numpy code, which is what lets the spec layer cost nothing at
run time.

On the float fast path, ``a ** b`` is ``math.pow``, which raises where the
power has no real value (a negative base to a fractional power) instead of
returning a complex number; the caller then falls back to numpy, which gives
NaN, and the simulator reports the non-finite value.
"""
from __future__ import annotations

import ast
import math
from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

from .functions import FUNCTIONS
from .nodes import Binary, Call, Const, Name, Node, Num, Unary, map_children, names, walk

# ---------------------------------------------------------------- compiler
_BINOPS = {"+": ast.Add, "-": ast.Sub, "*": ast.Mult, "/": ast.Div, "**": ast.Pow}
_CMPOPS = {"<": ast.Lt, "<=": ast.LtE, ">": ast.Gt, ">=": ast.GtE, "==": ast.Eq, "!=": ast.NotEq}


def _globals():
    import numpy as np

    table = {f"_f_{f.name}": f.vector(np) for f in FUNCTIONS.values()}
    return {"__builtins__": {}, **table, "_f_float": np.float64, "_np_empty": np.empty, "_np_shape": np.shape}


def _scalar_globals():
    import numpy as np

    table = {f"_f_{f.name}": f.scalar for f in FUNCTIONS.values()}
    return {"__builtins__": {}, **table, "_f_pow": math.pow, "_np_array": np.array, "_scalar": True}


def _load(name: str) -> ast.Name:
    return ast.Name(id=name, ctx=ast.Load())


def _to_ast(node: Node, local: Mapping[str, str]) -> ast.expr:
    if isinstance(node, Const):
        return _load(f"_c{node.index}")
    if isinstance(node, Num):
        return ast.Constant(value=float(node.value))
    if isinstance(node, Name):
        return _load(local[node.id])
    if isinstance(node, Unary):
        op = ast.USub() if node.op == "-" else ast.UAdd()
        return ast.UnaryOp(op=op, operand=_to_ast(node.operand, local))
    if isinstance(node, Call):
        args = [_to_ast(a, local) for a in node.args]
        if node.fn in ("min", "max") and len(args) > 2:
            acc = args[0]
            for a in args[1:]:
                acc = ast.Call(func=_load(f"_f_{node.fn}"), args=[acc, a], keywords=[])
            return acc
        return ast.Call(func=_load(f"_f_{node.fn}"), args=args, keywords=[])
    if node.op in _CMPOPS:
        # comparisons give 0.0/1.0 so that they mix with arithmetic like the interpreter
        cmp = ast.Compare(left=_to_ast(node.left, local), ops=[_CMPOPS[node.op]()],
                          comparators=[_to_ast(node.right, local)])
        return ast.BinOp(left=cmp, op=ast.Mult(), right=ast.Constant(value=1.0))
    return ast.BinOp(left=_to_ast(node.left, local), op=_BINOPS[node.op](), right=_to_ast(node.right, local))


@dataclass(frozen=True)
class Symbol:
    """Where a declared name is read from: argument ``arg`` at ``index`` (None: the argument itself)."""

    arg: str
    index: int | None = None


def compile_vector(exprs: Sequence[Node], symbols: Mapping[str, Symbol], args: Sequence[str],
                   definitions: Sequence[tuple[str, Node]] = (), shape_from: str | None = None,
                   name: str = "fn", static: str | None = None, labels: Sequence[str] = ()) -> Callable:
    """Compile expressions into ``f(*args) -> ndarray`` of shape ``(len(exprs),) + batch``.

    The returned function takes a fast path for 1-D arguments: the same tree
    compiled over Python floats and the ``math`` functions (numpy scalars are
    several times slower per operation); on a domain or overflow error
    (``sqrt`` of a negative number, division by zero) it falls back to the
    numpy version, which gives NaN/inf as numpy does.

    With ``static`` (the parameter argument, e.g. ``"p"``), every subtree that
    depends on that argument only is hoisted out of the fast path:
    ``f.bind(p)`` returns ``g(*other_args)`` with those values computed once,
    which is what a careful hand-written right-hand side does with its
    constants.

    Parameters
    ----------
    exprs : the trees of the vector's components, in order.
    symbols : declared name -> :class:`Symbol` (which argument, which row).
    args : argument names of the compiled function, e.g. ``("t", "x", "u", "p")``.
    definitions : ``(name, tree)`` pairs evaluated in order before ``exprs``;
        each may use the symbols and the earlier definitions.
    shape_from : argument whose trailing shape (``a.shape[1:]``) is the batch
        shape of the result; ``None`` for a 1-D result.
    static : argument whose subexpressions are hoisted (see above).
    labels : the source text of each expression, kept as ``f.labels`` for
        messages (which expression gave a non-finite value).
    """
    vec = _compile(exprs, symbols, args, definitions, shape_from, name, scalar=False)
    if shape_from is None:
        vec.labels = tuple(labels)
        return vec
    pos = [i for i, a in enumerate(args) if any(s.arg == a and s.index is not None for s in symbols.values())]
    if static is None:
        fast = _compile(exprs, symbols, args, definitions, shape_from, name + "_point", scalar=True)
    else:
        fast, prepare, core = _compile_hoisted(exprs, symbols, args, definitions, name, static)

    def fn(*a):
        for i in pos:
            if getattr(a[i], "ndim", 0) != 1:
                return vec(*a)
        try:
            return fast(*a)
        except (ValueError, ZeroDivisionError, OverflowError):
            return vec(*a)

    fn.__name__ = name
    fn.labels = tuple(labels)
    fn.vectorized = vec
    if static is not None:
        k = list(args).index(static)

        def bind(pv):
            """The function of the other arguments with ``static`` fixed to ``pv`` (1-D)."""
            try:
                consts = prepare(pv)
            except (ValueError, ZeroDivisionError, OverflowError):
                consts = None

            if consts is None:
                def bound(*rest):
                    return vec(*(rest[:k] + (pv,) + rest[k:]))
            elif len(args) == 4 and k == 3:  # the plant signature (t, x, u, p)
                def bound(t, x, u):
                    try:
                        return core(t, x, u, consts)
                    except (ValueError, ZeroDivisionError, OverflowError):
                        return vec(t, x, u, pv)
            else:
                def bound(*rest):
                    try:
                        return core(*rest, consts)
                    except (ValueError, ZeroDivisionError, OverflowError):
                        return vec(*(rest[:k] + (pv,) + rest[k:]))
            return bound

        fn.bind = bind
    return fn


def _key(node) -> tuple:
    """Structural identity of a tree (positions ignored)."""
    if isinstance(node, Num):
        return ("n", node.value)
    if isinstance(node, Name):
        return ("v", node.id)
    if isinstance(node, Const):
        return ("c", node.index)
    if isinstance(node, Unary):
        return ("u", node.op, _key(node.operand))
    if isinstance(node, Binary):
        return ("b", node.op, _key(node.left), _key(node.right))
    return ("f", node.fn) + tuple(_key(a) for a in node.args)


def _compile_hoisted(exprs, symbols, args, definitions, name, static):
    """(fast, prepare, core): the fast path split into a parameter stage and a state stage."""
    static_names = {n for n, s in symbols.items() if s.arg == static}
    consts: list[Node] = []          # trees over static symbols and Const refs of earlier entries
    index: dict[tuple, int] = {}
    def_const: dict[str, int] = {}   # static definition name -> const index

    def add(tree) -> Const:
        key = _key(tree)
        if key not in index:
            index[key] = len(consts)
            consts.append(tree)
        return Const(index[key])

    def is_static(node) -> bool:
        return all(n.id in static_names or n.id in def_const for n in names(node))

    def subst(node):
        """Static names and definitions → their Const; used inside const trees."""
        if isinstance(node, Name) and node.id in def_const:
            return Const(def_const[node.id])
        return map_children(node, subst)

    def rewrite(node):
        if isinstance(node, Num):
            return node
        if is_static(node):
            if isinstance(node, Name) and node.id in def_const:
                return Const(def_const[node.id])
            return add(subst(node))
        return map_children(node, rewrite)

    dyn_defs = []
    for dname, tree in definitions:
        if is_static(tree):
            def_const[dname] = add(subst(tree)).index
        else:
            dyn_defs.append((dname, rewrite(tree)))
    dyn_exprs = [rewrite(t) for t in exprs]
    fast = _compile(exprs, symbols, args, definitions, None, name + "_point", scalar=True)
    # prepare(p) -> list of constants, in dependency order
    body: list[ast.stmt] = [ast.Assign(targets=[ast.Name(id=f"_a_{static}", ctx=ast.Store())],
                                       value=ast.Call(func=ast.Attribute(value=_load(f"_a_{static}"), attr="tolist",
                                                                         ctx=ast.Load()), args=[], keywords=[]))]
    local: dict[str, str] = {}
    for i, (sym_name, sym) in enumerate(symbols.items()):
        if sym.arg == static:
            local[sym_name] = f"_v{i}"
            body.append(ast.Assign(targets=[ast.Name(id=f"_v{i}", ctx=ast.Store())],
                                   value=ast.Subscript(value=_load(f"_a_{static}"),
                                                       slice=ast.Constant(value=sym.index), ctx=ast.Load())))
    for j, tree in enumerate(consts):
        body.append(ast.Assign(targets=[ast.Name(id=f"_c{j}", ctx=ast.Store())], value=_to_ast(tree, local)))
    body.append(ast.Return(value=ast.List(elts=[_load(f"_c{j}") for j in range(len(consts))], ctx=ast.Load())))
    prepare = _finish(body, [static], name + "_prepare", _scalar_globals())
    # core(other args..., c)
    rest = [a for a in args if a != static]
    dyn_symbols = {n: s for n, s in symbols.items() if s.arg != static}
    core_body: list[ast.stmt] = []
    used = set()
    for tree in [t for _, t in dyn_defs] + dyn_exprs:
        used.update(n.id for n in names(tree))
        used.update(f"_c{c.index}" for c in walk(tree) if isinstance(c, Const))
    for j in range(len(consts)):
        if f"_c{j}" in used:
            core_body.append(ast.Assign(targets=[ast.Name(id=f"_c{j}", ctx=ast.Store())],
                                        value=ast.Subscript(value=_load("_a__consts"), slice=ast.Constant(value=j),
                                                            ctx=ast.Load())))
    inner = _compile(dyn_exprs, dyn_symbols, rest, dyn_defs, None, name + "_core", scalar=True, body=core_body)
    core = _finish(inner, rest + ["_consts"], name + "_core", _scalar_globals())
    return fast, prepare, core


def _compile(exprs, symbols, args, definitions, shape_from, name, scalar: bool, body: list | None = None):
    """Build the function (or, with a ``body`` prefix given, return the full statement list)."""
    local: dict[str, str] = {}
    prefix = body is not None
    body = list(body or [])
    # keep only the definitions the expressions need (directly or through other definitions)
    needed = {n.id for tree in exprs for n in names(tree)}
    kept = []
    for dname, tree in reversed(list(definitions)):
        if dname in needed:
            kept.append((dname, tree))
            needed.update(n.id for n in names(tree))
    definitions = kept[::-1]
    used: set[str] = set()
    for tree in [t for _, t in definitions] + list(exprs):
        used.update(n.id for n in names(tree))
    if scalar:
        # 1-D arguments as Python lists of floats: x = x.tolist()
        for a in args:
            if any(sy.arg == a and sy.index is not None for sy in symbols.values()):
                conv = ast.Call(func=ast.Attribute(value=_load(f"_a_{a}"), attr="tolist", ctx=ast.Load()),
                                args=[], keywords=[])
                body.append(ast.Assign(targets=[ast.Name(id=f"_a_{a}", ctx=ast.Store())], value=conv))
    for i, (sym_name, sym) in enumerate(symbols.items()):
        if sym_name not in used:
            continue
        var = f"_v{i}"
        local[sym_name] = var
        val: ast.expr = _load(f"_a_{sym.arg}")
        if sym.index is not None:
            val = ast.Subscript(value=val, slice=ast.Constant(value=sym.index), ctx=ast.Load())
        body.append(ast.Assign(targets=[ast.Name(id=var, ctx=ast.Store())], value=val))
    for j, (dname, tree) in enumerate(definitions):
        var = f"_d{j}"
        body.append(ast.Assign(targets=[ast.Name(id=var, ctx=ast.Store())], value=_to_ast(tree, local)))
        local[dname] = var
    if scalar:
        items = ast.List(elts=[_to_ast(tree, local) for tree in exprs], ctx=ast.Load())
        body.append(ast.Return(value=ast.Call(func=_load("_np_array"), args=[items], keywords=[])))
        if prefix:
            return body
        return _finish(body, args, name, _scalar_globals())
    k = len(exprs)
    shape: ast.expr = ast.Tuple(elts=[ast.Constant(value=k)], ctx=ast.Load())
    if shape_from is not None:
        trailing = ast.Subscript(
            value=ast.Call(func=_load("_np_shape"), args=[_load(f"_a_{shape_from}")], keywords=[]),
            slice=ast.Slice(lower=ast.Constant(value=1)), ctx=ast.Load())
        shape = ast.BinOp(left=shape, op=ast.Add(), right=trailing)
    body.append(ast.Assign(targets=[ast.Name(id="_out", ctx=ast.Store())],
                           value=ast.Call(func=_load("_np_empty"), args=[shape], keywords=[])))
    for i, tree in enumerate(exprs):
        target = ast.Subscript(value=_load("_out"), slice=ast.Constant(value=i), ctx=ast.Store())
        body.append(ast.Assign(targets=[target], value=_to_ast(tree, local)))
    body.append(ast.Return(value=_load("_out")))
    return _finish(body, args, name, _globals())


class _ScalarCalls(ast.NodeTransformer):
    """Over Python floats, ``where`` becomes a conditional expression (no call), ``**`` ``math.pow``."""

    def visit_BinOp(self, node: ast.BinOp):
        self.generic_visit(node)
        if isinstance(node.op, ast.Pow):
            return ast.Call(func=_load("_f_pow"), args=[node.left, node.right], keywords=[])
        return node

    def visit_Call(self, node: ast.Call):
        self.generic_visit(node)
        if isinstance(node.func, ast.Name) and node.func.id == "_f_where":
            c, a, b = node.args
            return ast.IfExp(test=c, body=a, orelse=b)
        return node


def _finish(body, args, name, namespace):
    if namespace.get("_scalar"):
        body = [_ScalarCalls().visit(stmt) for stmt in body]
    fn = ast.FunctionDef(
        name=name, args=ast.arguments(posonlyargs=[], args=[ast.arg(arg=f"_a_{a}") for a in args],
                                      kwonlyargs=[], kw_defaults=[], defaults=[]),
        body=body, decorator_list=[], returns=None, type_params=[])
    module = ast.Module(body=[fn], type_ignores=[])
    ast.fix_missing_locations(module)
    # safe: an ast built above from the checked expression tree, never spec text
    exec(compile(module, f"<fdd {name}>", "exec"), namespace)  # safe: see above
    return namespace[name]
