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
# The system file's services with the fixture's recorder and driver (fixture_overlay.yaml), on
# a DDS domain no test holds (tests/support/dds_domain.sh).
source tests/support/dds_domain.sh
triprtd_allocate_domains 1
TRIPRTD_FIXTURE_DIR="$work" "$build/tools/launch/triprtd_launch" deploy/system/loopback.yaml \
  --overlay tools/replay/fixture_overlay.yaml --domain "$domain" \
  --bundle "$small/bundle" --config "$small/offline.yaml" --settle-ms 1500 --log-dir "$work/logs" >"$work/launch.txt" 2>&1 \
  || { cat "$work/launch.txt"; tail -n 5 "$work"/logs/*.log; exit 1; }
jq -e '.feasible_k_h == 1 and .trip_rtd_successes == .trials' "$work/report/report.json" >/dev/null \
  || { echo "make_fixtures: the round was not feasible or a trial failed"; jq -c ".k_h" "$work/report/report.json" | head -c 1500; cat "$work/logs/arbiter"*.log | tail -5; exit 1; }
cp "$work/replay_stumble.mcap" tests/fixtures/replay_stumble.mcap
"$build/tools/replay/triprtd_replay" info tests/fixtures/replay_stumble.mcap
ls -l tests/fixtures/replay_stumble.mcap
