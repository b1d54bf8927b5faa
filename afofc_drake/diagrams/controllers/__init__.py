"""The controller slot's occupants: one table, ``CONTROLLERS``, from ``scenario.controller`` to the occupant.

Each occupant is one file here: ``add(builder, scenario, inputs) -> ControllerOutputs`` (the contract in
``slot.py``) and ``check(scenario)``, which raises InputError naming a bad field of the occupant's own
sections. A new controller is a new entry of this table, never a branch in another's builder.
"""

import dataclasses
from collections.abc import Callable

from afofc_drake.diagrams.controllers.computed_torque import add_computed_torque, check_computed_torque
from afofc_drake.diagrams.controllers.fuzzy import add_fuzzy_controller
from afofc_drake.diagrams.controllers.pd import add_pd
from afofc_drake.diagrams.controllers.slot import ControllerBuilder, ControllerInputs, ControllerOutputs
from afofc_drake.diagrams.controllers.slotine_li import add_slotine_li, check_slotine_li
from afofc_drake.scenario import Scenario
from afofc_drake.validation import InputError


def _nothing_to_check(scenario: Scenario) -> None:
    """The occupant reads only sections that ``validate_scenario`` checks already."""


@dataclasses.dataclass(frozen=True)
class Occupant:
    add: ControllerBuilder
    check: Callable[[Scenario], None] = _nothing_to_check
    description: str = ""


CONTROLLERS: dict[str, Occupant] = {
    "fuzzy": Occupant(add_fuzzy_controller, description="the paper's adaptive fuzzy controller (Theorems 1 and 2)"),
    "computed-torque": Occupant(add_computed_torque, check_computed_torque,
                                "computed torque on Drake's InverseDynamicsController (eq. 4)"),
    "pd": Occupant(add_pd, description="PD on Drake's PidController"),
    "slotine-li": Occupant(add_slotine_li, check_slotine_li, "Slotine-Li adaptive control on Pinocchio's regressor (any arm)"),
}


def occupant(scenario: Scenario) -> Occupant:
    """The entry of ``scenario.controller``, after its own check: InputError naming the field otherwise."""
    entry = CONTROLLERS.get(scenario.controller)
    if entry is None:
        raise InputError(f"controller must be one of {tuple(CONTROLLERS)}, got {scenario.controller!r}")
    entry.check(scenario)
    return entry


__all__ = ["CONTROLLERS", "ControllerInputs", "ControllerOutputs", "Occupant", "occupant"]
