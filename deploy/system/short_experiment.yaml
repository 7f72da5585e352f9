# Overlay (triprtd_launch --overlay, tools/launch/README.md): the driver of loopback.yaml runs
# a short experiment — one step length, 1 sampled + 2 audit trials per feasible K_h, no oracle
# grid — for the replay tests and the main job's record/replay report:
#   triprtd_launch deploy/system/loopback.yaml --overlay deploy/system/short_experiment.yaml
# TRIPRTD_STEP_LENGTH: the step length index (default 1); TRIPRTD_RECORDERS: recorders the
# simulator waits for before its first step (1 with loopback.yaml's recorder, 0 without it);
# the report goes to ${TRIPRTD_OUT:-out}/report_short.
driver:
  name: simulator
  binary: triprtd_simulator
  args: [--workers, "10", --worker-processes, "${TRIPRTD_WORKER_PROCESSES:-1}", --recorders, "${TRIPRTD_RECORDERS:-1}", --out, "${TRIPRTD_OUT:-out}/report_short", --no-robustness,
         --only-step-lengths, "${TRIPRTD_STEP_LENGTH:-1}", --sampled, "1", --audit, "2", --oracle-grid, "0"]
