#!/usr/bin/env bash
# Regenerates tests/fixtures/replay_stumble.mcap: one planning round and its three lockstep
# trials, recorded from the deployment (10 workers, arbiter, prediction, tracker, the simulator
# as driver) on the system tests' small bundle, every topic but Health (heartbeats differ from
# run to run). The replay tests (tests/system/replay_test.sh) replay it into fresh services and
# compare with what it recorded; they check the bundle id in its metadata first.
# Usage: tools/replay/make_fixtures.sh [BUILD_DIR]   (default: build)
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "${1:-$src/build}" && pwd)"
cd "$src"
small="$build/tests/system/small_bundle"
[ -s "$small/bundle/manifest.json" ] || bash tests/system/small_bundle.sh "$build/tools/offline/triprtd_offline" "$small"
work="$(mktemp -d)"
mkdir -p "$work/logs"
trap 'rm -rf "$work"' EXIT
# Step length 1, K_h index 5 (feasible on the small bundle): 1 sampled and 2 audit trials.
# The system file's services, its recorder replaced by one that leaves Health out.
sed '/^driver:/,$d' deploy/system/loopback.yaml |
  awk '/^  - name: recorder/{skip=1; next} skip && /^(  - name:|driver:)/{skip=0} !skip' >"$work/system.yaml"
cat >>"$work/system.yaml" <<YAML
  - name: recorder
    binary: triprtd_recorder
    args: [--out, "$work/replay_stumble.mcap", --overwrite, --topics, "(?!Health).*", --stats-file, "$work/recorder.json",
           --await-writers, "StumbleEvent,SensorState,TrialOutcome,HumanPrediction,PlanRequest,PlanResult*10,KneeCommand,KneeTorque"]
driver:
  name: simulator
  binary: triprtd_simulator
  args: [--workers, "10", --recorders, "1", --out, "$work/report", --only-step-lengths, "1", --only-k-h, "5", --sampled, "1",
         --audit, "2", --oracle-grid, "0"]
YAML
"$build/tools/launch/triprtd_launch" "$work/system.yaml" --domain $((150 + $$ % 50))  \
  --bundle "$small/bundle" --config "$small/offline.yaml" --settle-ms 1500 --log-dir "$work/logs" >"$work/launch.txt" 2>&1 \
  || { cat "$work/launch.txt"; tail -n 5 "$work"/logs/*.log; exit 1; }
jq -e '.feasible_k_h == 1 and .trip_rtd_successes == .trials' "$work/report/report.json" >/dev/null \
  || { echo "make_fixtures: the round was not feasible or a trial failed"; jq -c ".k_h" "$work/report/report.json" | head -c 1500; cat "$work/logs/arbiter"*.log | tail -5; exit 1; }
cp "$work/replay_stumble.mcap" tests/fixtures/replay_stumble.mcap
"$build/tools/replay/triprtd_replay" info tests/fixtures/replay_stumble.mcap
ls -l tests/fixtures/replay_stumble.mcap
