#!/usr/bin/env bash
# Builds a small artifact bundle for the system tests: 2 step lengths, the full 17×17 knee-plan
# grid (a 9×9 one misses 3 of the 20 obstacle-trip recoveries) and a 9×9 target-set grid, into
# OUT_DIR/bundle with its config in OUT_DIR/offline.yaml. Stages already up to date are skipped.
# Usage: small_bundle.sh OFFLINE_BINARY OUT_DIR
set -euo pipefail
bin="$1"
out="$2"
src="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$src"
mkdir -p "$out"
# The project's config with two values replaced, by key (tools/config: a key that is not there
# is refused, so the derivation cannot silently stop applying).
"$(dirname "$bin")/../config/triprtd_config" derive deploy/config/offline.yaml \
  --set gaits.step_lengths.count=2 --set targetsets.grid=9 --out "$out/offline.yaml" \
  || { echo "FAIL: could not derive the small config"; exit 1; }
for stage in gaits stumbles fits targetsets reach; do
  "$bin" "$stage" --config "$out/offline.yaml" --bundle "$out/bundle" --no-plots >"$out/$stage.log" 2>&1 \
    || { cat "$out/$stage.log"; echo "FAIL: stage $stage"; exit 1; }
done
echo "small bundle in $out/bundle"
