"""The base of a block with a continuous and a sampled form, chosen by ``sample_period``."""

from pydrake.systems.framework import LeafSystem


class ContinuousOrSampled(LeafSystem):
    """A Python LeafSystem whose state is continuous; constructed with ``sample_period`` h > 0 (a keyword
    argument) it returns ``cls.sampled_form(..., sample_period=h)`` instead: a Diagram with the same name
    and ports whose state is discrete.

    The sampled form is a Diagram because a Python block should enter Python once a tick. Its state sits
    in a C++ ``ZeroOrderHold``, which samples the next state that the block's one Python output computed
    after the last tick, together with the block's held output; a Python discrete update would be a
    second call. (And no Python ``DoCalcTimeDerivatives``: Drake's Diagram asks every subsystem for its
    derivatives at each integrator stage, and a Python one answers in Python even with no state.)
    """

    def __new__(cls, *args, sample_period: float = 0.0, **kwargs):
        if sample_period > 0:
            return cls.sampled_form(*args, sample_period=sample_period, **kwargs)
        return super().__new__(cls)

    @classmethod
    def sampled_form(cls, *args, sample_period: float, **kwargs):
        raise NotImplementedError(f"{cls.__name__} has no sampled form")
