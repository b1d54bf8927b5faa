"""The controller slot's variants: ``controller:`` in a scenario is one of them, each a config dataclass in
the file of its builder (YAML tag = class name), as ``plant:`` is.

- ``!Fuzzy`` (``fuzzy.py``): the paper's adaptive fuzzy controller with the robust term (the default);
- ``!Pd`` (``pd.py``): PD on Drake's PidController, torque gains;
- ``!ComputedTorque`` (``computed_torque.py``): Drake's InverseDynamicsController (eq. 4);
- ``!SlotineLi`` (``slotine_li.py``): Slotine-Li adaptive control on Pinocchio's regressor;
- ``!Python`` (``python.py``): a controller of your own, loaded by import.

Each variant has ``validate(context)`` (``validation.CheckContext``; InputError naming a bad field) and a builder
``add_<name>(*, config, builder, inputs) -> ControllerOutputs`` (the contract in ``slot.py``), found in ``BUILDERS``.
"""

import typing

from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.controllers.computed_torque import ComputedTorque, add_computed_torque
from afofc_drake.diagrams.controllers.fuzzy import Fuzzy, add_fuzzy_controller
from afofc_drake.diagrams.controllers.pd import Pd, add_pd
from afofc_drake.diagrams.controllers.python import Python, add_python_controller, controller_builder
from afofc_drake.diagrams.controllers.slot import ControllerBuilder, ControllerInputs, ControllerOutputs
from afofc_drake.diagrams.controllers.slotine_li import SlotineLi, add_slotine_li
from afofc_drake.validation import CheckContext, InputError

ControllerConfig = typing.Union[Fuzzy, Pd, ComputedTorque, SlotineLi, Python]  # noqa: UP007 (pydrake's YAML)

BUILDERS = {Fuzzy: add_fuzzy_controller, Pd: add_pd, ComputedTorque: add_computed_torque,
            SlotineLi: add_slotine_li, Python: add_python_controller}


def controller_name(config: ControllerConfig) -> str:
    """The variant's YAML tag, and a ``!Python`` controller's factory: ``!Fuzzy``, ``!Python pkg.mod:make``."""
    return f"!{type(config).__name__}" + (f" {config.factory}" if isinstance(config, Python) else "")


def validate_controller(config: ControllerConfig, context: CheckContext) -> None:
    """The slot's check: one of its variants, then the variant's own ``validate(context)``."""
    if type(config) not in BUILDERS:
        raise InputError(f"{context.prefix} must be a !Fuzzy, !Pd, !ComputedTorque, !SlotineLi or !Python, got "
                         f"{type(config).__name__}")
    config.validate(context)


def builder_of(config: ControllerConfig) -> ControllerBuilder:
    """The slot's builder of a checked ``config``: its variant's, from ``BUILDERS``; for ``!Python`` the user's
    builder bound in, its factory called here (once: ``scenario.CheckedScenario`` keeps what this returns)."""
    if isinstance(config, Python):
        return controller_builder(config)
    return BUILDERS[type(config)]


def add_controller(*, config: ControllerConfig, builder: DiagramBuilder, inputs: ControllerInputs,
                   slot_builder: ControllerBuilder | None = None) -> ControllerOutputs:
    """The blocks of ``config``'s variant in the slot (a checked config), by ``slot_builder`` (``builder_of``'s, where
    the check made it already) or its own."""
    return (slot_builder or builder_of(config))(config=config, builder=builder, inputs=inputs)


__all__ = ["BUILDERS", "ComputedTorque", "ControllerBuilder", "ControllerConfig", "ControllerInputs",
           "ControllerOutputs", "Fuzzy", "Pd", "Python", "SlotineLi", "add_controller", "builder_of", "controller_name",
           "validate_controller"]
