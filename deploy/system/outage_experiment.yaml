# The outage study's real-time experiment (tools/bench/outage.sh --experiment): the whole
# online system of loopback.yaml — 10 planner workers, the arbiter with the paper's 75 ms
# deadline, the human prediction, the knee tracker, the recorder — each restarted on failure by
# the launcher (the default policy), and the simulator in real-time mode as the driver
# (simulated time follows the wall clock from the catch; the knee is nominal until the plan
# arrives). Two passes of the same stumbles, so the second shows the system after the respawn.
#   TRIPRTD_OUTAGE_DIR=out/report_outage/experiment_arbiter triprtd_launch deploy/system/outage_experiment.yaml
domain: 21
profiles: deploy/dds/profiles.xml
profile: loopback_udp
bundle: out/bundle
config: deploy/config/offline.yaml
services:
  - name: planner_worker
    binary: triprtd_planner_worker
    count: 10
    args: [--worker-id, "{i}", --subintervals, "{n}", --deadline-ms, "75"]
  - name: arbiter
    binary: triprtd_arbiter
    args: [--workers, "10", --deadline-ms, "75"]
    bundle_flags: false
  - name: human_prediction
    binary: triprtd_human_prediction
    bundle_flags: false
  - name: knee_tracker
    binary: triprtd_knee_tracker
  - name: recorder
    binary: triprtd_recorder
    # A respawned recorder writes its own file ({restart_suffix}: "-restart1", …), not over the last.
    args: [--out, "${TRIPRTD_OUTAGE_DIR}/experiment{restart_suffix}.mcap", --overwrite,
           --await-writers, "StumbleEvent,SensorState,TrialOutcome,HumanPrediction,PlanResult*10,KneeCommand,KneeTorque"]
driver:
  name: simulator
  binary: triprtd_simulator
  args: [--workers, "10", --recorders, "1", --out, "${TRIPRTD_OUTAGE_DIR}", --real-time-only,
         --real-time-latencies, "0", "0", --plan-timeout-ms, "3000", --no-robustness]
