# Overlay for security_test.sh (case stack) on deploy/system/loopback_secure.yaml: the driver
# runs a short experiment (step length 1, 1 sampled + 2 audit trials, no oracle grid), every
# decision compared with the in-process planner, with the simulator's own DDS Security
# identity from ${TRIPRTD_SECURITY}; the report goes to ${TRIPRTD_OUT}/report.
driver:
  name: simulator
  binary: triprtd_simulator
  args: [--workers, "10", --recorders, "1", --out, "${TRIPRTD_OUT}/report", --no-robustness, --compare-in-process,
         --only-step-lengths, "1", --sampled, "1", --audit, "2", --oracle-grid, "0"]
  extra_profiles: ["${TRIPRTD_SECURITY}/simulator/secure.xml"]
