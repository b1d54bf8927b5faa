"""A multiplexer whose output depends on its inputs only (Drake's Multiplexer also depends on time)."""

import numpy as np
from pydrake.systems.framework import LeafSystem


class HeldMultiplexer(LeafSystem):
    """Inputs ``u0``, ``u1``, ... of the given sizes; output ``y`` = their concatenation.

    Drake's ``Multiplexer`` declares its output as depending on every source, time included, so
    everything downstream is recomputed whenever time moves. In the sampled-data loop the inputs
    are held between ticks; this block's output depends on its inputs alone, so the controller's
    outputs downstream stay cached between ticks (computed once a tick instead of once per
    integrator stage). The continuous loop keeps Drake's C++ Multiplexer.
    """

    def __init__(self, sizes: list[int]):
        super().__init__()
        self.inputs = [self.DeclareVectorInputPort(f"u{i}", size) for i, size in enumerate(sizes)]
        self.DeclareVectorOutputPort("y", int(sum(sizes)), self._calc,
                                     prerequisites_of_calc={port.ticket() for port in self.inputs})

    def _calc(self, context, output):
        output.SetFromVector(np.concatenate([port.Eval(context) for port in self.inputs]))
