#!/usr/bin/env bash
# The record/replay part of the main job (DESIGN.md §6), into OUT/report_record/record.{md,json}.
# This script only launches; `triprtd_replay report` counts, compares and writes the report:
#  1. the full experiment's recording (made by the recorder in deploy/system/loopback.yaml during
#     the DDS run): per topic, what the simulator wrote or took against what was recorded;
#  2. the recording opened by the reference MCAP reader (@mcap/core, tools/mcap_check);
#  3. round trip: the recording replayed as fast as possible and recorded again
#     (deploy/system/replay_roundtrip.yaml): identical payloads per topic; the re-recording's
#     rate is the recorder's throughput under the fastest publisher this machine has;
#  4. CPU overhead: a short DDS experiment (deploy/system/short_experiment.yaml, step length 4)
#     with and without the recorder, alternated 3 times: wall and CPU time of all its processes
#     (the launcher's status file), and the recorder's own CPU.
# Usage: tools/replay/record_replay_report.sh [OUT_DIR]   (default: $TRIPRTD_OUT or out)
# The short runs use OUT_DIR/bundle with $TRIPRTD_CONFIG (default deploy/config/offline.yaml) and
# step length $TRIPRTD_OVERHEAD_STEP_LENGTH (default 4).
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-${TRIPRTD_OUT:-out}}"
rec="$out/recordings"
dir="$out/report_record"
mkdir -p "$dir" "$out/logs"
replay=build/tools/replay/triprtd_replay
launch=build/tools/launch/triprtd_launch
fail() { echo "record_replay_report: $*" >&2; exit 1; }
[ -s "$rec/experiment.mcap" ] || fail "no $rec/experiment.mcap: run the DDS experiment first (deploy/system/loopback.yaml)"
# DDS domains no test running beside the main job holds.
source tests/support/dds_domain.sh
triprtd_allocate_domains 2

# 2. The reference reader.
if command -v node >/dev/null && [ -d tools/mcap_check/node_modules ]; then
  node tools/mcap_check/mcap_check.mjs "$rec/experiment.mcap" >"$dir/mcap_check.json" && check="accepted" || check="REFUSED"
else
  check="not run (node or tools/mcap_check/node_modules missing)"
fi
echo "reference MCAP reader (@mcap/core): $check"

# 3. Round trip.
TRIPRTD_REPLAY_IN="$rec/experiment.mcap" TRIPRTD_REPLAY_OUT="$rec/replayed.mcap" \
  "$launch" deploy/system/replay_roundtrip.yaml --bundle "$out/bundle" \
  --config "${TRIPRTD_CONFIG:-deploy/config/offline.yaml}" --domain "$domain" --settle-ms 1500 --log-dir "$out/logs" \
  --status-file "$out/launch_status_replay.json" >"$dir/roundtrip_launch.txt" 2>&1 \
  || { cat "$dir/roundtrip_launch.txt"; fail "the round trip failed"; }

# 4. Short runs, without and with the recorder, alternated; each run's folder holds its
# launcher status (wall, CPU of every process), its report and the recorder's statistics.
runs=()
for i in 1 2 3; do
  for variant in without with; do
    run="$dir/short_${variant}_$i"
    rm -rf "$run" && mkdir -p "$run"
    without=()
    [ "$variant" = without ] && without=(--without recorder)
    TRIPRTD_OUT="$run" TRIPRTD_STEP_LENGTH="${TRIPRTD_OVERHEAD_STEP_LENGTH:-4}" TRIPRTD_RECORDERS=0 \
      "$launch" deploy/system/loopback.yaml --overlay deploy/system/short_experiment.yaml "${without[@]}" \
      --bundle "$out/bundle" --config "${TRIPRTD_CONFIG:-deploy/config/offline.yaml}" --domain $((domain + 1)) --settle-ms 1000 --log-dir "$out/logs" \
      --status-file "$run/status.json" >"$run/launch.txt" 2>&1 || { cat "$run/launch.txt"; fail "short run $variant $i failed"; }
    echo "short run $i $variant: $(jq -c '{wall_s, children_cpu_s}' "$run/status.json")"
    runs+=(--overhead-run "$variant=$run")
  done
done

# 1, and the report.
"$replay" report --recording "$rec/experiment.mcap" --deployment-report "$out/report_dds/report.json" \
  --recorder-stats "$rec/experiment_recorder.json" --reference-reader "$check" \
  --roundtrip "$rec/replayed.mcap" --roundtrip-stats "$rec/replayed.mcap.json" "${runs[@]}" --out "$dir"
