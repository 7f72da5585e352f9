# The latency benchmark's messaging floor: deploy/system/latency_bench.yaml with every planner
# worker in --messaging-only mode (each PlanRequest answered at once with PLAN_DEADLINE, nothing
# planned; the arbiter falls back every round and so waits for all 10 results). Its end-to-end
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
    count: 10
    args: [--worker-id, "{i}", --subintervals, "{n}", --messaging-only]
  - name: arbiter
    binary: triprtd_arbiter
    args: [--workers, "10", --deadline-ms, "75"]
    bundle_flags: false
  - name: human_prediction
    binary: triprtd_human_prediction
    bundle_flags: false
driver:
  name: latency_bench
  binary: triprtd_latency_bench
  args: [--workers, "10", --requests, "1000", --out, "${TRIPRTD_OUT:-out}/report_dds/floor",
         --note, "**Messaging floor**: every worker runs --messaging-only and plans nothing (each PlanRequest is answered at once with PLAN_DEADLINE, so every round is an explicit fallback after all 10 results). The sequential row still plans."]
