"""What to run: the ``Scenario`` (every number a run depends on), every part's ``*Config``, loading from a
preset or YAML file with ``--set`` overrides, and dumping back to YAML.

The presets live in ``afofc_drake/scenario/presets/*.yaml``.
"""

from afofc_drake.scenario.configs import (
    ActuationConfig,
    ComputedTorqueConfig,
    DisturbanceConfig,
    EncoderConfig,
    FrictionConfig,
    FuzzyConfig,
    GainsConfig,
    JointScaleConfig,
    ObserverConfig,
    PayloadConfig,
    ReferenceConfig,
    RobustConfig,
    SamplingConfig,
    SlotineLiConfig,
)
from afofc_drake.scenario.loading import (
    PRESET_DIR,
    apply_overrides,
    dump_scenario,
    load_scenario,
    preset_names,
    scenario_from_yaml_text,
)
from afofc_drake.scenario.scenario import Scenario, likely_causes, validate_scenario

__all__ = [
    "PRESET_DIR",
    "ActuationConfig",
    "ComputedTorqueConfig",
    "DisturbanceConfig",
    "EncoderConfig",
    "FrictionConfig",
    "FuzzyConfig",
    "GainsConfig",
    "JointScaleConfig",
    "ObserverConfig",
    "PayloadConfig",
    "ReferenceConfig",
    "RobustConfig",
    "SamplingConfig",
    "Scenario",
    "SlotineLiConfig",
    "apply_overrides",
    "dump_scenario",
    "likely_causes",
    "load_scenario",
    "preset_names",
    "scenario_from_yaml_text",
    "validate_scenario",
]
