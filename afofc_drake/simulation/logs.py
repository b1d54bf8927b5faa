"""The loop's log as arrays: ``collect_arrays`` reads the logger that the diagram builder returns."""

import numpy as np

from afofc_drake.loop import ClosedLoop

# Arrays of log.npz, time along the first axis.
ARRAY_DOC = {
    "t": "[s] sample times",
    "q": "[rad] joint positions (plant)", "v": "[rad/s] joint velocities (plant)",
    "q_desired": "[rad]", "v_desired": "[rad/s]",
    "q_measured": "[rad] position as the controller reads it (encoder)",
    "e": "[rad, rad/s] true tracking error (q_d - q, q_d' - q')",
    "e_hat": "[rad, rad/s] observer estimate (output feedback only)",
    "v_hat": "[rad/s] q_d' - e2_hat (output feedback only)",
    "tau": "[N m] the controller's torque", "tau_applied": "[N m] the torque the plant receives (limit, + d)",
    "tau_d": "[N m] fuzzy torque", "tau_s": "[N m] robust torque",
    "theta_s": "[N m] robust adaptive gain", "theta_norm": "[N m] Frobenius norm of Theta",
    "theta_min": "[N m] smallest entry of Theta", "theta_max": "[N m] largest entry of Theta",
    "t_tick": "[s] every control tick (sampled loops only: sampling.period > 0)",
    "tau_tick": "[N m] the torque the plant receives at every tick (sampled loops only)",
}


def collect_arrays(loop: ClosedLoop, context) -> dict[str, np.ndarray]:
    n = loop.num_joints
    t, data = loop.signal_logs(context)
    arrays = {
        "t": t.copy(),
        "q": data["state"][:, :n], "v": data["state"][:, n:],
        "q_desired": data["q_desired"], "v_desired": data["v_desired"],
        "q_measured": data["q_measured"], "tau": data["tau"],
        "tau_applied": data.get("tau_applied", data["tau"]),
    }
    arrays["e"] = np.hstack([arrays["q_desired"] - arrays["q"], arrays["v_desired"] - arrays["v"]])
    if "theta_summary" in data:  # the fuzzy controller's signals
        arrays.update({
            "tau_d": data["tau_d"], "tau_s": data["tau_s"], "theta_s": data["theta_s"][:, 0],
            "theta_norm": data["theta_summary"][:, 0], "theta_min": data["theta_summary"][:, 1],
            "theta_max": data["theta_summary"][:, 2],
        })
    if loop.feedback == "output" and "e_used" in data:
        arrays["e_hat"] = data["e_used"]
        arrays["v_hat"] = data["fuzzy_input"][:, n:]
    if loop.torque_logger is not None:
        log = loop.torque_logger.FindLog(context)
        arrays["t_tick"], arrays["tau_tick"] = log.sample_times().copy(), log.data().T
    return {k: np.ascontiguousarray(v) for k, v in arrays.items()}
