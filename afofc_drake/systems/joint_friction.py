"""The plant's unmodelled joint friction as a block (a condition of the comparison)."""

import dataclasses

from pydrake.systems.framework import LeafSystem

from afofc_drake.laws.friction import friction_torque
from afofc_drake.validation import CheckContext, require_nonnegative, require_per_joint, require_positive


@dataclasses.dataclass
class FrictionConfig:
    """Joint friction the plant has and no controller models: tau_f = -(viscous v + coulomb tanh(v / velocity_scale)),
    added to the torque the plant receives (``laws.friction``). Empty lists: none."""

    viscous: list[float] = dataclasses.field(default_factory=list)  # [N m s/rad] per joint
    coulomb: list[float] = dataclasses.field(default_factory=list)  # [N m] per joint
    velocity_scale: float = 0.01  # [rad/s] the tanh's width: Coulomb friction smoothed below this speed

    def validate(self, context: CheckContext) -> None:
        for name in ("viscous", "coulomb"):
            if getattr(self, name):
                require_per_joint(context.field(name), getattr(self, name), context.num_joints)
                require_nonnegative(context.field(name), getattr(self, name))
        require_positive(context.field("velocity_scale"), self.velocity_scale)

    @property
    def active(self) -> bool:
        return bool(self.viscous) or bool(self.coulomb)


class JointFriction(LeafSystem):
    """tau_f = -(viscous v + coulomb tanh(v / velocity_scale))   (``laws.friction``).

    Input ``state`` (2n) = the plant's (q [rad], v [rad/s]). Output ``tau_f`` (n) [N m]. No state.
    """

    def __init__(self, config: FrictionConfig, num_joints: int):
        super().__init__()
        self.config, self.n = config, num_joints
        self.state_port = self.DeclareVectorInputPort("state", 2 * num_joints)
        self.DeclareVectorOutputPort("tau_f", num_joints, self._calc)

    def _calc(self, context, output):
        c = self.config
        v = self.state_port.Eval(context)[self.n:]
        output.SetFromVector(friction_torque(v, c.viscous, c.coulomb, c.velocity_scale))
