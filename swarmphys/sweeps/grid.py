"""The grid of a sweep: which scenario parameters vary, over which values, and the runs that follow.

A parameter is any field of a table of the scenario (``robot``, ``coverage``, ``dispatch`` or a
table added later): the list is read from the dataclasses, so a new key can be swept without
touching this module. ``radius`` and ``visibility`` are ``robot.radius`` and ``robot.visibility``
under their command-line names; seeds are their own axis. Values are written
``start:stop:count`` (``count`` evenly spaced values, both ends included) or as a comma list.
"""

from __future__ import annotations

import dataclasses
import difflib
import hashlib
import itertools
import math
import re
import typing
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from swarmphys.scenario.spec import Scenario, ScenarioError, validate

__all__ = [
    "SHORT_NAMES",
    "Cell",
    "Grid",
    "GridError",
    "Param",
    "Value",
    "apply_overrides",
    "build_grid",
    "parse_seeds",
    "parse_set",
    "parse_values",
    "run_id",
    "sweepable",
]

Value = float | int | str | bool
SHORT_NAMES = {"radius": ("robot", "radius"), "visibility": ("robot", "visibility")}
_SEED = ("coverage", "seed")  # swept through --seeds, never through --set
_SIG_DIGITS = 12  # values are rounded to this many significant digits: 0.15, not 0.15000000000000002
_RANGE_RE = re.compile(r"^([^:]*):([^:]*):([^:]*)$")


class GridError(ValueError):
    """A bad range, value or parameter name: one line, shown as is (the CLI exits 2)."""


@dataclass(frozen=True)
class Param:
    """One sweepable scenario parameter: its name on the command line, its table and key, its type."""

    name: str  # "radius", "visibility" or "section.key"
    section: str
    key: str
    kind: type  # float, int, str or bool


@dataclass(frozen=True)
class Cell:
    """One run of the sweep: the swept values (in grid order), its seed and a stable identifier."""

    values: tuple[tuple[str, Value], ...]
    seed: int
    run_id: str  # unique in the grid, safe as a file name; the key that --resume matches on
    cell_index: int  # position of the value combination (all seeds of a combination share it)


@dataclass(frozen=True)
class Grid:
    """Swept parameters with their values, and the seeds; every combination is run once per seed."""

    params: tuple[tuple[Param, tuple[Value, ...]], ...]
    seeds: tuple[int, ...]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p, _ in self.params)

    def cells(self) -> list[Cell]:
        """Every run, in grid order: the first parameter varies slowest, seeds fastest."""
        out = []
        combos = itertools.product(*(vals for _, vals in self.params))
        for index, combo in enumerate(combos):
            values = tuple(zip(self.names, combo, strict=True))
            for seed in self.seeds:
                out.append(Cell(values, seed, run_id(values, seed), index))
        return out

    def describe(self) -> dict[str, Any]:
        """The grid as plain JSON data (what --resume compares)."""
        return {"parameters": {p.name: list(vals) for p, vals in self.params}, "seeds": list(self.seeds)}


# --------------------------------------------------------------------------- parameters


def _scalar(hint: Any) -> type | None:
    """float, int, str or bool for a field of that type (a mode of text values counts as str), or
    of that type or None (a key whose default is computed, like dispatch.wheelbase); None for
    anything else (points, lists)."""
    args = [a for a in typing.get_args(hint) if a is not type(None)]
    kind = args[0] if len(args) == 1 and type(None) in typing.get_args(hint) else hint
    if typing.get_origin(kind) is typing.Literal and all(isinstance(a, str) for a in typing.get_args(kind)):
        return str  # a mode (coverage.rules, dispatch.law): its values are checked by the scenario
    return kind if kind in (float, int, str, bool) else None


def sweepable(scn: Scenario) -> dict[str, Param]:
    """Every parameter that can be swept, by name: the scalar fields of each table of the scenario."""
    out: dict[str, Param] = {}
    for f in dataclasses.fields(scn):
        table = getattr(scn, f.name)
        if not dataclasses.is_dataclass(table) or isinstance(table, type):
            continue
        hints = typing.get_type_hints(type(table))
        for g in dataclasses.fields(table):
            kind = _scalar(hints.get(g.name))
            if kind is not None and (f.name, g.name) != _SEED:
                out[f"{f.name}.{g.name}"] = Param(f"{f.name}.{g.name}", f.name, g.name, kind)
    for short, (section, key) in SHORT_NAMES.items():
        full = out.pop(f"{section}.{key}")
        out[short] = replace(full, name=short)
    return out


def _param(name: str, known: Mapping[str, Param]) -> Param:
    if name in known:
        return known[name]
    for short, (section, key) in SHORT_NAMES.items():
        if name == f"{section}.{key}":
            raise GridError(f"--set {name}: sweep it with --{short}")
    if name == ".".join(_SEED):
        raise GridError(f"--set {name}: sweep seeds with --seeds")
    close = difflib.get_close_matches(name, list(known), n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    names = ", ".join(sorted(n for n in known if "." in n))
    raise GridError(f"--set {name}: unknown scenario parameter{hint}; sweepable: {names}")


def apply_overrides(scn: Scenario, overrides: Iterable[tuple[Param, Value]]) -> Scenario:
    """The scenario with the given parameter values, validated (raises ScenarioError)."""
    tables: dict[str, dict[str, Value]] = {}
    for p, v in overrides:
        tables.setdefault(p.section, {})[p.key] = v
    changed = {section: replace(getattr(scn, section), **kv) for section, kv in tables.items()}
    return validate(replace(scn, **changed))


# --------------------------------------------------------------------------- values


def _round(x: float) -> float:
    return float(f"{x:.{_SIG_DIGITS}g}") if math.isfinite(x) else x


def _number(option: str, text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise GridError(f"{option}: {text.strip()!r} is not a number") from None
    if not math.isfinite(x):
        raise GridError(f"{option}: {text.strip()!r} is not a finite number")
    return x


def _convert(option: str, raw: Any, kind: type) -> Value:
    """One value as the parameter's type: numbers from text or numbers, bools from true/false."""
    if kind is str:
        if not isinstance(raw, str) or not raw.strip():
            raise GridError(f"{option}: expected a non-empty text value, got {raw!r}")
        return raw.strip()
    if kind is bool:
        if isinstance(raw, bool):
            return raw
        text = str(raw).strip().lower()
        if text not in ("true", "false"):
            raise GridError(f"{option}: expected true or false, got {raw!r}")
        return text == "true"
    if isinstance(raw, bool):
        raise GridError(f"{option}: expected a number, got {raw!r}")
    x = _number(option, raw) if isinstance(raw, str) else float(raw)
    if not math.isfinite(x):
        raise GridError(f"{option}: {raw!r} is not a finite number")
    if kind is int:
        if x != round(x):
            raise GridError(f"{option}: {raw!r} is not an integer")
        return round(x)
    return _round(x)


def _range(option: str, text: str, kind: type) -> list[Any]:
    """start:stop:count -> count evenly spaced values from start to stop (both included)."""
    m = _RANGE_RE.match(text)
    assert m is not None
    if kind not in (float, int):
        raise GridError(f"{option}: {text!r}: a start:stop:count range needs a numeric parameter")
    start, stop = _number(option, m[1]), _number(option, m[2])
    try:
        count = int(m[3])
    except ValueError:
        raise GridError(f"{option}: {text!r}: count {m[3].strip()!r} is not a whole number") from None
    if count < 1:
        raise GridError(f"{option}: {text!r}: count must be at least 1, got {count}")
    if count > 1 and start >= stop:
        raise GridError(f"{option}: {text!r}: start must be below stop for a count of {count}")
    return [float(x) for x in np.linspace(start, stop, count)]


def parse_values(option: str, spec: str | Sequence[Any], kind: type = float) -> tuple[Value, ...]:
    """Values from "start:stop:count", "a,b,c" or a sequence, converted to kind; no repeats."""
    if isinstance(spec, str):
        text = spec.strip()
        if not text:
            raise GridError(f"{option}: no values given")
        if ":" in text and not _RANGE_RE.match(text):
            raise GridError(f"{option}: {text!r}: expected start:stop:count or a comma list")
        raw: list[Any] = _range(option, text, kind) if ":" in text else text.split(",")
    else:
        raw = list(spec)
    if not raw:
        raise GridError(f"{option}: no values given")
    values = tuple(_convert(option, v, kind) for v in raw)
    seen: set[Value] = set()
    for v in values:
        if v in seen:
            raise GridError(f"{option}: value {v!r} appears twice (a run would be repeated)")
        seen.add(v)
    return values


def parse_seeds(spec: int | str | Sequence[int]) -> tuple[int, ...]:
    """--seeds: a count N (seeds 1..N) or a comma list of seeds (a single seed is written "7,")."""
    count: int | None = None
    if isinstance(spec, str) and "," not in spec:
        try:
            count = int(spec)
        except ValueError:
            raise GridError(f"--seeds: {spec.strip()!r} is not a whole number") from None
    elif isinstance(spec, int) and not isinstance(spec, bool):
        count = spec
    if count is not None:
        if count < 1:
            raise GridError(f"--seeds: the number of seeds must be at least 1, got {count}")
        return tuple(range(1, count + 1))
    assert not isinstance(spec, int)
    items = [s for s in spec.split(",") if s.strip()] if isinstance(spec, str) else list(spec)
    seeds = parse_values("--seeds", items, int)
    bad = [s for s in seeds if int(s) < 0]
    if bad:
        raise GridError(f"--seeds: seeds must be at least 0, got {bad[0]}")
    return tuple(int(s) for s in seeds)


def build_grid(
    scn: Scenario,
    *,
    radius: str | Sequence[float] | None = None,
    visibility: str | Sequence[float] | None = None,
    params: Mapping[str, str | Sequence[Any]] | None = None,
    seeds: int | str | Sequence[int] = 1,
) -> Grid:
    """The grid over scn: radius and visibility always come first (the scenario's value when not
    swept), then the other parameters in the order given. Each value is checked alone against the
    scenario (a value that can never run is bad input, ScenarioError); combinations that fail
    together (visibility <= 2 radius) become error rows when they run."""
    known = sweepable(scn)
    axes: list[tuple[Param, tuple[Value, ...]]] = []
    for name, spec, here in (
        ("radius", radius, scn.robot.radius),
        ("visibility", visibility, scn.robot.visibility),
    ):
        values = parse_values(f"--{name}", spec, float) if spec is not None else (_round(here),)
        axes.append((known[name], values))
    for name, spec in (params or {}).items():
        p = _param(name, known)
        if p.name in ("radius", "visibility"):
            raise GridError(f"--set {name}: sweep it with --{p.name}")
        axes.append((p, parse_values(f"--set {name}", spec, p.kind)))
    for p, values in axes:
        for v in values:
            try:
                apply_overrides(scn, [(p, v)])
            except ScenarioError as err:
                raise ScenarioError(err.file, err.key, f"{err.problem} (swept value {p.name}={v})") from None
    return Grid(tuple(axes), parse_seeds(seeds))


def parse_set(items: Iterable[str]) -> dict[str, str]:
    """--set section.key=v1,v2 options as {name: values text}; a name given twice is refused."""
    out: dict[str, str] = {}
    for item in items:
        name, eq, values = item.partition("=")
        name = name.strip()
        if not eq or not name:
            raise GridError(
                f"--set {item}: expected section.key=values, e.g. coverage.rules=thesis,swarmphys"
            )
        if name in out:
            raise GridError(f"--set {name}: given twice")
        out[name] = values
    return out


# --------------------------------------------------------------------------- run identifiers

_SLUG_BAD = re.compile(r"[^A-Za-z0-9.+-]")
_SHORT = {"radius": "r", "visibility": "v"}


def _show(v: Value) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:.{_SIG_DIGITS}g}"
    return str(v)


def run_id(values: Sequence[tuple[str, Value]], seed: int) -> str:
    """A readable file-safe name for a run, e.g. ``r0.25_v5_coverage.rules-thesis_s1``.

    Values that had to be altered to be safe in a file name get a short hash of the exact values,
    so two different runs never share an identifier.
    """
    parts, altered = [], False
    for name, value in values:
        shown = _show(value)
        safe = _SLUG_BAD.sub("~", shown)
        altered |= safe != shown
        parts.append(f"{_SHORT[name]}{safe}" if name in _SHORT else f"{name}-{safe}")
    parts.append(f"s{seed}")
    slug = "_".join(parts)
    if altered:
        exact = repr([(n, v) for n, v in values])
        slug += "_" + hashlib.sha256(exact.encode()).hexdigest()[:8]
    return slug
