"""The controller slot's variants: ``controller:`` in a scenario is one of them, each a config dataclass in
the file of its builder (YAML tag = class name), as ``plant:`` is.

- ``!Fuzzy`` (``fuzzy.py``): the paper's adaptive fuzzy controller with the robust term (the default);
- ``!Pd`` (``pd.py``): PD on Drake's PidController, torque gains;
- ``!ComputedTorque`` (``computed_torque.py``): Drake's InverseDynamicsController (eq. 4);
- ``!SlotineLi`` (``slotine_li.py``): Slotine-Li adaptive control on Pinocchio's regressor;
- ``!Python`` (``python.py``): a controller of your own, loaded by import.

Each variant has ``validate(num_joints, prefix)`` (InputError naming a bad field) and a builder
``add_<name>(builder, config, inputs) -> ControllerOutputs`` (the contract in ``slot.py``).
"""

import typing

from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.controllers.computed_torque import ComputedTorque, add_computed_torque
from afofc_drake.diagrams.controllers.fuzzy import Fuzzy, add_fuzzy_controller
from afofc_drake.diagrams.controllers.pd import Pd, add_pd
from afofc_drake.diagrams.controllers.python import Python, add_python_controller
from afofc_drake.diagrams.controllers.slot import ControllerBuilder, ControllerInputs, ControllerOutputs
from afofc_drake.diagrams.controllers.slotine_li import SlotineLi, add_slotine_li

ControllerConfig = typing.Union[Fuzzy, Pd, ComputedTorque, SlotineLi, Python]  # noqa: UP007 (pydrake's YAML)

BUILDERS = {Fuzzy: add_fuzzy_controller, Pd: add_pd, ComputedTorque: add_computed_torque,
            SlotineLi: add_slotine_li, Python: add_python_controller}


def controller_name(config: ControllerConfig) -> str:
    """The variant's YAML tag, and a ``!Python`` controller's factory: ``!Fuzzy``, ``!Python pkg.mod:make``."""
    return f"!{type(config).__name__}" + (f" {config.factory}" if isinstance(config, Python) else "")


def add_controller(builder: DiagramBuilder, config: ControllerConfig, inputs: ControllerInputs) -> ControllerOutputs:
    """The blocks of ``config``'s variant in the slot (a validated config)."""
    return BUILDERS[type(config)](builder, config, inputs)


__all__ = ["BUILDERS", "ComputedTorque", "ControllerBuilder", "ControllerConfig", "ControllerInputs",
           "ControllerOutputs", "Fuzzy", "Pd", "Python", "SlotineLi", "add_controller", "controller_name"]
