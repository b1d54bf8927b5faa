"""Every file name a result folder holds, defined once."""

# A run's folder (``afofc run --out``): data, then its pages.
LOG_FILE = "log.npz"  # the logged arrays (simulation.logs.ARRAY_DOC)
METRICS_FILE = "metrics.json"  # the metrics, the status and the integrator statistics
SCENARIO_FILE = "scenario.yaml"  # the scenario as run: ``afofc run scenario.yaml`` runs it again
ARM_FILE = "arm.urdf"  # a URDF arm's prepared text (visuals kept), so that the folder replays on any machine
TRACKING_FIGURE = "tracking.png"
ERRORS_FIGURE = "errors.png"
TORQUE_FIGURE = "torque.png"  # the torque's last steady second and its spectrum (chatter)
FRAME_FIGURE = "frame_path.png"  # a task-space run: the frame's path against the target's
REFERENCE_FILE = "reference.csv"  # a file-based reference's CSV (!JointTrajectory, !TaskSpace {file}), as run
REPLAY_FILE = "replay.html"  # the Meshcat replay
REPORT_FILE = "report.html"  # every study's page too

# A study's folder.
RUNS_DIR = "runs"  # one run folder per case (sweep --keep-logs, reproduce)
SWEEP_CSV, SWEEP_SPEC, SWEEP_FIGURE = "sweep.csv", "sweep.yaml", "summary.png"
COMPARE_CSV, COMPARE_TABLE, COMPARE_CHART, COMPARE_TRACES = "compare.csv", "compare.md", "compare.png", \
    "nominal_errors.png"
COMPARE_PAYLOAD, COMPARE_SPEC = "payload_errors.png", "compare.yaml"
RECOVERY_CSV, RECOVERY_FIGURE = "recovery.csv", "recovery.png"
RECOVERY_DIR, INDEX_FILE = "recovery", "index.html"  # reproduce
TUNE_SPEC, TUNE_STUDY, TUNE_CSV, TUNE_BEST = "tune.yaml", "study.journal", "trials.csv", "best.yaml"
TUNE_HISTORY, TUNE_SLICE, TUNE_CALLS = "history.png", "parameters.png", "calls.json"
BENCH_SPEC, BENCH_CSV, BENCH_SUMMARY_CSV, BENCH_SUMMARY_MD = "bench.yaml", "bench.csv", "summary.csv", "summary.md"
BENCH_FAILURES, BENCH_SUCCESS_FIGURE, BENCH_RMS_FIGURE, BENCH_CHATTER_FIGURE = "failures.txt", "success.png", \
    "rms.png", "chatter.png"
BENCH_RATE_FIGURE = "rate.png"
