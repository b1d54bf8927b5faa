"""The reference's closed form as a block: what the sampled loop's loggers read."""

import dataclasses

from pydrake.systems.framework import LeafSystem

from afofc_drake.laws.reference import filtered_square_wave
from afofc_drake.validation import InputError, require_finite, require_positive


@dataclasses.dataclass
class ReferenceConfig:
    """The reference: a square wave about the home posture through a critically damped filter."""

    period: float = 8.0  # [s] square-wave period: offset + amplitude on [0, T/2), offset - amplitude on [T/2, T)
    amplitude: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0])  # [rad] per joint
    offset: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])  # [rad] home posture, per joint
    wn: float = 2.0  # [rad/s] natural frequency of the critically damped filter

    def validate(self, num_joints: int | None = None) -> None:
        require_positive("reference.period", self.period)
        require_positive("reference.wn", self.wn)
        require_positive("reference.amplitude", self.amplitude)
        require_finite("reference.offset", self.offset)
        if num_joints is not None:
            for name in ("amplitude", "offset"):
                size = len(getattr(self, name))
                if size != num_joints:
                    raise InputError(f"reference.{name} must have {num_joints} entries (one per joint) or 1, got {size}")


class ClosedFormReference(LeafSystem):
    """q_d(t) and q_d'(t) of the filtered square wave in closed form (``laws.reference.filtered_square_wave``).

    No inputs, no state. Outputs ``q_desired`` (n) [rad] and ``v_desired`` (n) [rad/s], functions of time
    only: computed when read (by a logger's publish), never by the integrator.
    """

    def __init__(self, params: ReferenceConfig, num_joints: int = 2):
        super().__init__()
        params.validate(num_joints)
        self.params = params
        now = {self.time_ticket()}
        self.DeclareVectorOutputPort(
            "q_desired", num_joints, lambda c, o: o.SetFromVector(filtered_square_wave([c.get_time()], params)[0]),
            prerequisites_of_calc=now)
        self.DeclareVectorOutputPort(
            "v_desired", num_joints,
            lambda c, o: o.SetFromVector(filtered_square_wave([c.get_time()], params, derivative=True)[0]),
            prerequisites_of_calc=now)
