#!/usr/bin/env bash
# The whole deployment as separate processes, started by the launcher from the system file:
# 10 planner workers, the arbiter, the human prediction and the knee tracker, with the
# simulator as the driver running a short experiment (2 step lengths × 10 K̄h, 1 sampled and
# 2 audit k_h each) in lockstep with the tracker, and comparing every decision with the
# in-process planner. Asserts the outcomes, then that no process and no /dev/shm segment of
# the run is left.
#   loopback  deploy/system/loopback.yaml on a test-unique domain
#   netns     deploy/system/multi_host_netns.yaml: workers in one network namespace, the rest in
#             another, joined by veth (exit 77 = SKIP where namespaces cannot be created)
#   realtime  deploy/system/loopback.yaml with the driver in real-time mode only (one step length,
#             +0 and +100 ms added latency): simulated time runs on; the plan is applied only after
#             it has arrived and the added latency has passed
# Usage: system_test.sh LAUNCH_BINARY BUNDLE_DIR CASE
source "$(dirname "$0")/../support/cli_test_prelude.sh"
bundle_dir="$2"
case_name="$3"
cd "$src"
PATH="$PATH:/usr/sbin:/sbin"
source "$src/tests/support/dds_domain.sh"
triprtd_allocate_domains 1
export TRIPRTD_OUT="$work"  # the system file's recorder writes below it
[ -s "$bundle_dir/bundle/manifest.json" ] || fail "no small bundle in $bundle_dir (the system.bundle test makes it)"

case "$case_name" in
loopback | realtime) system=deploy/system/loopback.yaml ;;
netns)
  netns="$src/deploy/netns/netns.sh"
  if ! reason=$("$netns" check 2>&1); then echo "SKIP: $reason"; exit 77; fi
  export TRIPRTD_NETNS_A="triprtd_sa_$$" TRIPRTD_NETNS_B="triprtd_sb_$$" TRIPRTD_NETNS_DIR="$work/netns"
  trap '"$netns" down; rm -rf "$work"' EXIT
  "$netns" up "$TRIPRTD_NETNS_DIR" >/dev/null
  system=deploy/system/multi_host_netns.yaml ;;
*) fail "unknown case $case_name" ;;
esac

# The system file's services as they are, its driver replaced by a shortened run with the report
# in the scratch folder (overlays/<case>_driver.yaml).
overlay="tests/system/overlays/${case_name}_driver.yaml"
mkdir -p "$work/logs"
source "$src/tests/support/dds_shm.sh"
shm_list >"$work/shm_before"

set +e
"$bin" "$system" --overlay "$overlay" --domain "$domain" --bundle "$bundle_dir/bundle" --config "$bundle_dir/offline.yaml" \
  --status-file "$work/status.json" --log-dir "$work/logs" >"$work/launch.txt" 2>&1
rc=$?
set -e
cat "$work/launch.txt"
[ "$rc" -eq 0 ] || { tail -n 20 "$work"/logs/*.log; fail "launcher exit $rc"; }

# Every process ran where the file says, and none is left.
# loopback.yaml hosts the 10 workers in ${TRIPRTD_WORKER_PROCESSES:-1} process(es), the netns file in 10.
want_workers="${TRIPRTD_WORKER_PROCESSES:-1}"; [ "$case_name" = netns ] && want_workers=10
procs=$(jq '[.processes[]] | length' "$work/status.json")
[ "$procs" -ge $((want_workers + 4)) ] || fail "status lists $procs processes, expected $want_workers worker processes + 3 services + the driver"
workers=$(jq '[.processes[] | select(.service == "planner_worker")] | length' "$work/status.json")
[ "$workers" -eq "$want_workers" ] || fail "$workers planner_worker processes, expected $want_workers"
for pid in $(jq -r '.processes[].pid' "$work/status.json"); do
  if kill -0 "$pid" 2>/dev/null; then fail "process $pid still running after the launcher exited"; fi
done
leaked=$(shm_leaked "$work/shm_before")
[ -z "$leaked" ] || fail "/dev/shm segments left behind: $leaked"

# The outcomes.
if [ "$case_name" = realtime ]; then
  r="$work/report/realtime.json"
  [ -s "$r" ] || fail "no realtime.json written"
  jq -e 'length == 2' "$r" >/dev/null || fail "expected two real-time runs: $(jq -c . "$r")"
  # The plan is applied only once it has arrived and the added latency has passed.
  jq -e '.[1].added_latency_ms == 100 and .[1].plan_applied_median_ms >= 100' "$r" >/dev/null \
    || fail "at +100 ms a plan was applied early: $(jq -c '.[1]' "$r")"
  jq -e '.[0].plan_applied_median_ms < .[1].plan_applied_median_ms' "$r" >/dev/null || fail "latency had no effect"
  # Every K_h with a recovery plan at +0 ms recovers (the deterministic run certifies them).
  jq -e '.[0].recovery_plans > 0 and .[0].recovered >= .[0].recovery_plans' "$r" >/dev/null \
    || fail "at +0 ms a planned recovery failed: $(jq -c '.[0]' "$r")"
  echo "[ measured ] $(jq -c . "$r")"
  echo "PASS: system $case_name"
  exit 0
fi
r="$work/report/report.json"
[ -s "$r" ] || fail "no report written"
# On a failed outcome: what the next reader needs from the CI log alone — every trial that did
# not recover (cause, why), the comparison's mismatches, and what simulator and tracker logged
# about commands and waits.
evidence() {
  echo "--- evidence"
  jq -c '.per_k_h[] | select(any(.trials[]; .trip_rtd_recovered | not)) | {step_length, k_h, k_p, k_p_subinterval,
    trials: [.trials[] | select(.trip_rtd_recovered | not) | {k_h, audit, cause, failure}]}' "$r"
  jq -c '{trial_causes, deployment: .deployment | {missing_commands, ticks_waited_for_command,
    mismatches: .comparison_with_in_process.mismatches}}' "$r"
  grep -hE "warn|error|KneeCommand|waited" "$work"/logs/simulator_0.log "$work"/logs/knee_tracker_0.log | tail -n 40 || true
}
check() { jq -e "$1" "$r" >/dev/null || { evidence; fail "$2"; }; }
check '.feasible_k_h > 0' "no feasible K_h"
check '([.trial_causes[]] | add) == (.trials + .audit_trials)' \
  "the trial causes do not add up to the trials"
check '.trial_causes.transport == 0' "trials whose plan reached the knee late or not at all: $(jq .trial_causes.transport "$r")"
check '.unsound_plans == 0' "unsound plans (fell with the planned knee on time): $(jq .unsound_plans "$r")"
check '.trip_rtd_successes == .trials' "a TRIP-RTD trial did not recover"
check '.audit_successes == .audit_trials' "an audit trial did not recover"
check '.deployment.missing_commands == 0' "rounds without a KneeCommand"
c='.deployment.comparison_with_in_process'
check "$c.trials_compared == (.trials + .audit_trials) and $c.trial_outcomes_equal == $c.trials_compared" \
  "trial outcomes differ from the in-process simulation: $(jq -c "$c | {trials_compared, trial_outcomes_equal}" "$r")"
check "$c.landings_equal == $c.trials_compared and .landing.trials > 0" \
  "heel strikes differ from the in-process simulation: $(jq -c "$c | {trials_compared, landings_equal}" "$r")"
jq -e "$c.decisions_compared == 20 and $c.decisions_equal == 20" "$r" >/dev/null \
  || { evidence; fail "decisions differ from the in-process planner: $(jq -c "$c" "$r")"; }
jq -e "$c.max_kp_difference <= 1e-9" "$r" >/dev/null || fail "k_p* differs by more than 1e-9"
if [ "$case_name" = loopback ]; then
  # The robustness study through the deployment decides what it decides in process: the same
  # protocol and study in one process, every trial (plan, refusal, cause, heel strike) equal.
  experiment="$(dirname "$bin")/../experiment/triprtd_experiment"
  "$experiment" --in-process --config "$bundle_dir/offline.yaml" --bundle "$bundle_dir/bundle" --out "$work/in_process" \
    --sampled 1 --audit 2 --oracle-grid 0 --no-ipopt --no-plots --perturbed-onsets 1 --held-out-k-h 2 \
    --adversarial-grid 3 --adversarial-refine 1 --adversarial-onsets 3 >"$work/in_process.txt" 2>&1 \
    || { cat "$work/in_process.txt"; fail "the in-process experiment failed"; }
  untimed='.robustness | del(.wall_time_s, .adversarial.seconds) | .adversarial.k_h |= map(del(.seconds))'
  jq -S "$untimed" "$r" >"$work/robust_dds.json"
  jq -S "$untimed" "$work/in_process/report.json" >"$work/robust_in_process.json"
  cmp -s "$work/robust_dds.json" "$work/robust_in_process.json" || {
    diff "$work/robust_dds.json" "$work/robust_in_process.json" | head -n 40
    fail "the robustness study over DDS differs from the in-process one"; }
  check '.robustness.perturbed_onsets.summary.trials == 20 and (.robustness.held_out_humans | length) == 5' \
    "the robustness study did not run its trials"
  echo "[ measured ] robustness over DDS equals in process: $(jq -c '.robustness | {perturbed: .perturbed_onsets.summary | {trials, planned, refused, unsound}, adversarial_unsound: .adversarial.unsound, wall_time_s}' "$r")"
fi
if [ "$case_name" = netns ]; then
  # The workers ran in A, everything else in B.
  jq -e --arg a "$TRIPRTD_NETNS_A" '[.processes[] | select(.service == "planner_worker") | .netns == $a] | all' \
    "$work/status.json" >/dev/null || fail "a worker ran outside $TRIPRTD_NETNS_A"
  jq -e --arg b "$TRIPRTD_NETNS_B" '[.processes[] | select(.service != "planner_worker") | .netns == $b] | all' \
    "$work/status.json" >/dev/null || fail "a service ran outside $TRIPRTD_NETNS_B"
fi
echo "[ measured ] $(jq -c '{feasible_k_h, trials, audit_trials, unsound_plans, trial_causes, ticks_waited_for_command: .deployment.ticks_waited_for_command, event_to_command: .deployment.event_to_command, tick_round_trip: .deployment.tick_round_trip, comparison: .deployment.comparison_with_in_process | {decisions_equal, decisions_compared, feasible_sets_equal, subproblems_compared, trial_outcomes_equal, trials_compared}}' "$r")"
echo "PASS: system $case_name"
