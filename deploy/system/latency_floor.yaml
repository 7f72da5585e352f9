# The latency benchmark's messaging floor: deploy/system/latency_bench.yaml with every planner
# worker in --messaging-only mode (each round answered at once with PLAN_DEADLINE, nothing
# planned; the arbiter falls back every round and so waits for all 10 results), in
# ${TRIPRTD_WORKER_PROCESSES:-10} planner_worker processes. Its end-to-end
# figures are what the deployment's messages alone cost on this machine: the part of
# StumbleEvent → KneeCommand that no faster planner can remove. A benchmark, never a deployment
# that drives a knee.
#   triprtd_launch deploy/system/latency_floor.yaml   → out/report_dds/floor/latency.md
domain: 19
profiles: deploy/dds/profiles.xml
profile: loopback_udp
bundle: out/bundle
config: deploy/config/offline.yaml
services:
  - name: planner_worker
    binary: triprtd_planner_worker
    count: "${TRIPRTD_WORKER_PROCESSES:-10}"
    args: [--process, "{i}", --processes, "{n}", --subintervals, "10", --deadline-ms, "75", --messaging-only]
  - name: arbiter
    binary: triprtd_arbiter
    args: [--workers, "10", --worker-processes, "${TRIPRTD_WORKER_PROCESSES:-10}", --deadline-ms, "75"]
    bundle_flags: false
  - name: human_prediction
    binary: triprtd_human_prediction
    bundle_flags: false
driver:
  name: latency_bench
  binary: triprtd_latency_bench
  args: [--workers, "10", --worker-processes, "${TRIPRTD_WORKER_PROCESSES:-10}", --requests, "${TRIPRTD_LATENCY_REQUESTS:-1000}",
         --back-to-back, "${TRIPRTD_LATENCY_REQUESTS:-1000}", --no-compare-decisions,
         --out, "${TRIPRTD_OUT:-out}/report_dds/floor${TRIPRTD_LATENCY_SUFFIX:-}",
         --note, "**Messaging floor**: every worker runs --messaging-only and plans nothing (each round is answered at once with PLAN_DEADLINE, so every round is an explicit fallback after all 10 results). The sequential row still plans."]
