"""Conditions, the vocabulary that compare and tune specs share: a name mapped to a list of ``--set`` overrides,
whose values may be sized by the arm (``field=effort*F``, ``field=inertia*F``, ``field=mass*F``).

``check_conditions`` reads a spec's conditions once, before any run: an override that names a field or a tag
no scenario has is a typo, one line naming it. ``sized_overrides`` writes the sized values out for one arm; an
override that cannot apply to that arm (a field of another plant variant, no effort limit) is an InputError
for that case alone.
"""

import dataclasses
import re
import typing

import numpy as np
import yaml

from afofc_drake.models.plant_config import make_loop_plant, plant_effort_limits
from afofc_drake.models.robots import mass_matrix_at
from afofc_drake.scenario import Scenario
from afofc_drake.scenario.loading import TAG, TaggedLoader, explain, variants_of
from afofc_drake.validation import InputError

# field=effort*F (per joint, F x its effort limit [N m]), field=inertia*F (per joint, F x its M_jj at home
# [kg m^2]), field=mass*F (one value, F x the arm's moving mass [kg])
SIZED = re.compile(r"^([\w.]+)=(effort|inertia|mass)\*([-+0-9.eE]+)$")


def _field_exists(schema, parts: list[str]) -> bool:
    """Whether some variant of ``schema`` has the dotted field ``parts`` (a union's every variant is tried)."""
    if not parts:
        return True
    hint = typing.get_type_hints(schema).get(parts[0]) if dataclasses.is_dataclass(schema) else None
    if hint is None:
        return False
    if typing.get_origin(hint) is dict:
        return len(parts) <= 2
    if hasattr(hint, "__fields__"):  # a C++ struct of Drake's (SimulatorConfig)
        return len(parts) == 1 or (len(parts) == 2 and parts[1] in {f.name for f in hint.__fields__})
    variants = variants_of(hint)
    if not variants:
        return len(parts) == 1
    return any(_field_exists(v, parts[1:]) for v in variants)


def check_override(item: str, where: str) -> None:
    """InputError naming ``where`` when an override names a field no scenario has, or a tag no variant has (a
    typo); a field that some variant has but this arm's does not is left for the case (a row ``n/a``)."""
    key, sep, value = item.partition("=")
    parts = key.strip().split(".")
    if not sep or not _field_exists(Scenario, parts):
        raise InputError(f"{where}: {item!r} names no scenario field ({'.'.join(parts)}); see docs/scenario.md")
    if SIZED.match(item.replace(" ", "")):
        return
    try:
        raw = yaml.load(value, Loader=TaggedLoader)
    except yaml.YAMLError as err:
        raise InputError(f"{where}: {item!r} is not YAML: {' '.join(str(err).split())}") from err
    if isinstance(raw, dict) and TAG in raw:
        node = Scenario
        for part in parts[:-1]:
            node = typing.get_type_hints(node)[part]
        hint = typing.get_type_hints(node)[parts[-1]] if dataclasses.is_dataclass(node) else None
        variants = {a.__name__: a for a in typing.get_args(hint) if dataclasses.is_dataclass(a)}
        if raw[TAG] not in variants:
            raise InputError(f"{where}: {item!r}: unknown tag !{raw[TAG]}; one of "
                             f"{', '.join('!' + v for v in variants)}")
        found = explain(raw, variants[raw[TAG]], f"{key.strip()}.")
        if found:
            raise InputError(f"{where}: {found}")


def check_conditions(conditions: dict[str, list[str]], where: str) -> None:
    """Every override of every named condition checked (``check_override``); InputError naming it otherwise."""
    for name, overrides in conditions.items():
        if not isinstance(overrides, list):
            raise InputError(f"{where}.{name}: a condition is a list of overrides, got {overrides!r}")
        for item in overrides:
            check_override(item, f"{where}.{name}")


def moving_mass(plant) -> float:
    """[kg] the mass of every body the arm's joints move."""
    context = plant.CreateDefaultContext()
    joints = [j for j in plant.GetJointIndices() if plant.get_joint(j).num_velocities() > 0]
    return float(sum(plant.get_body(b).get_mass(context) for b in plant.GetBodiesKinematicallyAffectedBy(joints)))


def sized_overrides(base: Scenario, overrides: list[str]) -> list[str]:
    """``field=effort*F`` and ``field=inertia*F`` written out per joint, ``field=mass*F`` as one value, for the
    base's arm; others unchanged.

    InputError when the arm declares no effort limit on some joint."""
    out, robot = [], None
    for item in overrides:
        match = SIZED.match(item.replace(" ", ""))
        if match is None:
            out.append(item)
            continue
        field, source, factor = match.group(1), match.group(2), float(match.group(3))
        if source == "mass":
            robot = robot or make_loop_plant(base.plant)
            out.append(f"{field}={factor * moving_mass(robot)!r}")
            continue
        if source == "effort":
            values = plant_effort_limits(base.plant)
            if not np.all(np.isfinite(values)):
                raise InputError(f"{item}: the arm declares no effort limit on some joint")
        else:
            robot = robot or make_loop_plant(base.plant)
            values = np.diag(mass_matrix_at(robot, base.home))
        out.append(f"{field}={[float(v) for v in factor * values]!r}")
    return out


