"""The compiled kernels in the loops: one signature each, whatever the arm, the rule base and the form, so a
process (a Dask worker included) compiles each at most once."""

import os
import subprocess
import sys

import pytest

from afofc_drake.laws import kernels
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate


def test_every_loop_calls_each_kernel_with_one_signature():
    short = ["duration=0.05", "steady_start=0.01"]
    for name, extra in (("paper-output-feedback", []), ("paper-state-feedback", ["sampling.period=0.001"]),
                        ("ur5-output-feedback", []), ("ur5-output-feedback", ["sampling.period=0.001"])):
        assert simulate(load_scenario(name, short + extra)).status == "ok", name
    signatures = {kernel.__name__: len(kernel.signatures) for kernel in kernels.KERNELS}
    assert all(count <= 1 for count in signatures.values()), signatures
    # (what these call inside is compiled with them, or loaded with them from the cache)
    called_by_the_systems = ("fuzzy_pass", "robust_pass")
    assert all(signatures[name] == 1 for name in called_by_the_systems), signatures


CHILD = """
import sys
from afofc_drake.laws import kernels
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate
simulate(load_scenario("paper-output-feedback", ["duration=0.05", "steady_start=0.01"]))
hits = sum(sum(k.stats.cache_hits.values()) for k in kernels.HOT)
print(hits, "scipy.linalg" in sys.modules, kernels.warm_kernels())
"""


@pytest.mark.slow
def test_a_fresh_install_compiles_once_and_says_so_and_a_later_process_loads_without_scipy(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    runs = [subprocess.run([sys.executable, "-c", CHILD], env=env, cwd=tmp_path, capture_output=True, text=True,
                           check=True) for _ in range(2)]
    said = [[line for line in run.stderr.splitlines() if line.startswith("afofc: compiled")] for run in runs]
    assert len(said[0]) == 1 and " in " in said[0][0] and said[0][0].endswith("later processes load them"), said
    assert said[1] == [], said[1]
    hits, scipy_linalg, warm_again = runs[1].stdout.split()
    assert int(hits) == len(kernels.HOT), runs[1].stdout  # every kernel the systems call, from the cache
    assert scipy_linalg == "False"  # numba's target set up without its BLAS check's import
    assert float(warm_again) == 0.0  # already loaded by the loop: nothing left to warm
