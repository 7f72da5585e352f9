#!/usr/bin/env bash
# The other catch scenarios (stumbles.scenarios: weak_hold, paper_physics) on the bundle's gaits,
# each through its own chain — stumbles, fits, target sets, reachable sets, the in-process
# experiment (no robustness study, no Ipopt, no plots: the side-by-side table needs none of
# them) — the two chains at once, then the three scenarios side by side into
# OUT/report/scenarios.md. Needs OUT/bundle (the default scenario's bundle) and
# OUT/report/report.json. Each line of progress names the scenario, the stage (done/total) and
# the elapsed time; the exit status is 1 if any stage failed.
#   tools/experiment/scenarios.sh [--out DIR]
# The benchmark command (tools/bench/benchmarks.sh) runs it first, after the main job.
set -euo pipefail
usage() { sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; }
out="${TRIPRTD_OUT:-out}"
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "scenarios.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
cd "$(dirname "$0")/../.."
config=deploy/config/offline.yaml
offline=./build/tools/offline/triprtd_offline
[ -x "$offline" ] || { echo "scenarios.sh: missing $offline (run the main job's build first)" >&2; exit 2; }
[ -s "$out/bundle/gaits.json" ] || { echo "scenarios.sh: no gaits in $out/bundle (run the offline stages first)" >&2; exit 2; }
scenarios=(weak_hold paper_physics)
start=$SECONDS

# One scenario's chain; prints "scenarios: NAME i/5 STAGE done|FAILED (elapsed)" per stage.
chain() {
  local scenario=$1 bundle="$out/bundle_$1" i=0 stage
  mkdir -p "$bundle"
  if ! cmp -s "$out/bundle/gaits.json" "$bundle/gaits.json"; then
    cp "$out/bundle/gaits.json" "$out/bundle/manifest.json" "$bundle/"  # the same gaits
  fi
  for stage in stumbles fits targetsets reach experiment; do
    i=$((i + 1))
    if [ "$stage" = experiment ]; then
      ./build/tools/experiment/triprtd_experiment --in-process --config "$config" \
        --scenario "$scenario" --bundle "$bundle" --out "$out/report_$scenario" --no-plots \
        --no-ipopt --no-robustness > "$out/report_$scenario.log" 2>&1 || {
        echo "scenarios: $scenario $i/5 $stage FAILED ($((SECONDS - start)) s; log $out/report_$scenario.log)"
        return 1
      }
    else
      "$offline" "$stage" --config "$config" --bundle "$bundle" --scenario "$scenario" \
        --no-plots > "$bundle/$stage.log" 2>&1 || {
        echo "scenarios: $scenario $i/5 $stage FAILED ($((SECONDS - start)) s; log $bundle/$stage.log)"
        return 1
      }
    fi
    echo "scenarios: $scenario $i/5 $stage done ($((SECONDS - start)) s)"
  done
}

mkdir -p "$out/report"
pids=()
for scenario in "${scenarios[@]}"; do
  chain "$scenario" &
  pids+=($!)
done
failed=0
for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
specs=(--scenario "$(sed -n 's/^  scenario: *\([a-z_]*\).*/\1/p' "$config")=$out/bundle:$out/report")
for scenario in "${scenarios[@]}"; do
  specs+=(--scenario "$scenario=$out/bundle_$scenario:$out/report_$scenario")
done
if ((failed == 0)); then
  ./build/tools/experiment/triprtd_scenarios --config "$config" "${specs[@]}" \
    --out "$out/report/scenarios.md" || failed=1
fi
echo "scenarios: $([ $failed = 0 ] && echo "every chain done" || echo FAILED), $((SECONDS - start)) s wall"
exit "$failed"
