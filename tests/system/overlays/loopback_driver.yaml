# Overlay for system_test.sh (case loopback; netns has netns_driver.yaml): the driver's run
# shortened (1 sampled + 2 audit trials per feasible K_h, no oracle grid), every decision
# compared with the in-process planner, a small robustness study (1 perturbed onset per step
# length, 2 k_h per held-out human, a 3 + 1 point adversarial search, 3 onsets), the report
# into ${TRIPRTD_OUT}/report.
driver:
  name: simulator
  binary: triprtd_simulator
  args: [--workers, "10", --worker-processes, "${TRIPRTD_WORKER_PROCESSES:-1}", --out, "${TRIPRTD_OUT}/report", --sampled, "1", --audit, "2", --oracle-grid, "0",
         --compare-in-process, --discovery-timeout-s, "30", --perturbed-onsets, "1", --held-out-k-h, "2",
         --adversarial-grid, "3", --adversarial-refine, "1", --adversarial-onsets, "3"]
