"""The error a bad scenario file raises, and the small checks of one value each (formats.md).

Every check names the file and the key, so a message points at the line to fix; parsing and
validation share them, which keeps one wording for one problem.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from typing import Any

__all__ = [
    "Point",
    "ScenarioError",
    "as_closed",
    "as_list",
    "as_point",
    "as_points",
    "boolean",
    "fmt_point",
    "in_range",
    "integer",
    "is_real",
    "join_key",
    "number",
    "one_of",
    "show",
]

Point = tuple[float, float]


class ScenarioError(ValueError):
    """A scenario file that breaks a rule of formats.md: names the file, the key and the problem."""

    def __init__(self, file: str, key: str, problem: str) -> None:
        self.file, self.key, self.problem = file, key, problem
        super().__init__(f"{file}: {key}: {problem}")


def show(value: Any) -> str:
    """A value as the message quotes it: TOML-like, short."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, Mapping):
        return "a table"
    text = repr(list(value)) if isinstance(value, tuple) else repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def fmt_point(p: Point) -> str:
    """A point as messages write it: (x, y)."""
    return f"({p[0]:g}, {p[1]:g})"


def join_key(prefix: str, key: str) -> str:
    """The dotted key of key inside the table prefix ("" at the top level)."""
    return f"{prefix}.{key}" if prefix else key


def is_real(value: Any) -> bool:
    """A real number that is not a bool (TOML's true is not 1)."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def number(file: str, key: str, value: Any) -> float:
    """A finite real number (not a bool, not a string)."""
    if not is_real(value):
        raise ScenarioError(file, key, f"expected a number, got {show(value)}")
    if not math.isfinite(value):
        raise ScenarioError(file, key, f"expected a finite number, got {show(value)}")
    return float(value)


def in_range(
    file: str,
    key: str,
    value: Any,
    lo: float,
    hi: float = math.inf,
    open_lo: bool = False,
    open_hi: bool = False,
) -> float:
    """A number within [lo, hi]; open_lo / open_hi exclude the ends."""
    x = number(file, key, value)
    if (x > lo if open_lo else x >= lo) and (x < hi if open_hi else x <= hi):
        return x
    if hi == math.inf:
        need = f"greater than {lo:g}" if open_lo else f"at least {lo:g}"
    else:
        need = f"{'strictly ' if open_lo else ''}between {lo:g} and {hi:g}"
    raise ScenarioError(file, key, f"must be {need}, got {x:g}")


def integer(file: str, key: str, value: Any, minimum: int) -> int:
    """An integer (not a bool) of at least minimum."""
    if not isinstance(value, numbers.Integral) or isinstance(value, bool):
        raise ScenarioError(file, key, f"expected an integer, got {show(value)}")
    if value < minimum:
        raise ScenarioError(file, key, f"must be at least {minimum}, got {value}")
    return int(value)


def boolean(file: str, key: str, value: Any) -> bool:
    """true or false."""
    if not isinstance(value, bool):
        raise ScenarioError(file, key, f"expected true or false, got {show(value)}")
    return value


def one_of(file: str, key: str, value: Any, choices: tuple[str, ...]) -> str:
    """One of the values of a mode, e.g. 'swarmphys' or 'thesis'."""
    if value not in choices:
        allowed = " or ".join(repr(c) for c in choices)
        raise ScenarioError(file, key, f"expected {allowed}, got {show(value)}")
    return str(value)


def as_point(file: str, key: str, value: Any) -> Point:
    """A point [x, y] of two finite numbers."""
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ScenarioError(file, key, f"expected a point [x, y], got {show(value)}")
    return (number(file, f"{key}[0]", value[0]), number(file, f"{key}[1]", value[1]))


def as_list(file: str, key: str, value: Any, what: str) -> list[Any]:
    """A TOML array; what names the expected contents in the message."""
    if not isinstance(value, (list, tuple)):
        raise ScenarioError(file, key, f"expected {what}, got {show(value)}")
    return list(value)


def as_points(file: str, key: str, value: Any) -> tuple[Point, ...]:
    """A list of points [[x, y], ...]."""
    items = as_list(file, key, value, "a list of points [[x, y], ...]")
    return tuple(as_point(file, f"{key}[{i}]", p) for i, p in enumerate(items))


def as_closed(file: str, key: str, value: Any) -> tuple[Point, ...]:
    """Polygon vertices; a last vertex that repeats the first is dropped."""
    pts = as_points(file, key, value)
    return pts[:-1] if len(pts) > 1 and pts[0] == pts[-1] else pts
