#!/usr/bin/env bash
# The outage study end to end, short (issue 23): tools/bench/outage.sh on the small bundle —
# a planner worker and the arbiter SIGKILLed during latency-bench runs, the knee tracker during
# the real-time experiment — each respawned by the launcher's default policy. Asserts every
# target of the study (respawn to ready <= 2 s; no round without a KneeCommand unless the
# arbiter was down; no wait past the deadline + 10 ms; the decisions before the kill and after
# the replacement is ready equal to the in-process planner's), that the report has the rows, and
# that nothing is left behind.
# Usage: outage_test.sh BUNDLE_DIR
source "$(dirname "$0")/../support/cli_test_prelude.sh"
bundle_dir="$1"
cd "$src"
source "$src/tests/support/dds_domain.sh"
triprtd_allocate_domains 1
[ -s "$bundle_dir/bundle/manifest.json" ] || fail "no small bundle in $bundle_dir (the system.bundle test makes it)"
source "$src/tests/support/dds_shm.sh"
shm_list >"$work/shm_before"
rc=0
timeout 250 tools/bench/outage.sh --out "$work" --bundle "$bundle_dir/bundle" --config "$bundle_dir/offline.yaml" \
  --domain "$domain" --kinds planner_worker,arbiter --experiment-kinds knee_tracker --requests 200 \
  --kill-after-s 1 >"$work/outage.txt" 2>&1 || rc=$?
cat "$work/outage.txt"
[ "$rc" -eq 0 ] || fail "outage.sh exit $rc"
j="$work/report_outage/outage.json"
jq -e '[.rows[].instance] == ["planner_worker_0", "arbiter_0"] and [.during_experiment[].instance] == ["knee_tracker_0"]' "$j" >/dev/null \
  || fail "rows: $(jq -c '[.rows[].instance, .during_experiment[].instance]' "$j")"
jq -e '[.rows[], .during_experiment[] | .misses == [] and .time_to_ready_s != null and .restarts == 1] | all' "$j" >/dev/null \
  || fail "targets: $(jq -c '[.rows[], .during_experiment[] | {instance, misses}]' "$j")"
# While a worker was down the rounds waited for the deadline, not longer; the arbiter's outage
# cost rounds without a command and nothing else.
jq -e '.rows[0] | .rounds_in_outage > 0 and .max_wait_in_outage_ms <= 85 and .without_command == 0' "$j" >/dev/null \
  || fail "worker row: $(jq -c '.rows[0]' "$j")"
jq -e '.rows[1] | .without_command == .without_command_in_outage and .unequal_before_kill == 0 and .unequal_after_ready == 0' "$j" >/dev/null \
  || fail "arbiter row: $(jq -c '.rows[1]' "$j")"
grep -q "^| planner_worker_0 | signal SIGKILL |" "$work/report_outage/outage.md" || fail "outage.md lacks the worker row"
# A restart storm with the real services: a corrupt bundle makes every planner worker refuse
# at once on each start; after restart_limit (5) restarts within the window one of them has
# failed, and the launcher stops everything and exits 1 naming it.
mkdir -p "$work/corrupt" "$work/storm_logs"
echo '{"not": "a manifest"}' >"$work/corrupt/manifest.json"
storm_rc=0
TRIPRTD_OUTAGE_DIR="$work/storm" timeout 60 build/tools/launch/triprtd_launch deploy/system/outage_bench.yaml \
  --bundle "$work/corrupt" --config "$bundle_dir/offline.yaml" --domain "$domain" --without latency_bench \
  --status-file "$work/storm.json" --log-dir "$work/storm_logs" >"$work/storm.txt" 2>&1 || storm_rc=$?
grep -E "FAILED|restarting planner_worker_0" "$work/storm.txt" || true
[ "$storm_rc" -eq 1 ] || fail "storm: launcher exit $storm_rc, expected 1: $(tail -n 5 "$work/storm.txt")"
grep -qE "service planner_worker_[0-9] FAILED: it ended 6 times within 60.000 s \(restart_limit 5\), the last with exit 2: stopping" \
  "$work/storm.txt" || fail "storm: no worker reported FAILED"
jq -e '[.processes[] | select(.failed)] | length >= 1 and all(.restarts | length == 5)' "$work/storm.json" >/dev/null \
  || fail "storm: $(jq -c '[.processes[] | {instance, failed, restarts: (.restarts | length)}]' "$work/storm.json")"
grep -q "manifest" "$work/storm_logs/planner_worker_0.log" || fail "storm: the worker's log does not say why it refused"
for pid in $(jq -r '.processes[].pid' "$work/storm.json"); do
  if kill -0 "$pid" 2>/dev/null; then fail "storm: process $pid still running"; fi
done
leaked=$(shm_leaked "$work/shm_before")
[ -z "$leaked" ] || fail "/dev/shm segments left behind: $leaked"
echo "[ measured ] $(jq -c '[.rows[], .during_experiment[] | {instance, time_to_ready_s, outage_s}]' "$j")"
echo "PASS: system outage"
