"""The [coverage] options of `swarmphys run`: one flag per field of :class:`CoverageParams`.

The flags are read from the dataclass, as sweeps/grid.py reads the sweepable parameters: a field
`p_rim` is the flag `--p-rim` of the field's type (a bool is `--x/--no-x`), so a new field is a
flag without touching this module. The tables below say only what a field needs beyond its name
and type: its help text, or that the command line leaves it to the scenario file. A mode's
choices are the values of its Literal type in the scenario spec (RULES, SOURCE_PROTOCOLS).
Every flag defaults to None: unset, the file's value stands.
"""

from __future__ import annotations

import argparse
import dataclasses
import typing
from typing import Any

from swarmphys.scenario import CoverageParams

__all__ = ["COVERAGE_OPTIONS", "add_coverage_options", "coverage_overrides"]

# The robot's sensor counts N_s and N_a (7.2, 7.3) belong to the robot model: scenario file only.
_FILE_ONLY = frozenset({"touch_sensors", "directions"})

# Flags not spelled after their field.
_FLAGS = {"max_wall_s": "--max-wall"}

_HELP = {
    "rules": "deployment rules",
    "seed": "fixes every random choice (overrides [coverage] seed)",
    "max_robots": "robots the base stations can emit in all (default: 10 x the floor's area bound, >= 100)",
    "max_cycles": "deployment cycles at most (default: 20 x max-robots + 100)",
    "max_wall_s": "seconds of wall-clock time the coverage phase may take (default: 600 + 0.5 x area bound)",
    "stall_cycles": "cycles in a row with no robot placed and no fence item closed that end the run "
    "(default: 4 x max-robots)",
    "p_rim": "probability of removing a redundant robot a cycle",
    "p_failure": "probability that a random robot fails per cycle",
    "placement_noise": "r_p: standard deviation of placement error",
    "bearing_noise": "standard deviation of every bearing, radians",
    "full_check_every": "cycles between whole-graph fence checks",
    "frontier_only": "fictitious exceptions skip the fence test (forgetting factor, 8.1.4)",
    "parallel_bases": "base stations deploy in the same step (8.1.5)",
    "relax_junction": "relax the mesh where two base stations' networks meet",
    "second_chances": "(swarmphys rules) wall-following drives: a second chance for an item a "
    "wall stopped, push movers round wall corners",
    "screen_second_chances": "(swarmphys rules) no second chance where the first drive met a wall "
    "head on that robots watch both ways",
    "skip_followed_walls": "(swarmphys rules) no second chance along a wall its robot already "
    "followed from the same slot, as far both ways",
    "second_chances_at_once": "(swarmphys rules) second chances a step may run at once, their "
    "drives apart (1: one per base station)",
    "source_protocol": "how base stations share a step: a base with no item of its own takes one "
    "too (share, the swarmphys rules' default) or deploys only items closest to it (closest, 8.1.5)",
    "motion": "how drives are realised: ideal (the goal's world point, driven to) or homing "
    "(bearing-only visual homing on the camera, touch ring and odometry, 7.2.2)",
    "odometry_drift": "(homing) odometry's relative error per metre travelled",
}

COVERAGE_OPTIONS: tuple[str, ...] = tuple(
    f.name for f in dataclasses.fields(CoverageParams) if f.name not in _FILE_ONLY
)
"""The CoverageParams fields that `swarmphys run` takes as flags, in the dataclass's order."""


def _kind(hint: Any) -> tuple[type, tuple[Any, ...] | None]:
    """The argparse type of a field's annotation (None stripped from an optional one) and its
    choices when the annotation is a Literal."""
    args = [a for a in typing.get_args(hint) if a is not type(None)]
    if type(None) in typing.get_args(hint) and len(args) == 1:
        hint = args[0]
    if typing.get_origin(hint) is typing.Literal:
        values = typing.get_args(hint)
        return type(values[0]), values
    return hint, None


def add_coverage_options(p: argparse.ArgumentParser) -> None:
    """A flag for each of :data:`COVERAGE_OPTIONS`, named after its field."""
    hints = typing.get_type_hints(CoverageParams)
    for name in COVERAGE_OPTIONS:
        flag = _FLAGS.get(name, "--" + name.replace("_", "-"))
        kind, choices = _kind(hints[name])
        help_text = _HELP.get(name, f"overrides [coverage] {name}")
        if kind is bool:
            p.add_argument(
                flag, dest=name, action=argparse.BooleanOptionalAction, default=None, help=help_text
            )
        elif choices is not None:
            p.add_argument(flag, dest=name, choices=choices, help=help_text)
        else:
            p.add_argument(flag, dest=name, type=kind, help=help_text)


def coverage_overrides(a: argparse.Namespace) -> dict[str, Any]:
    """The [coverage] keys of the parsed command line (unset options are None: the file's stand)."""
    return {name: getattr(a, name) for name in COVERAGE_OPTIONS}
