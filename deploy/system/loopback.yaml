# The whole online system on one host over loopback UDP (deploy/dds/profiles.xml:
# loopback_udp, the default): the 10 planner workers (K_p subintervals) in
# ${TRIPRTD_WORKER_PROCESSES:-1} planner_worker process(es) — process p owns every K_p index
# k = p mod P; one is the fastest configuration measured on this 2-core machine
# (tools/bench/latency_table.sh; 2, 5 and 10 are supported) — the arbiter, the human prediction, the knee
# tracker, the recorder (every topic into ${TRIPRTD_OUT:-out}/recordings/experiment.mcap), and
# the simulator as the driver that runs the experiment and ends the run.
#   triprtd_launch deploy/system/loopback.yaml --status-file out/launch_status.json
# Format: README.md next to this file. Paths are relative to the directory the launcher runs in
# (the source root).
domain: 17
profiles: deploy/dds/profiles.xml
profile: loopback_udp
bundle: out/bundle
config: deploy/config/offline.yaml
services:
  - name: planner_worker
    binary: triprtd_planner_worker
    count: "${TRIPRTD_WORKER_PROCESSES:-1}"
    args: [--process, "{i}", --processes, "{n}", --subintervals, "10", --deadline-ms, "1000"]
  - name: arbiter
    binary: triprtd_arbiter
    # deterministic mode: every result is awaited
    args: [--workers, "10", --worker-processes, "${TRIPRTD_WORKER_PROCESSES:-1}", --deadline-ms, "1000"]
    bundle_flags: false   # plans from the workers' results only
  - name: human_prediction
    binary: triprtd_human_prediction
    bundle_flags: false
  - name: knee_tracker
    binary: triprtd_knee_tracker
  - name: recorder
    binary: triprtd_recorder
    # Health OK once every writer of the run is matched; the simulator (--recorders 1) waits for it.
    # A respawned recorder writes its own files ({restart_suffix}: "-restart1", …), not over these.
    args: [--out, "${TRIPRTD_OUT:-out}/recordings/experiment{restart_suffix}.mcap", --overwrite,
           --stats-file, "${TRIPRTD_OUT:-out}/recordings/experiment_recorder{restart_suffix}.json",
           --await-writers, "StumbleEvent,SensorState,TrialOutcome,HumanPrediction,PlanResult*${TRIPRTD_WORKER_PROCESSES:-1},KneeCommand,KneeTorque"]
driver:
  name: simulator
  binary: triprtd_simulator
  # The paper's protocol (3 sampled + 20 audit k_h per feasible K_h, a 21-point oracle), every
  # decision compared with the in-process planner, then the real-time mode at 0/10/50/100 ms.
  args: [--workers, "10", --worker-processes, "${TRIPRTD_WORKER_PROCESSES:-1}", --recorders, "1", --out, "${TRIPRTD_OUT:-out}/report_dds", --compare-in-process,
         --real-time-latencies, "0", "10", "50", "100"]
