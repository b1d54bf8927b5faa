"""The compiled kernels in the loops: one signature each, whatever the arm, the rule base and the form, so a
process (a Dask worker included) compiles each at most once."""

import os
import subprocess
import sys

import pytest

from afofc_drake.laws import kernel_cache
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate


def test_every_loop_calls_each_kernel_with_one_signature():
    short = ["duration=0.05", "steady_start=0.01"]
    for name, extra in (("paper-output-feedback", []), ("paper-state-feedback", ["sampling.period=0.001"]),
                        ("ur5-output-feedback", []), ("ur5-output-feedback", ["sampling.period=0.001"])):
        assert simulate(load_scenario(name, short + extra)).status == "ok", name
    for name, extra in (("paper-output-feedback", ["controller.fused=false"]),
                        ("ur5-output-feedback", ["sampling.period=0.001", "controller.fused=false"])):
        assert simulate(load_scenario(name, short + extra)).status == "ok", name
    for driver in ("!Panda {}", "!Iiwa {command_loss: {share: 0.1, seed: 1}}"):
        assert simulate(load_scenario("panda-output-feedback", [*short, f"driver={driver}"])).status == "ok", driver
    signatures = {kernel.__name__: len(kernel.signatures) for kernel in kernel_cache.HOT}
    assert all(count <= 1 for count in signatures.values()), signatures
    # (what these call inside is compiled with them, or loaded with them from the cache)
    called_by_the_systems = ("controller_pass", "observed_pass", "fuzzy_pass", "robust_pass", "driver_pass")
    assert all(signatures[name] == 1 for name in called_by_the_systems), signatures


CHILD = """
import sys
from afofc_drake.laws import kernel_cache
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate
simulate(load_scenario("paper-output-feedback", ["duration=0.05", "steady_start=0.01"]))
used = [kernel for kernel in kernel_cache.HOT if kernel.signatures]
hits = sum(sum(k.stats.cache_hits.values()) for k in used)
registries = "numba.np.polynomial.polynomial_core" in sys.modules  # one of numba's target set-up's imports
print(len(used), hits, "scipy.linalg" in sys.modules, registries, kernel_cache.warm_kernels() > 0)
"""


@pytest.mark.slow
def test_a_fresh_install_compiles_once_and_says_so_and_a_later_process_loads_without_numbas_set_up(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    runs = [subprocess.run([sys.executable, "-c", CHILD], env=env, cwd=tmp_path, capture_output=True, text=True,
                           check=True) for _ in range(2)]
    said = [[line for line in run.stderr.splitlines() if line.startswith("afofc: compiled")] for run in runs]
    # the loop compiles its one kernel and says so; warm_kernels then compiles the rest, and says so too
    assert len(said[0]) == 2 and "(1 of 1 not in numba's cache) in " in said[0][0], said
    assert all(line.endswith("later processes load them") for line in said[0]), said
    assert said[1] == [], said[1]
    used, hits, scipy_linalg, registries, warmed = runs[1].stdout.split()
    assert int(used) == 1, runs[1].stdout  # the fused loop loads only its one kernel (kernels load where used)
    assert int(hits) == 1, runs[1].stdout  # ... from the cache
    assert scipy_linalg == "False"  # numba's target set up without its BLAS check's import
    assert registries == "False"  # ... and not set up at all to load a cached kernel (kernel_cache._load_cached)
    assert warmed == "True"  # warm_kernels then loads the others, which this loop had not needed
