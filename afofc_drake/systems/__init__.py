"""Drake LeafSystems of the controller: one per file, each wiring ports to the maths modules."""

from afofc_drake.systems.adaptive_fuzzy_controller import AdaptiveFuzzyController, FuzzyAdaptationParams
from afofc_drake.systems.continuous_or_sampled import ContinuousOrSampled
from afofc_drake.systems.high_gain_observer import HighGainObserver, ObserverParams
from afofc_drake.systems.robust_adaptive_term import RobustAdaptiveTerm, RobustTermParams
from afofc_drake.systems.square_wave_reference import ReferenceParams, SquareWaveReference

__all__ = [
           "AdaptiveFuzzyController",
           "ContinuousOrSampled",
           "FuzzyAdaptationParams",
           "HighGainObserver",
           "ObserverParams",
           "ReferenceParams",
           "RobustAdaptiveTerm",
           "RobustTermParams",
           "SquareWaveReference",
]
