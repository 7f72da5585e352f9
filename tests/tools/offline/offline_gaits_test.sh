#!/usr/bin/env bash
# End-to-end check of `triprtd_offline gaits` on a 3-gait library: every gait passes, the
# bundle has a manifest with checksums, a second run is skipped as up to date, a tampered
# gaits.json is rebuilt, and bad configs give one-line errors (exit 2).
# Usage: offline_gaits_test.sh BINARY
source "$(dirname "$0")/../../support/cli_test_prelude.sh"
cd "$src"

"$bin" --help | grep -q "gaits" || fail "--help does not list the gaits stage"
sed 's/step_lengths: {min: 0.30, max: 0.55, count: 10}/step_lengths: {min: 0.36, max: 0.44, count: 3}/' \
  deploy/config/offline.yaml >"$work/offline.yaml"
grep -q "count: 3" "$work/offline.yaml" || fail "could not derive the 3-gait config"

"$bin" gaits --config "$work/offline.yaml" --bundle "$work/bundle" --no-plots >"$work/log" 2>&1 \
  || { cat "$work/log"; fail "gaits stage failed"; }
cat "$work/log"
grep -q "3 of 3 gaits pass every check" "$work/log" || fail "not every gait passed"
for f in gaits.json gaits.md manifest.json; do [ -s "$work/bundle/$f" ] || fail "missing $f"; done
grep -q '"sha256"' "$work/bundle/manifest.json" || fail "manifest has no checksum"
sum=$(sha256sum "$work/bundle/gaits.json" | cut -d' ' -f1)
grep -q "$sum" "$work/bundle/manifest.json" || fail "manifest checksum does not match gaits.json"

"$bin" gaits --config "$work/offline.yaml" --bundle "$work/bundle" --no-plots >"$work/log2" 2>&1
grep -q "is up to date" "$work/log2" || { cat "$work/log2"; fail "second run was not skipped"; }

echo " " >>"$work/bundle/gaits.json"   # tamper: the checksum no longer matches
"$bin" gaits --config "$work/offline.yaml" --bundle "$work/bundle" --no-plots >"$work/log3" 2>&1
grep -q "3 of 3 gaits pass" "$work/log3" || { cat "$work/log3"; fail "tampered bundle was not rebuilt"; }

sed 's/torque_limit: 100.0/torque_limt: 100.0/' "$work/offline.yaml" >"$work/typo.yaml"
set +e; "$bin" gaits --config "$work/typo.yaml" --bundle "$work/b2" >"$work/err" 2>&1; rc=$?; set -e
[ "$rc" -eq 2 ] || { cat "$work/err"; fail "typo config: expected exit 2, got $rc"; }
grep -q "gaits.torque_limt: unknown key" "$work/err" || { cat "$work/err"; fail "typo not named"; }
echo "offline_gaits_test: all checks passed"
