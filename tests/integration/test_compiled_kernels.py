"""The compiled kernels in the loops: one signature each, whatever the arm, the rule base and the form, so a
process (a Dask worker included) compiles each at most once."""

from afofc_drake.laws import kernels
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate


def test_every_loop_calls_each_kernel_with_one_signature():
    short = ["duration=0.05", "steady_start=0.01"]
    for name, extra in (("paper-output-feedback", []), ("paper-state-feedback", ["sampling.period=0.001"]),
                        ("ur5-output-feedback", []), ("ur5-output-feedback", ["sampling.period=0.001"])):
        assert simulate(load_scenario(name, short + extra)).metrics["status"] == "ok", name
    signatures = {kernel.__name__: len(kernel.signatures) for kernel in kernels.KERNELS}
    assert all(count <= 1 for count in signatures.values()), signatures
    # (what these call inside is compiled with them, or loaded with them from the cache)
    called_by_the_systems = ("fuzzy_pass", "robust_pass")
    assert all(signatures[name] == 1 for name in called_by_the_systems), signatures
