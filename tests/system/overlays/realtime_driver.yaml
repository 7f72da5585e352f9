# Overlay for system_test.sh (case realtime) on deploy/system/loopback.yaml: the driver in
# real-time mode only (one step length, added command latencies 0 and 100 ms), the report
# into ${TRIPRTD_OUT}/report.
driver:
  name: simulator
  binary: triprtd_simulator
  args: [--workers, "10", --worker-processes, "${TRIPRTD_WORKER_PROCESSES:-1}", --out, "${TRIPRTD_OUT}/report", --real-time-only, --real-time-latencies, "0", "100",
         --only-step-lengths, "1", --discovery-timeout-s, "30"]
