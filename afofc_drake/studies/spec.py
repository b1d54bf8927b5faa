"""A study's spec file: read it, as a mapping, into its schema dataclass; bad input is one line naming the file, the
key or the field."""

import dataclasses
from collections.abc import Callable
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load, yaml_load_typed

from afofc_drake.scenario.loading import explain
from afofc_drake.validation import InputError, yaml_syntax_error


def read_spec_file(path, kind: str) -> tuple[str, Path, str]:
    """(text, folder, name) of a study's spec file; InputError naming it when it is missing."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{kind} {str(path)!r} not found")
    return path.read_text(), path.parent, str(path)


def spec_mapping(text: str, where: str, keys: str) -> dict:
    """A spec's YAML text as a mapping: a syntax error is one line with its place, anything but a mapping is
    refused naming the ``keys`` expected."""
    try:
        raw = yaml_load(data=text) or {}
    except Exception as err:
        if (syntax := yaml_syntax_error(err, where)) is not None:
            raise syntax from err
        raise
    if not isinstance(raw, dict):
        raise InputError(f"{where}: expected a mapping with {keys}")
    return raw


def load_spec(schema, kind: str, path=None, text: str | None = None, prepare: Callable[[dict], dict] | None = None):
    """A study's spec (a ``schema`` dataclass) from the file ``path`` or from ``text``; ``prepare`` may take keys
    out of the raw mapping first (the sweep's grid values stay YAML text). A relative ``base`` that names a file
    beside the spec is read from there. InputError in one line naming the file and the key otherwise."""
    folder, where = None, kind
    if text is None:
        text, folder, where = read_spec_file(path, kind)
    keys = ", ".join(f.name for f in dataclasses.fields(schema))
    raw = spec_mapping(text, where, keys)
    if prepare is not None:
        raw = prepare(raw)
    try:
        # PyYAML's dump keeps the mapping's order (a compare spec's controllers and conditions are its table's).
        spec = yaml_load_typed(schema=schema, data=yaml.safe_dump(raw, sort_keys=False) if raw else "{}")
    except (RuntimeError, ValueError, TypeError) as err:
        raise InputError(f"{where}: {explain(raw, schema) or ' '.join(str(err).split())}") from err
    base = getattr(spec, "base", None)
    if folder is not None and base and not Path(base).is_absolute() and (folder / base).is_file():
        spec.base = str(folder / base)
    return spec
