#!/usr/bin/env bash
# The lockstep against a late command (issue 25): the deployment under the launcher with the
# knee tracker on a second domain behind triprtd_command_delay_bridge, which holds every
# KneeCommand back DELAY_MS (the simulator, on the first domain, has it at once). A short
# experiment (one step length, deterministic, compared with the in-process run), then real time
# at +0 ms. Asserts:
#   - deterministic: the lockstep waited (ticks_waited_for_command > 0, a tick round trip of
#     about the delay) instead of stepping on the tracker's nominal answer: no transport failure,
#     no unsound plan, and every trial's outcome and cause equal to the in-process simulation's;
#   - real time: ticks the tracker answered without the plan are counted, and no fall is called
#     planned (a plan that reached the knee late is transport).
# Usage: command_delay_test.sh BUILD_DIR BUNDLE_DIR [DELAY_MS]
source "$(dirname "$0")/../support/cli_test_prelude.sh"
build="$1"
bundle_dir="$2"
delay_ms="${3:-500}"
cd "$src"
source "$src/tests/support/dds_domain.sh"
triprtd_allocate_domains 2  # the tracker is on domain + 1
[ -s "$bundle_dir/bundle/manifest.json" ] || fail "no small bundle in $bundle_dir (the system.bundle test makes it)"
bridge="$build/tests/system/triprtd_command_delay_bridge"
launch="$build/tools/launch/triprtd_launch"
for b in "$bridge" "$launch"; do [ -x "$b" ] || fail "missing $b"; done

cat >"$work/system.yaml" <<EOF
domain: $domain
profiles: deploy/dds/profiles.xml
profile: loopback_udp
services:
  - name: planner_worker
    binary: triprtd_planner_worker
    count: 10
    args: [--worker-id, "{i}", --subintervals, "{n}", --deadline-ms, "1000"]
  - name: arbiter
    binary: triprtd_arbiter
    args: [--workers, "10", --deadline-ms, "1000"]
    bundle_flags: false
  - name: human_prediction
    binary: triprtd_human_prediction
    bundle_flags: false
  - name: knee_tracker
    binary: triprtd_knee_tracker
    domain_offset: 1
  - name: command_delay_bridge
    binary: $bridge
    bundle_flags: false
    args: [--delay-ms, "$delay_ms"]
driver:
  name: simulator
  binary: triprtd_simulator
  args: [--workers, "10", --out, $work/report, --compare-in-process, --only-step-lengths, "1", --sampled, "1",
         --audit, "2", --oracle-grid, "0", --real-time-latencies, "0", --no-robustness,
         --await-healthy, "arbiter,human_prediction,planner_worker*10,command_delay_bridge"]
EOF
mkdir -p "$work/logs"
source "$src/tests/support/dds_shm.sh"
shm_list >"$work/shm_before"
set +e
timeout 240 "$launch" "$work/system.yaml" --bundle "$bundle_dir/bundle" --config "$bundle_dir/offline.yaml" \
  --status-file "$work/status.json" --log-dir "$work/logs" >"$work/launch.txt" 2>&1
rc=$?
set -e
cat "$work/launch.txt"
[ "$rc" -eq 0 ] || { tail -n 30 "$work"/logs/*.log; fail "launcher exit $rc"; }
grep -h "command_delay_bridge:" "$work/logs/command_delay_bridge_0.log" | tail -n 1

r="$work/report/report.json"
[ -s "$r" ] || fail "no report written"
c='.deployment.comparison_with_in_process'
show() { jq -c "{trial_causes, unsound_plans, waited: .deployment.ticks_waited_for_command, tick: .deployment.tick_round_trip,
  compared: $c | {trials_compared, trial_outcomes_equal, mismatches}, real_time: .deployment.real_time}" "$r"; }
check() { jq -e "$1" "$r" >/dev/null || { show; tail -n 20 "$work/logs/simulator_0.log"; fail "$2"; }; }
check '.feasible_k_h > 0' "no feasible K_h: the delay is tested on nothing"
check '.deployment.ticks_waited_for_command > 0' "no tick waited: the tracker had every command in time, the delay did not bite"
check ".deployment.tick_round_trip.max_us >= 0.8 * $delay_ms * 1000" "no tick waited about the delay"
check '.trial_causes.transport == 0 and .unsound_plans == 0' "the lockstep stepped without the command"
check "$c.trials_compared == (.trials + .audit_trials) and $c.trial_outcomes_equal == $c.trials_compared" \
  "a trial differs from the in-process simulation"
rt='.deployment.real_time[0]'
check "$rt.recovery_plans > 0 and $rt.ticks_plan_not_applied > 0" "real time: no tick was counted without the plan"
check "$rt.causes.fell_planned == 0" "real time: a fall with a late plan was called planned"
check "([$rt.causes[]] | add) == $rt.trials" "real time: the causes do not add up to the trials"
for pid in $(jq -r '.processes[].pid' "$work/status.json"); do
  if kill -0 "$pid" 2>/dev/null; then fail "process $pid still running after the launcher exited"; fi
done
leaked=$(shm_leaked "$work/shm_before")
[ -z "$leaked" ] || fail "/dev/shm segments left behind: $leaked"
echo "[ measured ] delay $delay_ms ms: $(show)"
echo "PASS: system command_delay"
