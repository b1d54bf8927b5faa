"""A run's folder: ``save_result`` writes log.npz, metrics.json and scenario.yaml atomically; ``load_result``
reads them back into the same ``RunResult``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from afofc_drake.results.atomic import AtomicFolder
from afofc_drake.results.files import LOG_FILE, METRICS_FILE, SCENARIO_FILE
from afofc_drake.scenario import dump_scenario, scenario_from_yaml_text
from afofc_drake.simulation import RunResult


def write_result_files(result: RunResult, folder: Path) -> None:
    """The data files into an existing (temporary) ``folder``; ``save_result`` is the atomic form."""
    np.savez(folder / LOG_FILE, **result.arrays)
    (folder / METRICS_FILE).write_text(json.dumps(result.metrics, indent=2) + "\n")
    (folder / SCENARIO_FILE).write_text(dump_scenario(result.scenario))


def save_result(result: RunResult, folder) -> Path:
    """Write the run's data into ``folder``, replacing it whole: a failure leaves the old folder as it was."""
    with AtomicFolder(folder) as tmp:
        write_result_files(result, tmp)
    return Path(folder)


def load_result(folder) -> RunResult:
    """Reload what ``save_result`` wrote."""
    folder = Path(folder)
    for name in (LOG_FILE, METRICS_FILE, SCENARIO_FILE):
        if not (folder / name).is_file():
            raise FileNotFoundError(f"{folder / name} not found: not a result folder")
    with np.load(folder / LOG_FILE) as data:
        arrays = {k: data[k] for k in data.files}
    metrics = json.loads((folder / METRICS_FILE).read_text())
    return RunResult(scenario_from_yaml_text((folder / SCENARIO_FILE).read_text()), arrays, metrics)
