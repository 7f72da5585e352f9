# The latency benchmark's deployment: the planning services of loopback.yaml (10 planner
# workers, the arbiter with the paper's 75 ms deadline, the human prediction), with
# triprtd_latency_bench as the driver: stumble event → knee command end to end over DDS, the
# bare round trip between two processes and the sequential in-process planner, in one run.
#   triprtd_launch deploy/system/latency_bench.yaml
domain: 18
profiles: deploy/dds/profiles.xml
profile: loopback_udp
bundle: out/bundle
config: deploy/config/offline.yaml
services:
  - name: planner_worker
    binary: triprtd_planner_worker
    count: 10
    args: [--worker-id, "{i}", --subintervals, "{n}"]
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
  args: [--workers, "10", --requests, "1000", --out, "${TRIPRTD_OUT:-out}/report_dds"]
