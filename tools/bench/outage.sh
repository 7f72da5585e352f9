#!/usr/bin/env bash
# The outage study (issue 23): for each service kind, one instance SIGKILLed in the middle of a
# latency-bench run (deploy/system/outage_bench.yaml), and again in the middle of the real-time
# experiment (deploy/system/outage_experiment.yaml, beside one run with nothing killed), under
# the launcher's default restart policy; then triprtd_outage_report turns the status files, the
# bench's rounds files and the simulator's realtime.json into OUT/report_outage/outage.md/json
# (tools/bench/README.md, "Outage study"). Bounded: each bench run is --requests rounds 20 ms
# apart, each experiment run two passes of 100 stumbles, all on loopback; every process is
# gone after each run.
set -euo pipefail
usage() {
  cat <<TXT
usage: tools/bench/outage.sh [--out DIR] [--kinds K,K,...] [--requests N] [--kill-after-s S]
  --out DIR         where the report goes (DIR/report_outage) and, by default, the bundle is (DIR/bundle); default out
  --bundle DIR      the artifact bundle (default DIR/bundle of --out)
  --config FILE     its offline config (default the system files': deploy/config/offline.yaml)
  --kinds LIST      service kinds to kill, one run each (default planner_worker,human_prediction,arbiter,recorder)
  --requests N      measured rounds per run (default 500)
  --kill-after-s S  seconds into the measured rounds before the kill (default 3)
  --experiment-kinds LIST  kinds killed during the real-time experiment (default
                    planner_worker,human_prediction,arbiter,knee_tracker,recorder), after one run
                    with nothing killed (deploy/system/outage_experiment.yaml)
  --no-experiment   only the latency-bench runs
  --domain D        DDS domain of every run (default each system file's: 20, 21)
TXT
}
out=out kinds=planner_worker,human_prediction,arbiter,recorder requests=500 kill_after_s=3 domain=()
bundle="" config=() experiment=1 experiment_kinds=planner_worker,human_prediction,arbiter,knee_tracker,recorder
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --bundle) bundle="$2"; shift 2 ;;
    --config) config=(--config "$2"); shift 2 ;;
    --kinds) kinds="$2"; shift 2 ;;
    --requests) requests="$2"; shift 2 ;;
    --kill-after-s) kill_after_s="$2"; shift 2 ;;
    --domain) domain=(--domain "$2"); shift 2 ;;
    --experiment-kinds) experiment_kinds="$2"; shift 2 ;;
    --no-experiment) experiment=0; shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "tools/bench/outage.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
cd "$(dirname "$0")/../.."
bundle=${bundle:-$out/bundle}
[ -s "$bundle/manifest.json" ] || { echo "tools/bench/outage.sh: no bundle in $bundle (run tools/main_job.sh or triprtd_offline all)" >&2; exit 2; }
launch=./build/tools/launch/triprtd_launch
report=./build/tools/bench/triprtd_outage_report
for b in "$launch" "$report" ./build/tools/bench/triprtd_latency_bench; do
  [ -x "$b" ] || { echo "tools/bench/outage.sh: missing $b (build first: tools/build.sh)" >&2; exit 2; }
done
root="$out/report_outage"
mkdir -p "$root"
# One run of system file $1 into folder $2; SIGKILLs instance $3 (none: "") $6 s after the line
# $5 appears in log $4 of the run's log folder. Leaves status.json and the driver's output.
run_one() {
  local system=$1 dir=$2 instance=$3 log=$4 pattern=$5 after=$6
  rm -rf "$dir"
  mkdir -p "$dir/logs"
  local started=$SECONDS launcher pid rc=0 p
  TRIPRTD_OUTAGE_DIR="$dir" TRIPRTD_OUTAGE_REQUESTS="$requests" \
    "$launch" "$system" --bundle "$bundle" "${config[@]}" "${domain[@]}" \
    --status-file "$dir/status.json" --log-dir "$dir/logs" >"$dir/launch.txt" 2>&1 &
  launcher=$!
  if [ -n "$instance" ]; then
    local deadline=$((SECONDS + 180))
    until grep -qF -- "$pattern" "$dir/logs/$log" 2>/dev/null; do
      if ! kill -0 "$launcher" 2>/dev/null || ((SECONDS > deadline)); then
        cat "$dir/launch.txt" >&2
        echo "tools/bench/outage.sh: '$pattern' never appeared in $dir/logs/$log" >&2
        kill -TERM "$launcher" 2>/dev/null || true
        wait "$launcher" || true
        exit 1
      fi
      sleep 0.1
    done
    sleep "$after"
    pid=$(jq -r --arg i "$instance" '.processes[] | select(.instance == $i) | .pid' "$dir/status.json")
    [ -n "$pid" ] && [ "$pid" -gt 0 ] || { echo "tools/bench/outage.sh: no pid for $instance" >&2; exit 1; }
    kill -KILL "$pid"
  fi
  wait "$launcher" || rc=$?
  # 1: a service exited before the stop (the one killed) — expected; the driver's own verdict is
  # in the status file.
  if [ -n "$instance" ]; then
    echo "  launcher exit $rc after $((SECONDS - started)) s; restarts: $(jq -c --arg i "$instance" '.processes[] | select(.instance == $i) | [.restarts[] | {cause, time_to_ready_s, outage_s}]' "$dir/status.json")"
  else
    echo "  launcher exit $rc after $((SECONDS - started)) s"
  fi
  for p in $(jq -r '.processes[].pid' "$dir/status.json"); do
    if kill -0 "$p" 2>/dev/null; then echo "tools/bench/outage.sh: process $p still running" >&2; exit 1; fi
  done
}

runs=()
IFS=, read -ra kind_list <<<"$kinds"
n=0
for kind in "${kind_list[@]}"; do
  n=$((n + 1))
  dir="$root/$kind"
  echo "outage study (latency bench) $n/${#kind_list[@]}: ${kind}_0 SIGKILLed ${kill_after_s} s into $requests rounds (logs: $dir/logs)"
  # The measured rounds begin after the bench's 50 warm-up rounds (about 1.2 s after its line).
  run_one deploy/system/outage_bench.yaml "$dir" "${kind}_0" latency_bench_0.log "rounds (+" \
    "$(awk -v s="$kill_after_s" 'BEGIN { print s + 1.2 }')"
  [ -s "$dir/rounds.json" ] || { tail -n 30 "$dir/launch.txt" "$dir/logs/latency_bench_0.log" >&2; echo "tools/bench/outage.sh: no rounds file" >&2; exit 1; }
  runs+=(--run "${kind}_0,$dir/status.json,$dir/rounds.json")
done
experiment_runs=()
if [ "$experiment" = 1 ]; then
  IFS=, read -ra experiment_list <<<"$experiment_kinds"
  echo "outage study (real-time experiment) 0/${#experiment_list[@]}: the undisturbed run (logs: $root/experiment_undisturbed/logs)"
  run_one deploy/system/outage_experiment.yaml "$root/experiment_undisturbed" "" "" "" 0
  [ -s "$root/experiment_undisturbed/realtime.json" ] || { tail -n 30 "$root/experiment_undisturbed/logs/simulator_0.log" >&2; echo "tools/bench/outage.sh: the undisturbed experiment wrote no realtime.json" >&2; exit 1; }
  n=0
  for kind in "${experiment_list[@]}"; do
    n=$((n + 1))
    dir="$root/experiment_$kind"
    echo "outage study (real-time experiment) $n/${#experiment_list[@]}: ${kind}_0 SIGKILLed ${kill_after_s} s into the first pass (logs: $dir/logs)"
    run_one deploy/system/outage_experiment.yaml "$dir" "${kind}_0" simulator_0.log "through the deployment," "$kill_after_s"
    [ -s "$dir/realtime.json" ] || { tail -n 30 "$dir/launch.txt" "$dir/logs/simulator_0.log" >&2; echo "tools/bench/outage.sh: no realtime.json" >&2; exit 1; }
    experiment_runs+=(--experiment-run "${kind}_0,$dir/status.json,$dir/realtime.json")
  done
  experiment_runs+=(--experiment-baseline "$root/experiment_undisturbed/realtime.json")
fi
cpu=$(grep -m1 "model name" /proc/cpuinfo | sed 's/.*: //')
setup="Latency bench, each row: one run of deploy/system/outage_bench.yaml (10 planner workers, the arbiter with a 75 ms deadline, the human prediction, the recorder; the latency bench as driver, $requests rounds 20 ms apart, exact solver), the instance SIGKILLed ${kill_after_s} s into the measured rounds and respawned by the launcher (restart: on-failure, backoff 100 ms). Machine: $(nproc) cores, $cpu. Rerun: tools/bench/outage.sh --out $out."
rc=0
"$report" "${runs[@]}" "${experiment_runs[@]}" --deadline-ms 75 --setup "$setup" --out "$root" || rc=$?
echo "outage study: $root/outage.md ($([ "$rc" -eq 0 ] && echo "every target met" || echo "targets missed"))"
exit "$rc"
