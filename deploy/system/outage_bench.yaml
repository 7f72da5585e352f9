# The outage study's deployment (tools/bench/outage.sh): the latency benchmark's planning
# services (10 planner workers, the arbiter with the paper's 75 ms deadline, the human
# prediction) and the recorder, each restarted on failure by the launcher (the default policy,
# backoff 100 ms); triprtd_latency_bench as the driver, writing every round to a rounds file. The
# study SIGKILLs one instance during the run and reads its outage from the status file and the
# rounds. The knee tracker is not here: it is downstream of the KneeCommand the bench measures
# (its outage is measured in the real-time experiment).
#   TRIPRTD_OUTAGE_DIR=out/report_outage/arbiter triprtd_launch deploy/system/outage_bench.yaml
domain: 20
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
  - name: recorder
    binary: triprtd_recorder
    # A respawned recorder writes its own file ({restart_suffix}: "-restart1", …), not over the last.
    args: [--out, "${TRIPRTD_OUTAGE_DIR}/bench{restart_suffix}.mcap", --overwrite,
           --await-writers, "StumbleEvent,HumanPrediction,PlanResult*10,KneeCommand"]
driver:
  name: latency_bench
  binary: triprtd_latency_bench
  args: [--workers, "10", --requests, "${TRIPRTD_OUTAGE_REQUESTS:-500}", --back-to-back, "0",
         --pings, "100", --out, "${TRIPRTD_OUTAGE_DIR}",
         --rounds-file, "${TRIPRTD_OUTAGE_DIR}/rounds.json",
         --note, "Outage study run: one process SIGKILLed during the rounds (outage.md)."]
