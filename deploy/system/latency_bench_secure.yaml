# latency_bench.yaml with DDS Security (deploy/dds/README.md: secure_loopback_udp; identities
# from deploy/security/make_security.sh, in ${TRIPRTD_SECURITY:-out/security}): the same
# rounds, now authenticated, access-controlled and encrypted (RTPS, metadata and data), so
# the two reports give the latency cost of security.
#   deploy/security/make_security.sh
#   triprtd_launch deploy/system/latency_bench_secure.yaml
domain: 24
profiles: deploy/dds/profiles.xml
profile: secure_loopback_udp
bundle: out/bundle
config: deploy/config/offline.yaml
services:
  - name: planner_worker
    binary: triprtd_planner_worker
    count: 10
    args: [--worker-id, "{i}", --subintervals, "{n}", --deadline-ms, "75"]
    extra_profiles: ["${TRIPRTD_SECURITY:-out/security}/planner_worker_{i}/secure.xml"]
  - name: arbiter
    binary: triprtd_arbiter
    args: [--workers, "10", --deadline-ms, "75"]
    bundle_flags: false
    extra_profiles: ["${TRIPRTD_SECURITY:-out/security}/arbiter/secure.xml"]
  - name: human_prediction
    binary: triprtd_human_prediction
    bundle_flags: false
    extra_profiles: ["${TRIPRTD_SECURITY:-out/security}/human_prediction/secure.xml"]
driver:
  name: latency_bench
  binary: triprtd_latency_bench
  args: [--workers, "10", --requests, "1000", --out,
         "${TRIPRTD_OUT:-out}/report_dds_secure"]
  extra_profiles: ["${TRIPRTD_SECURITY:-out/security}/latency_bench/secure.xml"]
