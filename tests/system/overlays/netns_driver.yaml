# Overlay for system_test.sh (case netns) on deploy/system/multi_host_netns.yaml: the driver of
# loopback_driver.yaml, run in namespace B with that host's site profile.
driver:
  name: simulator
  binary: triprtd_simulator
  args: [--workers, "10", --out, "${TRIPRTD_OUT}/report", --no-robustness, --sampled, "1", --audit, "2", --oracle-grid, "0",
         --compare-in-process, --discovery-timeout-s, "30"]
  netns: ${TRIPRTD_NETNS_B:-triprtd_b}
  extra_profiles: ["${TRIPRTD_NETNS_DIR:-out/netns}/multi_host_b.xml"]
