"""The reference's closed form as a block: what a sampled loop logs when its log period is not a multiple of its
tick (at a tick, the sampled reference's own outputs are exact)."""

from pydrake.systems.framework import LeafSystem

from afofc_drake.laws.reference import filtered_square_wave
from afofc_drake.validation import CheckContext


class ClosedFormReference(LeafSystem):
    """q_d(t) and q_d'(t) of the filtered square wave in closed form (``laws.reference.filtered_square_wave``).

    No inputs, no state. Outputs ``q_desired`` (n) [rad] and ``v_desired`` (n) [rad/s], functions of time
    only: computed when read (by a logger's publish), never by the integrator.
    """

    def __init__(self, params, num_joints: int = 2):
        super().__init__()
        params.validate(CheckContext(prefix="reference", num_joints=num_joints))
        self.params = params
        now = {self.time_ticket()}
        self.DeclareVectorOutputPort(
            "q_desired", num_joints, lambda c, o: o.SetFromVector(filtered_square_wave([c.get_time()], params)[0]),
            prerequisites_of_calc=now)
        self.DeclareVectorOutputPort(
            "v_desired", num_joints,
            lambda c, o: o.SetFromVector(filtered_square_wave([c.get_time()], params, derivative=True)[0]),
            prerequisites_of_calc=now)
