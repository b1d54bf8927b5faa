"""Loading a scenario: a preset or a YAML file, then ``--set`` overrides; and dumping one back to YAML.

Every error is one line naming the file (with line and column for a YAML syntax error), the override, or
the field; an unknown tag lists the variants (with a did-you-mean), an unknown field lists its section's
fields, and a file in the shape before ``controller:`` became a variant names the new shape.
"""

import dataclasses
import difflib
import typing
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from afofc_drake.diagrams.references import Sines, SquareWave, reference_envelope
from afofc_drake.models.plant_config import plant_home
from afofc_drake.scenario.scenario import CheckedScenario, Scenario, check_scenario, plain
from afofc_drake.validation import InputError, yaml_syntax_error

PRESET_DIR = Path(__file__).parent / "presets"

# The controller's sections before controller: became a variant, and where each went.
OLD_CONTROLLER_SECTIONS = {
    "gains": "controller: !Fuzzy {gains: ...} (PD and computed torque: their own kp, kd)",
    "fuzzy": "controller: !Fuzzy {fuzzy: ...}", "robust": "controller: !Fuzzy {robust: ...}",
    "joint_scale": "controller: !Fuzzy {joint_scale: ...}",
    "computed_torque": "controller: !ComputedTorque {kp, kd, model_mass_scale}",
    "slotine_li": "controller: !SlotineLi {Lambda, K, gamma, model_mass_scale}",
}
OLD_CONTROLLER_NAMES = {"fuzzy": "!Fuzzy {...}", "pd": "!Pd {kp: [...], kd: [...]}",
                        "computed-torque": "!ComputedTorque {kp: [...], kd: [...]}", "slotine-li": "!SlotineLi {...}"}
NEW_SHAPE = "controller: !Fuzzy {gains, fuzzy, robust, joint_scale} (or !Pd, !ComputedTorque, !SlotineLi, !Python)"


def preset_names() -> list[str]:
    return sorted(p.stem for p in PRESET_DIR.glob("*.yaml"))


# ---- the untyped YAML, tags kept, to explain an error of the typed reader -----------------------------------

TAG = "__tag__"


class TaggedLoader(yaml.SafeLoader):
    """Reads ``!Tag {...}`` as a mapping with its tag under ``TAG`` (PyYAML drops nothing, pydrake reads it)."""


def _tagged(loader, suffix, node):
    if isinstance(node, yaml.MappingNode):
        return {TAG: suffix, **loader.construct_mapping(node, deep=True)}
    return {TAG: suffix}


TaggedLoader.add_multi_constructor("!", _tagged)


def _raw_yaml(data: str | None, filename: str | None):
    try:
        text = data if data is not None else Path(filename).read_text()
        return yaml.load(text, Loader=TaggedLoader)  # a SafeLoader with one constructor added
    except Exception:  # noqa: BLE001 (only to improve a message; the typed loader's error stands)
        return None


def variants_of(hint) -> tuple[type, ...]:
    """The dataclasses a field of type ``hint`` may hold: a Union's variants, or the dataclass itself."""
    if typing.get_origin(hint) is typing.Union:
        return tuple(a for a in typing.get_args(hint) if dataclasses.is_dataclass(a))
    return (hint,) if dataclasses.is_dataclass(hint) else ()


def _did_you_mean(word: str, options) -> str:
    lowered = {o.lower(): o for o in options}
    close = difflib.get_close_matches(word.lower(), list(lowered), n=1, cutoff=0.6)
    return f" (did you mean {lowered[close[0]]}?)" if close else ""


def explain(raw, schema, prefix: str = "") -> str | None:
    """One line for the first thing in ``raw`` (untyped YAML, tags kept) that ``schema`` does not take: an unknown
    field (its section's fields listed), an unknown tag (the variants listed), a list field given one value."""
    if not isinstance(raw, dict) or not dataclasses.is_dataclass(schema):
        return None
    hints = typing.get_type_hints(schema)
    fields = [f.name for f in dataclasses.fields(schema)]
    where = prefix.rstrip(".") or "the scenario"
    for key, value in raw.items():
        if key == TAG:
            continue
        if key not in hints or key not in fields:
            return (f"{prefix}{key}: unknown field{_did_you_mean(str(key), fields)}; {where} has "
                    f"{', '.join(fields)}")
        hint = hints[key]
        if typing.get_origin(hint) is list and not isinstance(value, list):
            return f"{prefix}{key} must be a list (e.g. [{value}, {value}]), got the single value {value!r}"
        variants = variants_of(hint)
        if not variants:
            if typing.get_origin(hint) is dict and isinstance(value, dict):
                inner = typing.get_args(hint)[1]
                for name, item in value.items():
                    found = explain(item, inner, f"{prefix}{key}.{name}.")
                    if found:
                        return found
            continue
        chosen = variants[0]
        if isinstance(value, dict) and TAG in value:
            names = {v.__name__: v for v in variants}
            chosen = names.get(value[TAG])
            if chosen is None:
                return (f"{prefix}{key}: unknown tag !{value[TAG]}{_did_you_mean('!' + value[TAG], ['!' + n for n in names])}; "
                        f"one of {', '.join('!' + n for n in names)}")
        found = explain(value, chosen, f"{prefix}{key}.")
        if found:
            return found
    return None


def _old_shape(raw, where: str) -> None:
    """InputError naming the new shape when ``raw`` (a scenario's mapping) is in the shape before the variant."""
    if not isinstance(raw, dict):
        return
    old = [key for key in OLD_CONTROLLER_SECTIONS if key in raw]
    if isinstance(raw.get("controller"), str) or old:
        moved = "; ".join(f"{key} -> {OLD_CONTROLLER_SECTIONS[key]}" for key in old)
        named = raw.get("controller")
        hint = f"controller: {named} -> controller: {OLD_CONTROLLER_NAMES.get(named, '!Fuzzy {...}')}; " \
            if isinstance(named, str) else ""
        raise InputError(f"{where}: this file has the old shape (the controller as a name, its sections at the top); "
                         f"write {NEW_SHAPE}: {hint}{moved}".rstrip("; "))


def _load(where: str, **kwargs) -> Scenario:
    try:
        return yaml_load_typed(**kwargs)
    except Exception as err:
        # The plain parse, for the message alone (PyYAML's pure-Python parser: a file read once where it loads).
        raw = _raw_yaml(kwargs.get("data"), kwargs.get("filename"))
        _old_shape(raw, where)  # an old-shape file never loads typed: its unknown keys or its controller's name
        if (syntax := yaml_syntax_error(err, where)) is not None:
            raise syntax from err
        if not isinstance(err, (RuntimeError, ValueError, TypeError)):
            raise
        raise InputError(f"{where}: {explain(raw, kwargs['schema']) or ' '.join(str(err).split())}") from err


def read_scenario(name_or_path: str) -> Scenario:
    """A preset name (see ``preset_names()``) or a YAML file path, read as it is written: before any override and
    not checked (``load_scenario`` does both). A study that starts many runs from one preset reads it once."""
    path = Path(name_or_path)
    if name_or_path in preset_names():
        path = PRESET_DIR / f"{name_or_path}.yaml"
    elif not path.is_file():
        close = _did_you_mean(name_or_path, preset_names())
        raise InputError(f"unknown scenario {name_or_path!r}{close}: not a preset ({', '.join(preset_names())}) "
                         "nor a YAML file")
    scenario = _load(str(path), schema=Scenario, filename=str(path))
    return _reference_file_beside(scenario, path.parent)


def load_scenario(name_or_path: str, overrides: list[str] = ()) -> CheckedScenario:
    """A preset name (see ``preset_names()``) or a YAML file path, then ``key.sub=value`` overrides; checked (the
    one check: a ``CheckedScenario`` is built and run as it is)."""
    scenario = apply_overrides(read_scenario(name_or_path), overrides)  # then the per-joint lists are sized by the arm
    return check_scenario(scenario)


def _reference_file_beside(scenario: Scenario, folder: Path) -> Scenario:
    """A reference's relative file (a trajectory's CSV) read from the scenario file's folder where it is there (a
    run folder's scenario.yaml names its reference.csv), else as given (from the working folder)."""
    file = getattr(scenario.reference, "file", "")
    if file and not Path(file).is_absolute() and (folder / file).is_file():
        return _replace(scenario, "reference.file", str(folder / file))
    return scenario


def apply_overrides(scenario: Scenario, overrides: list[str]) -> Scenario:
    """Apply ``a.b.c=value`` strings (value in YAML syntax, e.g. ``controller.gains.KP=[200, 200]``): a new
    ``Scenario``, not checked (``check_scenario`` it)."""
    scenario = plain(scenario)
    for item in overrides:
        key, sep, value = item.partition("=")
        key, text = key.strip(), value.strip()
        if not sep or not key:
            raise InputError(f"override {item!r} must look like field.subfield=value")
        parts = key.split(".")
        if parts[0] in OLD_CONTROLLER_SECTIONS:
            raise InputError(f"override {key!r}: {parts[0]} is now inside the controller: write controller.{key}=... "
                             f"({OLD_CONTROLLER_SECTIONS[parts[0]]})")
        if parts == ["controller"] and text in OLD_CONTROLLER_NAMES:
            raise InputError(f"override {key!r}: the controller is a variant with its own settings: write "
                             f"controller={OLD_CONTROLLER_NAMES[text]}")
        tags = _variant_tags(scenario, parts)
        wrapped = text
        for part, tag in zip(reversed(parts), reversed(tags)):
            wrapped = f"{{{part}: {tag}{wrapped}}}"
        try:
            scenario = yaml_load_typed(data=wrapped, defaults=scenario)
        except Exception as err:
            if (syntax := yaml_syntax_error(err, f"override {key!r}")) is not None:
                raise InputError(f"{syntax} (in {text!r})") from err
            if not isinstance(err, (RuntimeError, ValueError, TypeError)):
                raise
            hint = explain(_raw_yaml(wrapped, None), Scenario)
            raise InputError(f"override {key!r}: {hint or ' '.join(str(err).split())}") from err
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


def scenario_from_yaml_text(text: str) -> CheckedScenario:
    """A scenario from its YAML text, checked."""
    return check_scenario(resolve_per_joint(_load("scenario", schema=Scenario, data=text)))


def scenario_record(text: str) -> Scenario:
    """A scenario as a result folder records it, read as it ran and not checked (its arm's file may be absent
    here): a record to read, which a builder checks before it runs it."""
    return _load("scenario", schema=Scenario, data=text)


# Per-joint list fields (dotted): one entry applies to every joint. The controller's come from its variant
# (its PER_JOINT); the fuzzy controller's gains.Q has 2n entries: one entry applies to all, two entries are
# (every position weight, every velocity weight).
# The reference's come from its variant (its PER_JOINT; a ``sized`` method sizes nested lists).
PER_JOINT_FIELDS = ("observer.H1", "observer.H2", "disturbance.amplitude", "friction.viscous", "friction.coulomb",
                    "actuation.values")


def _get(node, dotted: str):
    for part in dotted.split("."):
        node = getattr(node, part)
    return node


def _replace(node, dotted: str, value):
    head, _, rest = dotted.partition(".")
    if not rest:
        return dataclasses.replace(node, **{head: value})
    return dataclasses.replace(node, **{head: _replace(getattr(node, head), rest, value)})


def resolve_per_joint(scenario: Scenario) -> Scenario:
    """The scenario with its per-joint lists sized by the arm: a one-entry list becomes one entry per joint,
    the fuzzy controller's gains.Q of one or two entries becomes 2n, and an empty offset of a square wave or of
    sines becomes the arm's own home posture (``models.plant_config.plant_home``: the least-coupled posture over
    the reference's range). Lists of any other length are left for ``check_scenario`` to judge. Returns a new
    scenario."""
    n = scenario.num_joints
    if hasattr(scenario.reference, "sized"):
        scenario = dataclasses.replace(scenario, reference=scenario.reference.sized(n))
    fields = PER_JOINT_FIELDS + tuple(f"controller.{f}" for f in type(scenario.controller).PER_JOINT) + \
        tuple(f"reference.{f}" for f in type(scenario.reference).PER_JOINT)
    for dotted in fields:
        value = _get(scenario, dotted)
        if len(value) == 1 and n != 1 and not isinstance(value[0], list):
            scenario = _replace(scenario, dotted, list(value) * n)
    gains = getattr(scenario.controller, "gains", None)
    if gains is not None and (len(gains.Q) == 1 or (n != 1 and len(gains.Q) == 2)):
        scenario = _replace(scenario, "controller.gains.Q", [gains.Q[0]] * n + [gains.Q[-1]] * n)
    return _with_home(scenario, n)


HOME_ROUNDING = 1e-3  # [rad] plant_home rounds the posture it finds to this


def _with_home(scenario: Scenario, n: int) -> Scenario:
    """An empty offset of a square wave or of sines: the arm's own home posture for the reference's range."""
    reference = scenario.reference
    if isinstance(reference, SquareWave):
        if not reference.offset and len(reference.amplitude) == n:  # else the check names the length
            home = plant_home(scenario.plant, reference.amplitude, reference.wn).tolist()
            scenario = _replace(scenario, "reference.offset", home)
    elif isinstance(reference, Sines) and not reference.offset:
        amplitudes = [c.amplitude for c in reference.components]
        if amplitudes and all(len(a) == n for a in amplitudes):
            zero = dataclasses.replace(reference, offset=[0.0] * n)
            envelope = reference_envelope(zero)
            # The search keeps the range inside the limits; the home it finds is rounded to 1 mrad, so the sines'
            # range is widened by that much: the rounded home keeps them inside.
            home = plant_home(scenario.plant, envelope.q_max + HOME_ROUNDING,
                              peak_acceleration=envelope.peak_acceleration).tolist()
            scenario = _replace(scenario, "reference.offset", home)
    return scenario


def dump_scenario(scenario: Scenario) -> str:
    return yaml_dump_typed(plain(scenario))
