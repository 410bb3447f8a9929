"""Safe expression language for plant equations.

The language is in four parts, lowest first:

* :mod:`.nodes` — the tree nodes, tree walks and simplifying tree builders;
* :mod:`.functions` — the one table of functions (arity, float and numpy
  forms, derivative rule) that every other part and
  :mod:`fddcli.estimate.symbolic` read;
* :mod:`.syntax` — tokenizer and parser (text -> tree, with bounds on length,
  nesting and height); :mod:`.interp` — the reference interpreter and the
  check of constant subtrees;
* :mod:`.codegen` — the compiler (tree -> Python function over numpy arrays).

This module re-exports the names the rest of fdd uses.
"""
from __future__ import annotations

from .codegen import Symbol, compile_vector
from .functions import FUNCTIONS
from .interp import constant_errors, evaluate
from .nodes import Binary, Call, ExprError, Name, Node, Num, Unary, map_children, names
from .syntax import MAX_HEIGHT, check_names, parse

__all__ = ["FUNCTIONS", "MAX_HEIGHT", "Binary", "Call", "ExprError", "Name", "Node", "Num", "Symbol", "Unary",
           "check_names", "compile_vector", "constant_errors", "evaluate", "map_children", "names", "parse"]
