"""Running a built loop: ClosedLoop -> Outcome (``outcome``: its status, typed metrics and arrays). The simulator's
settings (``simulator``), the run monitor (``monitor``), the logs as arrays (``logs``) and the metrics
(``metrics``); ``simulate`` does all of it.
"""

from afofc_drake.simulation.logs import ARRAY_DOC, collect_arrays
from afofc_drake.simulation.metrics import compute_metrics
from afofc_drake.simulation.monitor import (
           DIVERGENCE_BOUND_Q,
           DIVERGENCE_BOUND_V,
           PeriodCheck,
           ProgressReport,
           RunMonitor,
           SteadyBound,
)
from afofc_drake.simulation.outcome import Metrics, Outcome
from afofc_drake.simulation.run import simulate
from afofc_drake.simulation.simulator import apply_simulator_config, integrator_statistics, make_simulator
from afofc_drake.simulation.status import RunStatus

__all__ = ["ARRAY_DOC", "DIVERGENCE_BOUND_Q", "DIVERGENCE_BOUND_V", "Metrics", "Outcome", "PeriodCheck",
           "ProgressReport", "RunMonitor", "RunStatus", "SteadyBound",
           "apply_simulator_config", "collect_arrays", "compute_metrics", "integrator_statistics",
           "make_simulator", "simulate"]
