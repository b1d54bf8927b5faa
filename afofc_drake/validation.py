"""Input checks shared by every layer: each names the field and the allowed range."""

from __future__ import annotations

import dataclasses

import numpy as np


class InputError(ValueError):
    """A user-supplied value is outside its allowed range; the message names the field."""


@dataclasses.dataclass(frozen=True)
class CheckContext:
    """What a config's ``validate(context)`` may need beyond its own fields: where it sits in the scenario (the
    field prefix every message names) and the facts its cross-checks read. Every part's config checks itself with
    this one signature; ``scenario.check_scenario`` hands each part its own ``at(name)``."""

    prefix: str = ""  # the config's dotted place: "controller", "controller.fuzzy", "reference"
    num_joints: int | None = None  # the arm's; None while the plant itself is checked (it tells the count)
    duration: float | None = None  # [s] the run's; None outside a scenario
    plant: object = None  # the scenario's plant config (models.plant_config.PlantConfig), for model-reading checks
    sample_period: float = 0.0  # [s] the controller's tick; 0 = continuous

    def field(self, name: str) -> str:
        """The dotted name of the config's field ``name``: ``controller.gains.KP``."""
        return f"{self.prefix}.{name}" if self.prefix else name

    def at(self, name: str) -> CheckContext:
        """The context of the sub-config in field ``name``."""
        return dataclasses.replace(self, prefix=self.field(name))


def require_finite(name: str, value) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be finite, got {value!r}")
    return arr


def require_positive(name: str, value) -> np.ndarray:
    """Finite and > 0 (elementwise)."""
    arr = require_finite(name, value)
    if not np.all(arr > 0):
        raise InputError(f"{name} must be > 0, got {value!r}")
    return arr


def require_nonnegative(name: str, value) -> np.ndarray:
    arr = require_finite(name, value)
    if not np.all(arr >= 0):
        raise InputError(f"{name} must be >= 0, got {value!r}")
    return arr


def require_positive_definite(name: str, matrix) -> np.ndarray:
    """Square, symmetric, finite, all eigenvalues > 0. A vector is read as a diagonal."""
    m = require_finite(name, matrix)
    if m.ndim == 1:
        m = np.diag(m)
    if m.ndim != 2 or m.shape[0] != m.shape[1]:
        raise InputError(f"{name} must be a square matrix, got shape {m.shape}")
    if not np.allclose(m, m.T, atol=1e-12 * max(1.0, np.abs(m).max())):
        raise InputError(f"{name} must be symmetric")
    if np.linalg.eigvalsh(m).min() <= 0:
        raise InputError(f"{name} must be positive definite (all eigenvalues > 0)")
    return m


def divides(period: float, span: float) -> bool:
    """``period`` > 0 divides ``span`` (to 1e-9 relative): ticks every ``period`` land on the span's ends."""
    ticks = span / period
    return abs(ticks - round(ticks)) <= 1e-9 * ticks


def require_divides(name: str, period: float, span: float, span_name: str) -> None:
    """``period`` > 0 divides ``span`` (``divides``), so that ticks land on the span's ends."""
    if not divides(period, span):
        raise InputError(f"{name} must divide {span_name} = {span:g} s (no square-wave jump inside a tick), "
                         f"got {period!r}")


def yaml_syntax_error(err: Exception, where: str) -> InputError | None:
    """One line for a YAML syntax error in ``where`` (a file path or an override), with line and column
    (1-based); None when ``err`` is no YAML syntax error."""
    mark = getattr(err, "problem_mark", None)
    if mark is None or not type(err).__module__.startswith("yaml"):
        return None
    problem = " ".join(f"{getattr(err, 'problem', '') or ''} {getattr(err, 'context', '') or ''}".split())
    return InputError(f"{where}:{mark.line + 1}:{mark.column + 1}: YAML syntax error: {problem or err}")


def require_per_joint(name: str, value, num_joints: int) -> None:
    """A per-joint list has one entry per joint; one entry would have applied to every joint."""
    if len(value) != num_joints:
        raise InputError(f"{name} must have {num_joints} entries (one per joint) or 1, got {len(value)}")


def require_positive_gains(context: CheckContext, config, names=("kp", "kd")) -> None:
    """Each of ``config``'s per-joint gains ``names`` has one entry per joint, every one > 0 (a baseline's kp, kd)."""
    for name in names:
        require_per_joint(context.field(name), getattr(config, name), context.num_joints)
        require_positive(context.field(name), getattr(config, name))


def require_listed_values(context: CheckContext, kind: str, values: str, config) -> None:
    """``config.<values>`` has one positive entry per joint when ``config.<kind>`` is "listed", and none otherwise
    (the actuator limit's ``values``, the joint scale's)."""
    chosen, given = getattr(config, kind), getattr(config, values)
    if chosen == "listed":
        require_per_joint(context.field(values), given, context.num_joints)
        require_positive(context.field(values), given)
    elif given:
        raise InputError(f"{context.field(values)} is only read with {kind}: listed, got {given!r} with {chosen!r}")
