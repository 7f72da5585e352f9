# The soak run (issue 9): the latency benchmark's deployment (10 planner workers, the arbiter
# with the paper's 75 ms deadline, the human prediction) driven through 10 000 planning rounds,
# back to back (--gap-ms 0: the soak looks for drift under the heaviest load the bench can make).
# The bench samples every process's RSS at the end of each 1 000 rounds (from the launcher's
# status file) and fails if one grows by more than 5 % from the first window's end to the last's,
# or if the last window's p99 exceeds 1.5 × the first's. tools/soak.sh runs it and also checks
# /dev/shm before and after.
#   TRIPRTD_LAUNCH_STATUS=out/launch_status_soak.json \
#     triprtd_launch deploy/system/soak.yaml --status-file out/launch_status_soak.json
# TRIPRTD_SOAK_PROFILE=shm runs it over shared memory instead of loopback UDP.
domain: 19
profiles: deploy/dds/profiles.xml
profile: ${TRIPRTD_SOAK_PROFILE:-loopback_udp}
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
driver:
  name: latency_bench
  binary: triprtd_latency_bench
  args: [--workers, "10", --requests, "${TRIPRTD_SOAK_REQUESTS:-10000}", --gap-ms, "0", --window, "1000", --pings, "200", --soak,
         --launch-status, "${TRIPRTD_LAUNCH_STATUS:-out/launch_status_soak.json}",
         --out, "${TRIPRTD_OUT:-out}/report_soak"]
