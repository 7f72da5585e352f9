#!/usr/bin/env bash
# The latency table (issue 19, DESIGN.md §5): one run over every worker configuration, processes
# × K_p per process = 1×10, 2×5, 5×2 and 10×1, each through deploy/system/latency_bench.yaml
# (stumbles 20 ms apart and back to back; median, p99 and max of stumble → command; the bare
# DDS round trip and the sequential in-process planner measured in the same launch, as ratios;
# every command compared with the in-process planner's decision), the messaging floors of 1×10 and 10×1
# (deploy/system/latency_floor.yaml), then the Ipopt path in the same configurations against
# Ipopt in sequence in one process (each subproblem 75 ms of CPU time, as the paper ran its 10),
# counting the PlanResults that hit the deadline.
# Writes out/report_dds/latency_table/{latency_table.md,latency_table.json} and one folder per
# configuration. Run it alone on the machine (timings).
#   tools/bench/latency_table.sh [--requests N] [--ipopt-requests N] [--no-ipopt] [--out DIR]
set -euo pipefail
usage() {
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  cat <<'USAGE'
Options:
  --requests N        rounds per series on the exact path (default 1000)
  --ipopt-requests N  rounds per series on the Ipopt path (default 200)
  --no-ipopt          only the exact path and the floor
  --out DIR           output folder (default out/report_dds/latency_table)
USAGE
}
requests=1000 ipopt_requests=200 ipopt=1 out=out/report_dds/latency_table
while [ $# -gt 0 ]; do
  case "$1" in
    --requests) requests="$2"; shift 2 ;;
    --ipopt-requests) ipopt_requests="$2"; shift 2 ;;
    --no-ipopt) ipopt=0; shift ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "latency_table.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for n in "$requests" "$ipopt_requests"; do
  [[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "latency_table.sh: --requests/--ipopt-requests: '$n' is not a positive integer" >&2; exit 2; }
done
cd "$(dirname "$0")/../.."
launch=build/tools/launch/triprtd_launch
[ -x "$launch" ] || { echo "latency_table.sh: missing $launch (build first: tools/build.sh)" >&2; exit 2; }
[ -s out/bundle/manifest.json ] || { echo "latency_table.sh: no bundle in out/bundle (run the main job or tools/offline first)" >&2; exit 2; }
mkdir -p "$out/logs"
rm -f "$out"/runs.tsv
start=$(date +%s)
runs=(exact:1 exact:2 exact:5 exact:10 floor:1 floor:10)
[ "$ipopt" -eq 1 ] && runs+=(ipopt:1 ipopt:2 ipopt:5 ipopt:10)
done_runs=0
for run in "${runs[@]}"; do
  kind="${run%%:*}" p="${run##*:}" k=$((10 / ${run##*:}))
  name="${kind}_${p}x${k}"
  n="$requests"; [ "$kind" = ipopt ] && n="$ipopt_requests"
  file=deploy/system/latency_bench.yaml; [ "$kind" = floor ] && file=deploy/system/latency_floor.yaml
  solver=exact; [ "$kind" = ipopt ] && solver=ipopt
  count=false; [ "$kind" = ipopt ] && count=true
  mkdir -p "$out/logs/$name"
  echo "latency_table: [$((done_runs + 1))/${#runs[@]}] $name: $p processes × $k K_p, $solver, $n rounds per series ($(( $(date +%s) - start )) s so far)"
  rc=0
  TRIPRTD_WORKER_PROCESSES="$p" TRIPRTD_SOLVER="$solver" TRIPRTD_LATENCY_REQUESTS="$n" TRIPRTD_COUNT_RESULTS="$count" \
    TRIPRTD_OUT="$out" TRIPRTD_LATENCY_SUFFIX="/$name" \
    "$launch" "$file" --log-dir "$out/logs/$name" >"$out/logs/$name/launch.txt" 2>&1 || rc=$?
  json="$out/report_dds/$name/latency.json"
  [ "$kind" = floor ] && json="$out/report_dds/floor/$name/latency.json"
  if [ "$rc" -ne 0 ] || [ ! -s "$json" ]; then
    tail -n 30 "$out/logs/$name/launch.txt" >&2
    echo "latency_table: $name failed (launcher exit $rc; logs in $out/logs/$name)" >&2
    exit 1
  fi
  printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$kind" "$p" "$k" "$json" >>"$out/runs.tsv"
  done_runs=$((done_runs + 1))
done

# The table: one row per configuration; ratios against the sequential in-process planner of the
# same launch (exact or Ipopt, as the row).
jq -s --rawfile tsv "$out/runs.tsv" '
  ($tsv | split("\n") | map(select(length > 0) | split("\t"))) as $rows
  | [range(0; length) as $i | .[$i] + {name: $rows[$i][0], kind: $rows[$i][1],
      processes: ($rows[$i][2] | tonumber), kp_per_process: ($rows[$i][3] | tonumber)}]' \
  $(cut -f5 "$out/runs.tsv") >"$out/latency_table.json"
{
  echo "# Latency table: stumble event → knee command over DDS, by worker configuration"
  echo
  echo "One run of tools/bench/latency_table.sh on this 2-core machine, $(date -u +%Y-%m-%d), profile loopback_udp; 10 K_p workers in P processes (process p owns every k ≡ p mod P). Spaced: stumbles 20 ms after the previous command; back to back: the next stumble as soon as the command is in. Ratios are medians over the same launch's sequential in-process planner (same solver). Same decision: commands equal to the in-process planner's decision (exact path). Exact path: $requests rounds per series; Ipopt: $ipopt_requests."
  echo
  echo "| configuration | solver | spaced median / p99 / max [µs] | back to back median / p99 / max [µs] | sequential in process median / p99 [µs] | ratio (spaced median / sequential) | bare DDS round trip median [µs] | same decision | PlanResults that hit the deadline |"
  echo "|---|---|---|---|---|---|---|---|---|"
  jq -r '.[] | [
      (if .kind == "floor" then "\(.processes)×\(.kp_per_process) messaging floor (plans nothing)" else "\(.processes)×\(.kp_per_process)" end),
      .solver,
      "\(.end_to_end.median_us|round) / \(.end_to_end.p99_us|round) / \(.end_to_end.max_us|round)",
      "\(.end_to_end_back_to_back.median_us|round) / \(.end_to_end_back_to_back.p99_us|round) / \(.end_to_end_back_to_back.max_us|round)",
      "\(.sequential_in_process.median_us|round) / \(.sequential_in_process.p99_us|round)",
      (.ratio_end_to_end_over_sequential_median * 100 | round / 100 | tostring),
      (.bare_round_trip.median_us|round|tostring),
      (if .same_decisions < 0 then "–" else "\(.same_decisions) / \(.end_to_end.count), back to back \(.same_decisions_back_to_back) / \(.end_to_end_back_to_back.count)" end),
      (if .solver == "ipopt" then "\((.result_statuses.deadline // 0) + (.result_statuses_back_to_back.deadline // 0)) of \(([.result_statuses[]] | add // 0) + ([.result_statuses_back_to_back[]] | add // 0)) (sequential baseline: \(.sequential_ipopt_deadlines))" else "–" end)
    ] | "| " + join(" | ") + " |"' "$out/latency_table.json"
} >"$out/latency_table.md"
cat "$out/latency_table.md"
echo "latency_table: ${#runs[@]} configurations in $(( $(date +%s) - start )) s; $out/latency_table.md"
