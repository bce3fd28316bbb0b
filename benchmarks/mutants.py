"""Mutants of a Python module: small plausible mistakes, made on the source text.

Each mutant changes one expression of the module as a programmer's slip would: a comparison
loosened or reversed, an arithmetic or boolean operator swapped, a number nudged, a flag
flipped, a condition negated, `min` for `max`. It is made from the module's syntax tree and
written back into the text at the node's place (byte offsets, so the rest of the file, comments
included, stays as it is). Annotations, f-strings, docstrings and `__all__` are left alone.
"""

from __future__ import annotations

import ast
import copy
import random
import zlib
from collections.abc import Iterator
from dataclasses import dataclass

__all__ = ["Mutant", "mutants", "sample"]

_COMPARE: dict[type[ast.cmpop], type[ast.cmpop]] = {
    ast.Lt: ast.LtE,
    ast.LtE: ast.Lt,
    ast.Gt: ast.GtE,
    ast.GtE: ast.Gt,
    ast.Eq: ast.NotEq,
    ast.NotEq: ast.Eq,
    ast.In: ast.NotIn,
    ast.NotIn: ast.In,
    ast.Is: ast.IsNot,
    ast.IsNot: ast.Is,
}
_BINARY: dict[type[ast.operator], type[ast.operator]] = {
    ast.Add: ast.Sub,
    ast.Sub: ast.Add,
    ast.Mult: ast.Div,
    ast.Div: ast.Mult,
    ast.FloorDiv: ast.Mult,
    ast.Mod: ast.FloorDiv,
    ast.Pow: ast.Mult,
    ast.BitOr: ast.BitAnd,
    ast.BitAnd: ast.BitOr,
}
_SWAP_CALLS = {"min": "max", "max": "min", "any": "all", "all": "any"}


@dataclass(frozen=True)
class Mutant:
    """One mistake: bytes [start, end) of the module's source become `text`."""

    path: str
    line: int
    end_line: int
    start: int
    end: int
    text: str
    what: str

    def apply(self, source: bytes) -> bytes:
        return source[: self.start] + self.text.encode() + source[self.end :]

    @property
    def key(self) -> str:
        return f"{self.path}:{self.line}: {self.what}"


def _skipped(tree: ast.Module) -> set[int]:
    """Ids of the nodes no mutant touches: annotations, f-strings, docstrings, `__all__`."""
    out: set[int] = set()

    def drop(node: ast.AST | None) -> None:
        if node is not None:
            out.update(id(n) for n in ast.walk(node))

    for node in ast.walk(tree):
        if isinstance(node, (ast.AnnAssign, ast.arg)):
            drop(node.annotation)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            drop(node.returns)
            for d in node.decorator_list:
                drop(d)
        elif isinstance(node, ast.ClassDef):
            for d in node.decorator_list:
                drop(d)
        elif (
            isinstance(node, ast.JoinedStr)
            or (
                isinstance(node, ast.Assign)
                and any(isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets)
            )
            or (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "TypeVar")
        ):
            drop(node)
    return out


def _offsets(source: bytes) -> list[int]:
    starts = [0]
    for i, b in enumerate(source):
        if b == 0x0A:
            starts.append(i + 1)
    return starts


def _changes(node: ast.AST) -> Iterator[tuple[ast.AST, str, str]]:
    """(node to replace, its replacement's text, what changed) for one node."""
    if isinstance(node, ast.Compare):
        for k, op in enumerate(node.ops):
            new = _COMPARE.get(type(op))
            if new is not None:
                m = copy.deepcopy(node)
                m.ops[k] = new()
                yield node, f"({ast.unparse(m)})", f"{type(op).__name__} -> {new.__name__}"
    elif isinstance(node, ast.BinOp):
        new_b = _BINARY.get(type(node.op))
        if new_b is not None:
            m = copy.deepcopy(node)
            m.op = new_b()
            yield node, f"({ast.unparse(m)})", f"{type(node.op).__name__} -> {new_b.__name__}"
    elif isinstance(node, ast.BoolOp):
        m = copy.deepcopy(node)
        m.op = ast.Or() if isinstance(node.op, ast.And) else ast.And()
        yield node, f"({ast.unparse(m)})", f"{type(node.op).__name__} -> {type(m.op).__name__}"
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.Not, ast.USub)):
        yield node, f"({ast.unparse(node.operand)})", f"{type(node.op).__name__} dropped"
    elif isinstance(node, ast.Constant) and type(node.value) in (int, float, bool):
        v = node.value
        if isinstance(v, bool):
            yield node, repr(not v), f"{v} -> {not v}"
        elif isinstance(v, int):
            yield node, repr(v + 1), f"{v} -> {v + 1}"
        else:
            new_f = 1.0 if v == 0.0 else v * 1.5
            yield node, repr(new_f), f"{v!r} -> {new_f!r}"
    elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in _SWAP_CALLS:
        yield node.func, _SWAP_CALLS[node.func.id], f"{node.func.id} -> {_SWAP_CALLS[node.func.id]}"
    elif isinstance(node, (ast.If, ast.While)):
        yield node.test, f"(not ({ast.unparse(node.test)}))", "condition negated"
    elif isinstance(node, ast.AugAssign):
        new_a = _BINARY.get(type(node.op))
        if new_a is not None:
            m = copy.deepcopy(node)
            m.op = new_a()
            yield node, ast.unparse(m), f"{type(node.op).__name__}= -> {new_a.__name__}="


def mutants(path: str, source: bytes) -> list[Mutant]:
    """Every mutant of the module (in source order) whose mutated text still compiles."""
    tree = ast.parse(source)
    skip = _skipped(tree)
    docstrings = {
        id(n.body[0].value)
        for n in ast.walk(tree)
        if isinstance(n, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))
        and n.body
        and isinstance(n.body[0], ast.Expr)
        and isinstance(n.body[0].value, ast.Constant)
    }
    lines = _offsets(source)
    out: list[Mutant] = []
    for node in ast.walk(tree):
        if id(node) in skip or id(node) in docstrings:
            continue
        for target, text, what in _changes(node):
            if not hasattr(target, "lineno") or target.end_lineno is None or target.end_col_offset is None:
                continue
            start = lines[target.lineno - 1] + target.col_offset
            end = lines[target.end_lineno - 1] + target.end_col_offset
            m = Mutant(path, target.lineno, target.end_lineno, start, end, text, what)
            try:
                compile(m.apply(source), path, "exec")
            except SyntaxError:
                continue
            out.append(m)
    out.sort(key=lambda m: (m.start, m.what))
    return out


def sample(found: list[Mutant], k: int, seed: int) -> list[Mutant]:
    """At most k of a module's mutants, the same ones for the same seed and module (its path
    seeds the draw), in source order."""
    ordered = sorted(found, key=lambda m: (m.start, m.what))
    if len(ordered) <= k:
        return ordered
    rng = random.Random(seed * 1_000_003 + zlib.crc32(ordered[0].path.encode()))
    return sorted(rng.sample(ordered, k), key=lambda m: (m.start, m.what))
