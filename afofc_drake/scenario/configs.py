"""The scenario's own sections: the controller's clock, the payload event, the torque's smoothness measure and
the integrator's defaults.

Every part's config lives beside its builder, as in Drake's ``examples/hardware_sim``: the plant slot in
``models.plant_config``, sensing and actuation in ``diagrams.sensing`` and ``diagrams.actuation``, the controller
variants in ``diagrams.controllers``, the reference and the observer beside their systems. ``Scenario``
composes them; ``afofc_drake.scenario`` re-exports every one.
"""

import dataclasses

import numpy as np
from pydrake.systems.analysis import SimulatorConfig

from afofc_drake.diagrams.references.common import check_payload_link
from afofc_drake.models.robots import DISCRETE_APPROXIMATIONS
from afofc_drake.validation import CheckContext, InputError, require_finite, require_nonnegative, require_positive

PLANT_CLOCKS = ("continuous", "discrete")
INTEGRATION_SCHEMES = ("runge_kutta2", "runge_kutta3", "runge_kutta5", "bogacki_shampine3",
                       "radau1", "radau3", "implicit_euler", "explicit_euler", "semi_explicit_euler",
                       "velocity_implicit_euler")


@dataclasses.dataclass
class PayloadConfig:
    """A point mass added to a link while the arm moves: the plant changes at ``at_time``, no controller is told.
    A grasped load sits on the link that holds it: the last link of an arm that ends at its flange, the hand (not a
    finger) of one whose file goes on to its gripper's moving jaw."""

    mass: float = 0.0  # [kg] 0 = none
    at_time: float = 4.0  # [s] when it is added
    offset: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])  # [m] in the link's frame
    body: str = ""  # the link it is added to; "" = the last link (the child of the last joint)

    def validate(self, context: CheckContext) -> None:
        require_nonnegative(context.field("mass"), self.mass)
        if self.mass > 0 and not (0 < self.at_time < context.duration):
            raise InputError(f"{context.field('at_time')} must be in (0, duration) = (0, {context.duration}), got "
                             f"{self.at_time!r}")
        if len(self.offset) != 3:
            raise InputError(f"{context.field('offset')} must have 3 entries (x, y, z in its link's frame), got "
                             f"{len(self.offset)}")
        require_finite(context.field("offset"), self.offset)
        if self.mass > 0 and self.body and context.plant is not None:
            check_payload_link(context.field("body"), context.plant, self.body)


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

    def validate(self, context: CheckContext) -> None:
        require_nonnegative(context.field("period"), self.period)
        if self.period > context.duration:
            raise InputError(f"{context.field('period')} must be in [0, duration] = [0, {context.duration}], got "
                             f"{self.period!r}")
        if self.plant not in PLANT_CLOCKS:
            raise InputError(f"{context.field('plant')} must be one of {PLANT_CLOCKS}, got {self.plant!r}")
        if self.plant == "discrete" and self.period == 0:
            raise InputError(f"{context.field('plant')}: discrete steps the plant on the controller's clock, so it "
                             f"needs {context.field('period')} > 0 (e.g. 0.001)")
        if self.discrete_approximation not in DISCRETE_APPROXIMATIONS:
            raise InputError(f"{context.field('discrete_approximation')} must be one of "
                             f"{tuple(DISCRETE_APPROXIMATIONS)} (they treat joint damping implicitly), got "
                             f"{self.discrete_approximation!r}")


# libfranka's torque-rate limit over the Franka's largest joint torque: the time a joint takes to reach full effort
FULL_EFFORT_TIME = 87.0 / 1000.0  # [s] (87 N m at 1000 N m/s)


@dataclasses.dataclass
class SmoothnessConfig:
    """How a run judges its torque's smoothness (``simulation.metrics.smoothness_metrics``) at the control tick (the
    log period for a continuous loop): the share of each joint's torque power above ``cutoff``, over the steady
    window and over the whole run, and the torque rate that ``rate_share`` of the run's ticks stay within, against
    each joint's ``rate_limit``."""

    cutoff: float = 20.0  # [Hz] chatter = power above this (every shipped task lives below 2 Hz)
    warn_share: float = 0.05  # [-] a joint whose share passes this gets a warning
    # [N m/s] per joint (one entry: every joint); [] = the arm's: its effort limit / FULL_EFFORT_TIME (the Franka's
    # ratio for its largest joints; a Panda under libfranka: [1000.0]), none where the file declares no limit
    rate_limit: list[float] = dataclasses.field(default_factory=list)  # [N m/s] per joint; []: effort limit / 0.087 s
    rate_share: float = 0.99  # [-] the share of the ticks whose torque rate must be within the limit

    def validate(self, context: CheckContext) -> None:
        require_positive(context.field("cutoff"), self.cutoff)
        if not (0 <= self.warn_share <= 1):
            raise InputError(f"{context.field('warn_share')} must be in [0, 1], got {self.warn_share!r}")
        if not (0 < self.rate_share <= 1):
            raise InputError(f"{context.field('rate_share')} must be in (0, 1], got {self.rate_share!r}")
        n = context.num_joints
        if len(self.rate_limit) not in (0, 1, n):
            raise InputError(f"{context.field('rate_limit')} must have {n} entries (one per joint), 1 or none (the "
                             f"arm's), got {len(self.rate_limit)}")
        for v in self.rate_limit:
            require_positive(context.field("rate_limit"), v)

    def rate_limits(self, effort_limits) -> list[float]:
        """[N m/s] per joint: ``rate_limit``, or each joint's effort limit [N m] / FULL_EFFORT_TIME (inf: none)."""
        effort = np.asarray(effort_limits, dtype=float)
        if self.rate_limit:
            return np.broadcast_to(np.asarray(self.rate_limit, dtype=float), effort.shape).tolist()
        return (effort / FULL_EFFORT_TIME).tolist()


def default_simulator_config() -> SimulatorConfig:
    return SimulatorConfig(integration_scheme="runge_kutta3", max_step_size=0.01, accuracy=1e-4)


def validate_simulator(config: SimulatorConfig, context: CheckContext) -> None:
    """Drake's ``SimulatorConfig`` (no method of ours), checked as every other part is."""
    if config.integration_scheme not in INTEGRATION_SCHEMES:
        raise InputError(f"{context.field('integration_scheme')} must be one of {INTEGRATION_SCHEMES}, got "
                         f"{config.integration_scheme!r}")
    require_positive(context.field("max_step_size"), config.max_step_size)
    require_positive(context.field("accuracy"), config.accuracy)
    if config.accuracy > 1:
        raise InputError(f"{context.field('accuracy')} must be in (0, 1], got {config.accuracy!r}")
