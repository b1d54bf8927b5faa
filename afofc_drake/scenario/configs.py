"""The scenario's own sections: the controller's clock, the payload event, the torque's smoothness measure and
the integrator's defaults.

Every part's config lives beside its builder, as in Drake's ``examples/hardware_sim``: the plant slot in
``models.plant_config``, sensing and actuation in ``diagrams.sensing`` and ``diagrams.actuation``, the controller
variants in ``diagrams.controllers``, the reference and the observer beside their systems. ``Scenario``
composes them; ``afofc_drake.scenario`` re-exports every one.
"""

import dataclasses

from pydrake.systems.analysis import SimulatorConfig


@dataclasses.dataclass
class PayloadConfig:
    """A point mass added to the last link while the arm moves: the plant changes at ``at_time``, no controller
    is told."""

    mass: float = 0.0  # [kg] 0 = none
    at_time: float = 4.0  # [s] when it is added
    offset: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])  # [m] in the last link's frame


@dataclasses.dataclass
class SamplingConfig:
    """The controller as a sampled-data system: every ``period`` the encoder samples q (under state
    feedback q' too), the reference, the observer (both exact ZOH steps), Theta and theta_s take one
    discrete step, and the torque is held until the next tick. The plant stays continuous, or with ``plant:
    discrete`` it is a discrete MultibodyPlant stepping on the same clock, as hardware runs an arm
    (docs: sampled-data form, the tick's order)."""

    period: float = 0.0  # [s] 0 = the continuous controller
    plant: str = "continuous"  # "continuous" (error-controlled integration) or "discrete" (time_step = period)
    discrete_approximation: str = "lagged"  # the discrete plant's: "lagged" or "sap" (joint damping implicit)


@dataclasses.dataclass
class SmoothnessConfig:
    """How a run judges its torque's smoothness (``simulation.metrics.smoothness_metrics``): the share of each
    joint's steady torque power above ``cutoff``, at the control tick (the log period for a continuous loop)."""

    cutoff: float = 20.0  # [Hz] chatter = power above this (every shipped task lives below 2 Hz)
    warn_share: float = 0.05  # [-] a joint whose share passes this gets a warning


def default_simulator_config() -> SimulatorConfig:
    return SimulatorConfig(integration_scheme="runge_kutta3", max_step_size=0.01, accuracy=1e-4)
