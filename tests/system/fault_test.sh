#!/usr/bin/env bash
# Fault injection (issue 9), bounded: the deployment under the launcher with the 10 planner
# workers on a second DDS domain behind triprtd_fault_bridge, which also runs the arbiter as
# its child. The simulator runs a short experiment (2 step lengths × 10 K̄h, deterministic, then
# real time at +0, +10, +20, +50 and +100 ms: 120 planning rounds; on the obstacle trip about a
# quarter of the small bundle's rounds have a feasible result, and the faults that only bite on
# one need their rounds) while the bridge goes through its schedule:
# dropped, duplicated, reordered, stale and delayed PlanResults; the arbiter stopped mid-round
# and killed mid-trial, each time started again; then workers killed mid-plan until 1, 3 and 9
# of the 10 are dead. Asserts:
#   - every round the arbiter started was decided by the deadline, as a recovery from a result
#     forwarded for that round in time (the lowest feasible K̄p of those), or as an explicit
#     fallback when none was feasible in time (fault_oracle.h): 0 violations;
#   - every fault of the schedule had its rounds, and the faults really happened (counts);
#   - the experiment kept going: the simulator ran to its end (exit 0) with its report, and
#     only stumbles written while an arbiter was being replaced went without a KneeCommand;
#   - the launcher reports exactly the killed worker processes (9 K_p dead with 10 processes),
#     every other process stopped cleanly,
#     no process and no /dev/shm file is left.
# With PROCESSES < 10 the 10 workers run in that many planner_worker processes (process p owns
# every K_p k = p mod PROCESSES): a killed process loses all of its K_p, and "kill9" stops at
# one process left.
# Usage: fault_test.sh BUILD_DIR BUNDLE_DIR [SCHEDULE] [PROCESSES]
source "$(dirname "$0")/../support/cli_test_prelude.sh"
build="$1"
bundle_dir="$2"
schedule="${3:-none:1,drop:5,duplicate:3,reorder:3,stale:3,delay:3,arbiter_term:2,arbiter_kill:2,kill1:4,kill3:4,kill9:4}"
processes="${4:-10}"
[[ "$processes" =~ ^(1|2|5|10)$ ]] || fail "PROCESSES must divide 10 (1, 2, 5 or 10), got '$processes'"
stumbles=120  # 2 step lengths x 10 K_h x (deterministic + 5 real-time latencies)
cd "$src"
# TRIPRTD_KEEP=DIR keeps the scratch folder (logs, status, the bridge's per-round report) there.
if [ -n "${TRIPRTD_KEEP:-}" ]; then trap 'rm -rf "$TRIPRTD_KEEP"; cp -r "$work" "$TRIPRTD_KEEP"; rm -rf "$work"' EXIT; fi
source "$src/tests/support/dds_domain.sh"
triprtd_allocate_domains 2  # the workers are on domain + 1
[ -s "$bundle_dir/bundle/manifest.json" ] || fail "no small bundle in $bundle_dir (the system.bundle test makes it)"
bridge="$build/tests/system/triprtd_fault_bridge"
launch="$build/tools/launch/triprtd_launch"
for b in "$bridge" "$launch" "$build/services/arbiter/triprtd_arbiter"; do [ -x "$b" ] || fail "missing $b"; done

cat >"$work/system.yaml" <<EOF
domain: $domain
profiles: deploy/dds/profiles.xml
profile: loopback_udp
services:
  - name: planner_worker
    binary: triprtd_planner_worker
    count: $processes
    args: [--process, "{i}", --processes, "{n}", --subintervals, "10", --deadline-ms, "200"]
    domain_offset: 1
  - name: human_prediction
    binary: triprtd_human_prediction
    bundle_flags: false
  - name: knee_tracker
    binary: triprtd_knee_tracker
  - name: fault_bridge
    binary: $bridge
    bundle_flags: false
    args: [--arbiter-binary, $build/services/arbiter/triprtd_arbiter, --launch-status, $work/status.json,
           --report, $work/faults.json, --deadline-ms, "200", --schedule, "$schedule",
           --worker-processes, "$processes"]
driver:
  name: simulator
  binary: triprtd_simulator
  args: [--workers, "10", --worker-processes, "$processes", --out, $work/report, --sampled, "1", --audit, "2", --oracle-grid, "0",
         --no-robustness, --plan-timeout-ms, "3000", --discovery-timeout-s, "30", --real-time-latencies, "0", "10", "20", "50", "100",
         --await-healthy, "arbiter,human_prediction,knee_tracker"]
EOF
# (The workers' Health is on domain + 1, out of the simulator's sight: it waits for the rest.)
mkdir -p "$work/logs"
source "$src/tests/support/dds_shm.sh"
shm_list >"$work/shm_before"

set +e
timeout 280 "$launch" "$work/system.yaml" --on-failure keep --bundle "$bundle_dir/bundle" \
  --config "$bundle_dir/offline.yaml" --status-file "$work/status.json" --log-dir "$work/logs" >"$work/launch.txt" 2>&1
rc=$?
set -e
cat "$work/launch.txt"
show_logs() { tail -n 60 "$work/logs/fault_bridge_0.log" "$work/logs/simulator_0.log"; }
# The launcher says 1: services (the killed workers) exited unexpectedly; the driver's own code
# is in the status file.
[ "$rc" -eq 1 ] || { show_logs; fail "launcher exit $rc, expected 1 (the killed workers)"; }
jq -e '.processes[] | select(.driver) | .exit_code == 0' "$work/status.json" >/dev/null \
  || { show_logs; fail "the simulator did not run to its end: $(jq -c '.processes[] | select(.driver)' "$work/status.json")"; }

f="$work/faults.json"
[ -s "$f" ] || { show_logs; fail "the bridge wrote no report"; }
sed -n '/^fault_bridge: [0-9]* rounds/,$p' "$work/logs/fault_bridge_0.log"

# No round decided against the rules.
jq -e '.violations | length == 0' "$f" >/dev/null || fail "violations: $(jq -c .violations "$f")"
if ! jq -e '[.by_fault[].lost] | add == 0' "$f" >/dev/null; then
  echo "lost rounds: $(jq -c '[.rounds[] | select(.verdict == "lost")]' "$f")"
  echo "restart windows: $(jq -c .restart_windows "$f"), arbiter exits: $(jq -c .arbiter_exits "$f")"
  show_logs
  fail "rounds started but never decided: $(jq -c .by_fault "$f")"
fi
# Every phase had its rounds in which the fault bit (a feasible result duplicated, reordered,
# delayed or injected stale; the arbiter killed during trials; …), and each fault happened.
jq -e '.phases_completed == .phases' "$f" >/dev/null \
  || fail "the experiment ended in phase $(jq .phases_completed "$f") of $(jq .phases "$f"): $(jq -c .by_fault "$f")"
IFS=, read -ra phases <<<"$schedule"
for p in "${phases[@]}"; do
  name=${p%%:*} n=${p##*:}
  jq -e --arg f "$name" --argjson n "$n" '.by_fault[$f].effective >= $n' "$f" >/dev/null \
    || fail "fault $name: $(jq -c --arg f "$name" '.by_fault[$f]' "$f"), expected $n rounds in which it bit"
done
count() { jq "[.by_fault[].$1] | add" "$f"; }
has() { [[ ",$schedule" == *",$1:"* ]]; }
if has drop; then [ "$(count results_dropped)" -gt 0 ] || fail "no result was dropped"; fi
if has duplicate; then [ "$(count results_duplicated)" -gt 0 ] || fail "no result was duplicated"; fi
if has delay; then [ "$(count results_delayed)" -gt 0 ] || fail "no result was delayed"; fi
if has stale; then [ "$(count stale_injected)" -gt 0 ] || fail "no stale result was injected"; fi
restarts=0
for p in "${phases[@]}"; do [[ $p == arbiter_* ]] && restarts=$((restarts + ${p##*:})); done
jq -e --argjson n "$((restarts + 1))" '.arbiter_starts == $n' "$f" >/dev/null \
  || fail "arbiter started $(jq .arbiter_starts "$f") times, expected $((restarts + 1))"
if has kill9; then
  # Processes are killed until 9 K_p are dead or one process is left.
  per=$((10 / processes)) want_procs=$(( (9 + 10 / processes - 1) / (10 / processes) ))
  [ "$want_procs" -gt $((processes - 1)) ] && want_procs=$((processes - 1))
  want_dead=$((want_procs * per))
  jq -e --argjson n "$want_dead" '.workers_killed | length == $n' "$f" >/dev/null \
    || fail "killed K_p $(jq -c .workers_killed "$f"), expected $want_dead (processes $(jq -c .worker_processes_killed "$f"))"
  # The bridge killed no fault rounds' worth of the wrong thing: the launcher saw those 9 pids
  # die by SIGKILL, and every other process stop cleanly.
  for pid in $(jq -r '.workers_killed_pids[]' "$f"); do
    jq -e --argjson p "$pid" '.processes[] | select(.pid == $p) | .signal == "SIGKILL" and .service == "planner_worker"' \
      "$work/status.json" >/dev/null || fail "killed pid $pid is not a SIGKILLed worker in the launcher's status"
  done
  jq -e --argjson k "$(jq -c .workers_killed_pids "$f")" \
    '[.processes[] | select((.pid | IN($k[])) | not) | select(.killed or (.signal != null and .signal != "SIGTERM") or ((.exit_code // 0) != 0 and (.exit_code // 0) != 143))] | length == 0' \
    "$work/status.json" >/dev/null || fail "a process other than the killed workers ended badly: $(jq -c '.processes[] | {instance, exit_code, signal, killed}' "$work/status.json")"
fi

# The experiment kept going: its report is there, with the deterministic run and the five
# real-time runs; rounds without a KneeCommand only where an arbiter restart was under way (at
# most one per restart: a StumbleEvent written while no arbiter was matched).
r="$work/report/report.json"
[ -s "$r" ] || fail "the simulator wrote no report"
jq -e '.deployment.rounds == 20 and (.deployment.real_time | length) == 5' "$r" >/dev/null \
  || fail "the experiment is incomplete: $(jq -c '.deployment | {rounds, real_time}' "$r")"
# Every stumble (the bridge saw each StumbleEvent) started a round, or fell into a restart
# window (from the signal to the first round the next arbiter served: the event is volatile and
# the new arbiter not yet matched; or up to the arbiter's 3 s join wait before the signal, while
# the stopped one may still have been waiting for its HumanPrediction). A round the next
# stumble opened before the mid-trial SIGKILL came dies undecided with its arbiter
# (killed_undecided, the oracle's verdict: only there may a started round have no command). A stumble in a window either got no command at all, or got a
# fallback without a round: the new arbiter had its StumbleEvent but not its HumanPrediction,
# and fell back when the join wait (3 s) ran out. The simulator counts every stumble without a
# command, and a late fallback as one without (its trial ended before it came), or not.
jq -e --argjson n "$stumbles" '.stumbles_seen == $n' "$f" >/dev/null || fail "the bridge saw $(jq .stumbles_seen "$f") of the $stumbles stumbles"
jq -e '.stumbles_lost_elsewhere | length == 0' "$f" >/dev/null \
  || fail "stumbles lost outside an arbiter restart: $(jq -c .stumbles_lost_elsewhere "$f")"
jq -e '.stumbles_answered_unplanned_elsewhere | length == 0' "$f" >/dev/null \
  || fail "stumbles answered without a round outside an arbiter restart: $(jq -c .stumbles_answered_unplanned_elsewhere "$f")"
started=$(jq .rounds_total "$f")
lost=$(jq .stumbles_lost_in_restart "$f")
unplanned=$(jq .stumbles_answered_unplanned_in_restart "$f")
[ $((started + lost + unplanned)) -eq "$stumbles" ] \
  || fail "$started rounds + $lost stumbles lost + $unplanned answered without a round != the $stumbles stumbles"
# One account, by request id, not two counters: every request the simulator logged without a
# KneeCommand is one the bridge logged in a restart, and every one the bridge saw get no
# command at all (lost in a restart, or its round killed undecided) the simulator logged so.
# A stumble of a restart window that was answered — without a round, or by a round the new
# arbiter started late — may have been answered after the simulator stopped waiting: either.
jq -n --slurpfile f "$f" --slurpfile r "$r" '
  ($r[0].deployment | [.requests_without_command[]] + [.real_time[].requests_without_command[]]) as $sim
  | ($f[0] | .stumbles_lost_in_restart_ids + [.rounds[] | select(.verdict == "killed_undecided") | .request_id]) as $none
  | ($none + $f[0].stumbles_answered_unplanned_in_restart_ids + $f[0].rounds_started_in_restart_ids) as $excused
  | {simulator_without_command: $sim, unexcused: ($sim - $excused), unnoticed: ($none - $sim)}' >"$work/accounting.json"
jq -e '.unexcused == [] and .unnoticed == []' "$work/accounting.json" >/dev/null || {
  show_logs
  fail "requests without a KneeCommand, simulator against bridge: $(jq -c . "$work/accounting.json")"
}
killed=$(jq .rounds_killed_undecided "$f")
# Every trial of the experiment has a cause, and they add up.
jq -e '([.trial_causes[]] | add) == (.trials + .audit_trials)' "$r" >/dev/null \
  || fail "the trial causes do not add up: $(jq -c .trial_causes "$r")"

# Nothing left behind.
for pid in $(jq -r '.processes[].pid' "$work/status.json"); do
  if kill -0 "$pid" 2>/dev/null; then fail "process $pid still running after the launcher exited"; fi
done
if pgrep -f "triprtd_arbiter.*--domain $domain " >/dev/null; then fail "an arbiter of the bridge is still running"; fi
leaked=$(shm_leaked "$work/shm_before")
[ -z "$leaked" ] || fail "/dev/shm segments left behind: $leaked"

echo "[ measured ] $(jq -c '{rounds_total, stumbles_seen, stumbles_lost_in_restart, stumbles_answered_unplanned_in_restart, unplanned_answer_after_ms, restart_windows, by_fault, workers_killed, arbiter_starts, arbiter_exits, results_sent, late_results_forwarded, stale_after_restart}' "$f")"
echo "[ measured ] accounting by request id: $(jq -c '{simulator_without_command: (.simulator_without_command | length), unexcused, unnoticed}' "$work/accounting.json"), $killed rounds killed undecided"
echo "[ measured ] simulator: $(jq -c '{trial_causes} + (.deployment | {rounds, missing_commands, fallbacks, real_time: [.real_time[] | {added_latency_ms, recovered, trials, recovery_plans, without_command, causes}]})' "$r")"
grep -h "arbiter: .*rounds:" "$work/logs/fault_bridge_0.log" | sed 's/^/[ arbiter summary ] /' || true
echo "PASS: system faults"
