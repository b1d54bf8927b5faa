"""What to run: the ``Scenario`` (every number a run depends on), composed of every part's config (each beside
its builder, re-exported here), loading from a preset or YAML file with ``--set`` overrides, and dumping back
to YAML.

The presets live in ``afofc_drake/scenario/presets/*.yaml``.
"""

from afofc_drake.diagrams.actuation import ActuationConfig, DisturbanceConfig
from afofc_drake.diagrams.controllers import ComputedTorque, ControllerConfig, Fuzzy, Pd, Python, SlotineLi
from afofc_drake.diagrams.controllers.fuzzy import GainsConfig, JointScaleConfig
from afofc_drake.diagrams.references import (
    JointTrajectory,
    ReferenceConfig,
    SineComponent,
    Sines,
    SquareWave,
    TaskSpace,
    Waypoints,
)
from afofc_drake.diagrams.sensing import EncoderConfig
from afofc_drake.models.plant_config import LibraryRobot, PlantConfig
from afofc_drake.models.two_link import TwoLinkArm
from afofc_drake.models.urdf_arm import UrdfArm
from afofc_drake.scenario.configs import PayloadConfig, SamplingConfig, SmoothnessConfig
from afofc_drake.scenario.loading import (
    PRESET_DIR,
    apply_overrides,
    dump_scenario,
    load_scenario,
    preset_names,
    read_scenario,
    scenario_from_yaml_text,
    scenario_record,
)
from afofc_drake.scenario.scenario import CheckedScenario, Scenario, check_scenario, likely_causes, plain
from afofc_drake.systems.fuzzy_law import FuzzyConfig
from afofc_drake.systems.high_gain_observer import ObserverConfig
from afofc_drake.systems.joint_friction import FrictionConfig
from afofc_drake.systems.robust_law import RobustConfig

__all__ = [
    "PRESET_DIR",
    "ActuationConfig",
    "CheckedScenario",
    "ComputedTorque",
    "ControllerConfig",
    "DisturbanceConfig",
    "EncoderConfig",
    "FrictionConfig",
    "Fuzzy",
    "FuzzyConfig",
    "GainsConfig",
    "JointScaleConfig",
    "JointTrajectory",
    "LibraryRobot",
    "ObserverConfig",
    "PayloadConfig",
    "Pd",
    "PlantConfig",
    "Python",
    "ReferenceConfig",
    "RobustConfig",
    "SamplingConfig",
    "Scenario",
    "SineComponent",
    "Sines",
    "SlotineLi",
    "SmoothnessConfig",
    "SquareWave",
    "TaskSpace",
    "TwoLinkArm",
    "UrdfArm",
    "Waypoints",
    "apply_overrides",
    "check_scenario",
    "dump_scenario",
    "likely_causes",
    "load_scenario",
    "plain",
    "preset_names",
    "read_scenario",
    "scenario_from_yaml_text",
    "scenario_record",
]
