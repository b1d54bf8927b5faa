"""A run's folder: ``save_result`` writes log.npz, metrics.json, scenario.yaml (and a URDF arm's text, arm.urdf, and
a file-based reference's CSV, reference.csv)
atomically; ``load_result`` reads them back into the same ``Outcome``, on any machine that has the folder."""

from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

import numpy as np

from afofc_drake.models.urdf_arm import UrdfArm, prepare_urdf
from afofc_drake.results.atomic import AtomicFolder
from afofc_drake.results.files import ARM_FILE, LOG_FILE, METRICS_FILE, REFERENCE_FILE, SCENARIO_FILE
from afofc_drake.scenario import dump_scenario, plain, scenario_record
from afofc_drake.simulation import Outcome
from afofc_drake.validation import InputError


def write_result_files(result: Outcome, folder: Path) -> None:
    """The data files into an existing (temporary) ``folder``; ``save_result`` is the atomic form."""
    np.savez(folder / LOG_FILE, **result.arrays)
    (folder / METRICS_FILE).write_text(json.dumps(result.to_dict(), indent=2) + "\n")
    scenario = result.scenario
    reference_file = getattr(scenario.reference, "file", "")
    if reference_file:  # the task's CSV as the run read it, named by the folder's scenario.yaml
        shutil.copyfile(reference_file, folder / REFERENCE_FILE)
        scenario = dataclasses.replace(plain(scenario), reference=dataclasses.replace(scenario.reference,
                                                                                     file=REFERENCE_FILE))
    (folder / SCENARIO_FILE).write_text(dump_scenario(scenario))
    plant = result.scenario.plant
    if isinstance(plant, UrdfArm):  # the arm as the run read it, for a replay where the file is absent
        (folder / ARM_FILE).write_text(prepare_urdf(plant.file, tuple(plant.joints)).visual_text)


def save_result(result: Outcome, folder) -> Path:
    """Write the run's data into ``folder``, replacing it whole: a failure leaves the old folder as it was."""
    with AtomicFolder(folder) as tmp:
        write_result_files(result, tmp)
    return Path(folder)


def load_result(folder) -> Outcome:
    """Reload what ``save_result`` wrote."""
    folder = Path(folder)
    for name in (LOG_FILE, METRICS_FILE, SCENARIO_FILE):
        if not (folder / name).is_file():
            raise InputError(f"{folder / name} not found: not a result folder")
    with np.load(folder / LOG_FILE) as data:
        arrays = {k: data[k] for k in data.files}
    metrics = json.loads((folder / METRICS_FILE).read_text())
    # The scenario as it ran, taken as it is: its arm's file may be absent on this machine (ARM_FILE has its text).
    scenario = scenario_record((folder / SCENARIO_FILE).read_text())
    if getattr(scenario.reference, "file", "") == REFERENCE_FILE:  # the folder's copy, wherever the folder is
        reference = dataclasses.replace(scenario.reference, file=str(folder / REFERENCE_FILE))
        scenario = dataclasses.replace(scenario, reference=reference)
    return Outcome.from_dict(metrics, scenario, arrays)
