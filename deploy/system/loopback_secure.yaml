# loopback.yaml with DDS Security (deploy/dds/README.md: secure_loopback_udp): every process
# authenticates with its own identity, may only publish/subscribe what its permissions allow
# (only the arbiter writes KneeCommand, only the knee tracker KneeTorque), and every RTPS
# message is encrypted. Make the identities first (README in deploy/security/):
#   deploy/security/make_security.sh                     # into out/security
#   triprtd_launch deploy/system/loopback_secure.yaml --settle-ms 5000 --status-file out/launch_status.json
# ${TRIPRTD_SECURITY} points at another make_security.sh output folder. --settle-ms: discovery
# with security costs a handshake per pair of the 15 participants (seconds on 2 loaded cores),
# and the simulator checks only its own matches; without the wait the first round can start
# before the prediction's HumanPrediction reaches the arbiter (an explicit fallback).
domain: 23
profiles: deploy/dds/profiles.xml
profile: secure_loopback_udp
bundle: out/bundle
config: deploy/config/offline.yaml
services:
  - name: planner_worker
    binary: triprtd_planner_worker
    count: 10
    args: [--worker-id, "{i}", --subintervals, "{n}", --deadline-ms, "1000"]
    extra_profiles: ["${TRIPRTD_SECURITY:-out/security}/planner_worker_{i}/secure.xml"]
  - name: arbiter
    binary: triprtd_arbiter
    args: [--workers, "10", --deadline-ms, "1000"]  # deterministic mode: every result is awaited
    bundle_flags: false
    extra_profiles: ["${TRIPRTD_SECURITY:-out/security}/arbiter/secure.xml"]
  - name: human_prediction
    binary: triprtd_human_prediction
    bundle_flags: false
    extra_profiles: ["${TRIPRTD_SECURITY:-out/security}/human_prediction/secure.xml"]
  - name: knee_tracker
    binary: triprtd_knee_tracker
    extra_profiles: ["${TRIPRTD_SECURITY:-out/security}/knee_tracker/secure.xml"]
  - name: recorder
    binary: triprtd_recorder
    # Health OK once every writer of the run is matched; the simulator (--recorders 1) waits for it.
    args: [--out, "${TRIPRTD_OUT:-out}/recordings/experiment_secure{restart_suffix}.mcap", --overwrite,
           --stats-file, "${TRIPRTD_OUT:-out}/recordings/experiment_secure_recorder{restart_suffix}.json",
           --await-writers, "StumbleEvent,SensorState,TrialOutcome,HumanPrediction,PlanResult*10,KneeCommand,KneeTorque"]
    extra_profiles: ["${TRIPRTD_SECURITY:-out/security}/recorder/secure.xml"]
driver:
  name: simulator
  binary: triprtd_simulator
  args: [--workers, "10", --recorders, "1", --out, "${TRIPRTD_OUT:-out}/report_dds_secure", --no-robustness, --compare-in-process,
         --real-time-latencies, "0", "10", "50", "100"]
  extra_profiles: ["${TRIPRTD_SECURITY:-out/security}/simulator/secure.xml"]
