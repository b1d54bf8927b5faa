"""Loading a scenario: a preset or a YAML file, then ``--set`` overrides; and dumping one back to YAML.

Every error is one line naming the file (with line and column for a YAML syntax error), the
override, or the field.
"""

import dataclasses
import typing
from pathlib import Path

from pydrake.common.yaml import yaml_dump_typed, yaml_load, yaml_load_typed

from afofc_drake.models.plant_config import plant_home
from afofc_drake.scenario.scenario import Scenario, validate_scenario
from afofc_drake.validation import InputError, yaml_syntax_error

PRESET_DIR = Path(__file__).parent / "presets"


def preset_names() -> list[str]:
    return sorted(p.stem for p in PRESET_DIR.glob("*.yaml"))


def _load(where: str, **kwargs) -> Scenario:
    try:
        return yaml_load_typed(**kwargs)
    except Exception as err:
        if (syntax := yaml_syntax_error(err, where)) is not None:
            raise syntax from err
        if not isinstance(err, (RuntimeError, ValueError, TypeError)):
            raise
        raw = _raw_yaml(kwargs.get("data"), kwargs.get("filename"))
        raise InputError(_list_field_given_a_scalar(raw, kwargs["schema"]) or f"scenario: {err}") from err


def _raw_yaml(data: str | None, filename: str | None):
    try:
        return yaml_load(data=data) if data is not None else yaml_load(filename=filename)
    except Exception:  # noqa: BLE001 (only to improve a message; the typed loader's error stands)
        return None


def _list_field_given_a_scalar(raw, schema, prefix: str = "") -> str | None:
    """The message for a list field (per joint, or Q's 2n entries) given a single value (``yaml_load_typed`` says
    "'float' object is not iterable"), found by walking the untyped YAML along the dataclasses."""
    if not isinstance(raw, dict) or not dataclasses.is_dataclass(schema):
        return None
    hints = typing.get_type_hints(schema)
    for key, value in raw.items():
        hint = hints.get(key)
        if hint is None:
            continue
        if typing.get_origin(hint) is list and not isinstance(value, list):
            return f"{prefix}{key} must be a list (e.g. [{value}, {value}]), got the single value {value!r}"
        found = _list_field_given_a_scalar(value, hint, f"{prefix}{key}.")
        if found:
            return found
    return None


def load_scenario(name_or_path: str, overrides: list[str] = ()) -> Scenario:
    """A preset name (see ``preset_names()``) or a YAML file path, then ``key.sub=value`` overrides."""
    path = Path(name_or_path)
    if name_or_path in preset_names():
        path = PRESET_DIR / f"{name_or_path}.yaml"
    elif not path.is_file():
        raise InputError(f"unknown scenario {name_or_path!r}: not a preset ({', '.join(preset_names())}) "
                         "nor a YAML file")
    scenario = _load(str(path), schema=Scenario, filename=str(path))
    scenario = apply_overrides(scenario, overrides)  # then the per-joint lists are sized by the arm
    return validate_scenario(scenario)


def apply_overrides(scenario: Scenario, overrides: list[str]) -> Scenario:
    """Apply ``a.b.c=value`` strings (value in YAML syntax, e.g. ``gains.KP=[200, 200]``)."""
    for item in overrides:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise InputError(f"override {item!r} must look like field.subfield=value")
        parts = key.strip().split(".")
        tags = _variant_tags(scenario, parts)
        text = value.strip()
        for part, tag in zip(reversed(parts), reversed(tags)):
            text = f"{{{part}: {tag}{text}}}"
        try:
            scenario = yaml_load_typed(data=text, defaults=scenario)
        except Exception as err:
            if (syntax := yaml_syntax_error(err, f"override {key.strip()!r}")) is not None:
                raise InputError(f"{syntax} (in {value.strip()!r})") from err
            if not isinstance(err, (RuntimeError, ValueError, TypeError)):
                raise
            hint = _list_field_given_a_scalar(_raw_yaml(text, None), Scenario)
            raise InputError(f"override {key.strip()!r}: {hint or err}") from err
    return resolve_per_joint(scenario)


def _variant_tags(scenario: Scenario, parts: list[str]) -> list[str]:
    """Per level of ``parts``, the YAML tag of the current variant where the field is a Union.

    For ``plant.name=ur10`` under ``plant: !LibraryRobot`` the ``plant`` level gets ``!LibraryRobot``, so the
    override edits the current variant instead of the untagged (first) type. The last level's value is
    the user's own YAML, which may carry its own tag.
    """
    tags, node = [], scenario
    for i, part in enumerate(parts):
        parent = node
        node = getattr(parent, part, None) if dataclasses.is_dataclass(parent) else None
        hint = typing.get_type_hints(type(parent)).get(part) if dataclasses.is_dataclass(parent) else None
        is_union = typing.get_origin(hint) is typing.Union
        tags.append(f"!{type(node).__name__} " if is_union and i < len(parts) - 1 and node is not None else "")
    return tags


def scenario_from_yaml_text(text: str) -> Scenario:
    return validate_scenario(resolve_per_joint(_load("scenario", schema=Scenario, data=text)))


# Per-joint list fields: one entry applies to every joint. gains.Q has 2n entries: one entry applies to all,
# two entries are (every position weight, every velocity weight).
PER_JOINT_FIELDS = (("gains", "KP"), ("gains", "KD"), ("observer", "H1"), ("observer", "H2"),
                    ("reference", "amplitude"), ("reference", "offset"), ("disturbance", "amplitude"),
                    ("slotine_li", "Lambda"), ("slotine_li", "K"), ("slotine_li", "gamma"), ("joint_scale", "values"), ("friction", "viscous"), ("friction", "coulomb"),
                    ("actuation", "values"))


def resolve_per_joint(scenario: Scenario) -> Scenario:
    """The scenario with its per-joint lists sized by the arm: a one-entry list becomes one entry per joint,
    gains.Q of one or two entries becomes 2n, and an empty reference.offset becomes the arm's own home
    posture (``models.plant_config.plant_home``: the least-coupled posture over the reference's range).
    Lists of any other length are left for ``validate_scenario`` to judge. Returns a new scenario."""
    n = scenario.num_joints
    changes = {}
    for section, field in PER_JOINT_FIELDS:
        value = getattr(getattr(scenario, section), field)
        if len(value) == 1 and n != 1 and not isinstance(value[0], list):
            changes.setdefault(section, {})[field] = list(value) * n
    Q = scenario.gains.Q
    if len(Q) == 1 or (n != 1 and len(Q) == 2):
        changes.setdefault("gains", {})["Q"] = [Q[0]] * n + [Q[-1]] * n
    if not scenario.reference.offset:
        amplitude = changes.get("reference", {}).get("amplitude", scenario.reference.amplitude)
        if len(amplitude) == n:  # else validate_scenario names the amplitude's length
            changes.setdefault("reference", {})["offset"] = plant_home(scenario.plant, amplitude, scenario.reference.wn).tolist()
    if not changes:
        return scenario
    return dataclasses.replace(scenario, **{section: dataclasses.replace(getattr(scenario, section), **fields)
                                            for section, fields in changes.items()})


def dump_scenario(scenario: Scenario) -> str:
    return yaml_dump_typed(scenario)
