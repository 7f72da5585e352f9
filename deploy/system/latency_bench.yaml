# The latency benchmark's deployment: the planning services (the 10 planner workers in
# ${TRIPRTD_WORKER_PROCESSES:-1} planner_worker process(es) (1: the default deployment), process p owning every K_p index
# k = p mod P; the arbiter with the paper's 75 ms deadline; the human prediction), with
# triprtd_latency_bench as the driver: stumble event → knee command end to end over DDS, the
# bare round trip between two processes and the sequential in-process planner, in one run.
# One file for every configuration of the latency table (tools/bench/latency_table.sh):
# TRIPRTD_WORKER_PROCESSES = 1, 2, 5 or 10 processes, TRIPRTD_SOLVER = exact or ipopt.
#   triprtd_launch deploy/system/latency_bench.yaml
domain: 18
profiles: deploy/dds/profiles.xml
profile: loopback_udp
bundle: out/bundle
config: deploy/config/offline.yaml
services:
  - name: planner_worker
    binary: triprtd_planner_worker
    count: "${TRIPRTD_WORKER_PROCESSES:-1}"
    args: [--process, "{i}", --processes, "{n}", --subintervals, "10", --deadline-ms, "75",
           --solver, "${TRIPRTD_SOLVER:-exact}", --threads, "${TRIPRTD_WORKER_THREADS:-1}"]
  - name: arbiter
    binary: triprtd_arbiter
    args: [--workers, "10", --worker-processes, "${TRIPRTD_WORKER_PROCESSES:-1}", --deadline-ms, "75",
           --solver, "${TRIPRTD_SOLVER:-exact}"]
    bundle_flags: false
  - name: human_prediction
    binary: triprtd_human_prediction
    bundle_flags: false
driver:
  name: latency_bench
  binary: triprtd_latency_bench
  args: [--workers, "10", --worker-processes, "${TRIPRTD_WORKER_PROCESSES:-1}", --solver, "${TRIPRTD_SOLVER:-exact}",
         --requests, "${TRIPRTD_LATENCY_REQUESTS:-1000}", --back-to-back, "${TRIPRTD_LATENCY_REQUESTS:-1000}",
         "--count-results=${TRIPRTD_COUNT_RESULTS:-false}",
         --out, "${TRIPRTD_OUT:-out}/report_dds${TRIPRTD_LATENCY_SUFFIX:-}",
         --rounds-file, "${TRIPRTD_OUT:-out}/report_dds${TRIPRTD_LATENCY_SUFFIX:-}/latency_rounds.json"]
