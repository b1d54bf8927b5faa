"""The controller's systems, one per file: Python LeafSystems wiring ports to the maths in ``afofc_drake.laws`` (the
loop's fuzzy controller is one, ``controller_law.ControllerLaw``), and Diagrams of Drake's C++ primitives where the
maths is linear (the observer, the reference) or a state is held (the two adaptive blocks, under ``fused=false``)."""

from afofc_drake.systems.adaptive_fuzzy_controller import AdaptiveFuzzyController
from afofc_drake.systems.high_gain_observer import HighGainObserver
from afofc_drake.systems.robust_adaptive_term import RobustAdaptiveTerm
from afofc_drake.systems.square_wave_reference import SquareWaveReference

__all__ = ["AdaptiveFuzzyController", "HighGainObserver", "RobustAdaptiveTerm", "SquareWaveReference"]
