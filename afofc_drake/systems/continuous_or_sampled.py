"""The base of a block with a continuous and a sampled form, chosen by ``sample_period``."""

import functools

from pydrake.systems.framework import LeafSystem


@functools.cache
def _sampled_form(cls: type) -> type:
    # pybind11 calls a Python override of a virtual only when the name resolves to a Python function; it
    # caches that per class, so the sampled form needs its own class whose DoCalcTimeDerivatives is Drake's.
    return type(cls.__name__, (cls,), {"DoCalcTimeDerivatives": LeafSystem.DoCalcTimeDerivatives,
                                       "__qualname__": cls.__qualname__, "__module__": cls.__module__})


class ContinuousOrSampled(LeafSystem):
    """A LeafSystem whose state is continuous (``sample_period`` = 0) or discrete, updated every period.

    Drake's Diagram asks every subsystem for its time derivatives at every derivative evaluation. A
    Python ``DoCalcTimeDerivatives`` answers in Python even when the block has no continuous state, a
    call into Python per block per evaluation (48000 per block in a 16 s run at 1 kHz). Constructed with
    ``sample_period`` > 0 (a keyword argument), the block is an instance of a subclass of the same name
    whose ``DoCalcTimeDerivatives`` is Drake's own, so no Python runs between ticks.
    """

    def __new__(cls, *args, sample_period: float = 0.0, **kwargs):
        return super().__new__(_sampled_form(cls) if sample_period > 0 else cls)
