# The system of loopback.yaml split over two network namespaces joined by a veth pair, as two
# hosts would be (deploy/netns/netns.sh): the 10 planner workers in A, everything else in B.
# Each side loads its filled-in multi_host.xml (whitelist: its own veth address; initial
# peers: its own and the other side's) and uses the multi_host_udp profile.
#   deploy/netns/netns.sh up out/netns
#   triprtd_launch deploy/system/multi_host_netns.yaml --status-file out/launch_status.json
#   deploy/netns/netns.sh down
# ${VAR:-default} comes from the environment: netns.sh and the launcher read the same
# TRIPRTD_NETNS_A / TRIPRTD_NETNS_B (tests make them unique) and TRIPRTD_NETNS_DIR (the folder
# given to `netns.sh up`).
domain: 17
profiles: deploy/dds/profiles.xml
profile: multi_host_udp
bundle: out/bundle
config: deploy/config/offline.yaml
services:
  - name: planner_worker
    binary: triprtd_planner_worker
    count: 10
    args: [--worker-id, "{i}", --subintervals, "{n}", --deadline-ms, "1000"]
    netns: ${TRIPRTD_NETNS_A:-triprtd_a}
    extra_profiles: ["${TRIPRTD_NETNS_DIR:-out/netns}/multi_host_a.xml"]
  - name: arbiter
    binary: triprtd_arbiter
    args: [--workers, "10", --deadline-ms, "1000"]  # deterministic mode: every result is awaited
    bundle_flags: false
    netns: ${TRIPRTD_NETNS_B:-triprtd_b}
    extra_profiles: ["${TRIPRTD_NETNS_DIR:-out/netns}/multi_host_b.xml"]
  - name: human_prediction
    binary: triprtd_human_prediction
    bundle_flags: false
    netns: ${TRIPRTD_NETNS_B:-triprtd_b}
    extra_profiles: ["${TRIPRTD_NETNS_DIR:-out/netns}/multi_host_b.xml"]
  - name: knee_tracker
    binary: triprtd_knee_tracker
    netns: ${TRIPRTD_NETNS_B:-triprtd_b}
    extra_profiles: ["${TRIPRTD_NETNS_DIR:-out/netns}/multi_host_b.xml"]
driver:
  name: simulator
  binary: triprtd_simulator
  args: [--workers, "10", --out, out/report_dds_netns]
  netns: ${TRIPRTD_NETNS_B:-triprtd_b}
  extra_profiles: ["${TRIPRTD_NETNS_DIR:-out/netns}/multi_host_b.xml"]
