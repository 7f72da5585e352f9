#!/usr/bin/env bash
# The benchmark command: what used to make the main job long, run on its own after it (it needs
# the main job's bundle; it builds what it runs besides, target triprtd_benchmarks). (0) The
# other catch scenarios (weak_hold, paper_physics), each through its own chain on the bundle's
# gaits, and the three side by side into OUT/report/scenarios.md (tools/experiment/scenarios.sh).
# (1) The latency benchmark over the default deployment (deploy/system/latency_bench.yaml: stumble
# event → knee command spaced and back to back, the bare round trip, the sequential in-process
# planner, every decision compared; the rounds file for report.html's histograms) into
# OUT/report_dds/latency.md/json; (2) the messaging floor (latency_floor.yaml) into
# OUT/report_dds/floor/; (3) the same with DDS Security (latency_bench_secure.yaml, identities
# made by deploy/security/make_security.sh) into OUT/report_dds_secure/; (4) the soak, 10 000
# rounds (tools/soak.sh) into OUT/report_soak/; (5) the latency benchmark with the live Foxglove
# bridge off and on and a viewer subscribed (tools/bench/bridge_compare.sh) into
# OUT/report_dds/bridge_compare/; (6) record and replay: the main job's recording checked by the
# reference reader, replayed and recorded again, the recorder's throughput and CPU overhead
# (tools/replay/record_replay_report.sh) into OUT/report_record/; then both report pages
# again, now with the scenarios and the latency histograms. Each step is named when it fails and the command exits 1; the
# steps after it still run. Run it alone on the machine (timings).
#   tools/bench/benchmarks.sh [--out DIR] [--soak-requests N]
set -euo pipefail
usage() {
  sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'
  cat <<'USAGE'
Options:
  --out DIR          the main job's output folder (default out, or $TRIPRTD_OUT)
  --soak-requests N  rounds of the soak (default 10000)
USAGE
}
out="${TRIPRTD_OUT:-out}" soak_requests=10000
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --soak-requests) soak_requests="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "benchmarks.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$soak_requests" =~ ^[1-9][0-9]*$ ]] || { echo "benchmarks.sh: --soak-requests: '$soak_requests' is not a positive integer" >&2; exit 2; }
cd "$(dirname "$0")/../.."
launch=build/tools/launch/triprtd_launch
echo "== build: what the benchmarks run (target triprtd_benchmarks)"
TRIPRTD_BUILD_TARGET=triprtd_benchmarks bash tools/build.sh > /dev/null
[ -s "$out/bundle/manifest.json" ] || { echo "benchmarks.sh: no bundle in $out/bundle (run the main job first: tools/main_job.sh)" >&2; exit 2; }
export TRIPRTD_OUT="$out"
mkdir -p "$out/logs"
failed=()
total=9 done_steps=0 start=$SECONDS
step() {
  local name=$1 rc=0
  shift
  echo "== [$((done_steps + 1))/$total] $name (elapsed $((SECONDS - start)) s)"
  "$@" || rc=$?
  done_steps=$((done_steps + 1))
  if ((rc != 0)); then
    echo "benchmarks: FAILED (exit $rc): $name"
    failed+=("$name")
  fi
  return 0
}
step "the other catch scenarios, each through its own chain, side by side (progress: $out/logs/scenarios.log)" \
  bash -c 'set -o pipefail; tools/experiment/scenarios.sh --out "$1" 2>&1 | tee "$1/logs/scenarios.log"' _ "$out"
step "the latency benchmark (logs: $out/logs)" "$launch" deploy/system/latency_bench.yaml \
  --bundle "$out/bundle" --status-file "$out/launch_status_bench.json" --log-dir "$out/logs"
step "the latency floor: workers that plan nothing (logs: $out/logs)" "$launch" deploy/system/latency_floor.yaml \
  --bundle "$out/bundle" --status-file "$out/launch_status_floor.json" --log-dir "$out/logs"
secure() {
  deploy/security/make_security.sh --out "$out/security" > /dev/null &&
    env TRIPRTD_SECURITY="$out/security" "$launch" deploy/system/latency_bench_secure.yaml \
      --bundle "$out/bundle" --status-file "$out/launch_status_bench_secure.json" --log-dir "$out/logs"
}
step "the latency benchmark with DDS Security (logs: $out/logs)" secure
step "the soak, $soak_requests rounds (limits: $out/report_soak/latency.md)" tools/soak.sh --out "$out" \
  --requests "$soak_requests"
step "the latency benchmark with the Foxglove bridge off and on" tools/bench/bridge_compare.sh \
  --out "$out/report_dds/bridge_compare"
step "record and replay: the recording checked, replayed and recorded again; recorder throughput and overhead" \
  bash tools/replay/record_replay_report.sh "$out"
step "the in-process report page with the scenarios" tools/experiment/report_html.sh in-process \
  --report "$out/report" --bundle "$out/bundle"
step "the DDS report page with the latency histograms" tools/experiment/report_html.sh dds \
  --report "$out/report_dds" --recordings "$out/recordings"

echo
for f in "$out/report/scenarios.md" "$out/report_dds/latency.md" "$out/report_dds/floor/latency.md" "$out/report_dds_secure/latency.md" \
  "$out/report_dds/bridge_compare/bridge_compare.md" "$out/report_record/record.md"; do
  cat "$f" 2>/dev/null || echo "(no $f)"
  echo
done
sed -n '/^## Soak/,$p' "$out/report_soak/latency.md" 2>/dev/null || echo "(no soak report)"
echo "benchmarks: $((SECONDS - start)) s wall"
if ((${#failed[@]} > 0)); then
  echo "benchmarks: ${#failed[@]} step(s) FAILED:"
  for name in "${failed[@]}"; do echo "- $name"; done
  exit 1
fi
echo "benchmarks: every step passed"
