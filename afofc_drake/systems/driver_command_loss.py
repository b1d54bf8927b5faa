"""The injected command loss of ``driver.command_loss``: a seeded share of ticks whose command never arrives (so
that the lost-command policy and the expiry act in a run, a sweep or a test, in process and in the arm alike)."""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from afofc_drake.laws.driver import command_loss_mask


class CommandLoss(LeafSystem):
    """Input ``arrived`` (1): 1 when a command arrived this tick (in process always; in the arm, set by the arm
    process). Output ``fresh`` (1): ``arrived``, or 0 at a tick the seeded mask drops (``laws.driver
    .command_loss_mask(share, seed, ticks)``, tick k = round(t / period)). No state."""

    def __init__(self, period: float, duration: float, share: float, seed: int):
        super().__init__()
        self.period = period
        self.mask = command_loss_mask(share, seed, round(duration / period) + 1)
        self.arrived_port = self.DeclareVectorInputPort("arrived", 1)
        self.DeclareVectorOutputPort("fresh", 1, self._fresh)

    def _fresh(self, context, output) -> None:
        k = min(round(context.get_time() / self.period), len(self.mask) - 1)
        output.SetAtIndex(0, 0.0 if self.mask[k] else self.arrived_port.Eval(context)[0])

    def dropped_ticks(self, until: float) -> int:
        """The ticks the mask drops before ``until`` [s]."""
        return int(self.mask[:round(until / self.period)].sum())
