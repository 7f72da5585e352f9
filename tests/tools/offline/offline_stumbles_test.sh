#!/usr/bin/env bash
# End-to-end check of the `stumbles`, `fits`, `targetsets` and `reach` stages on a small library (2 gaits,
# 10 final configurations, the 17×17 knee-plan grid, a 9×9 target-set grid over [-0.2, 1.2]²): each stage writes its
# file and report into the bundle with a checksum, reruns are skipped as up to date, and a
# truncated or corrupted input file is refused with a message naming it (exit 2).
# Then the in-process experiment runs on that bundle and writes its report, and refuses a
# missing or corrupted bundle with the file named.
# Usage: offline_stumbles_test.sh OFFLINE_BINARY EXPERIMENT_BINARY
source "$(dirname "$0")/../../support/cli_test_prelude.sh"
cd "$src"

"$bin" --help | grep -q "targetsets" || fail "--help does not list the targetsets stage"
sed -e 's/step_lengths: {min: 0.30, max: 0.55, count: 10}/step_lengths: {min: 0.30, max: 0.55, count: 2}/' \
    -e 's/^  grid: 29 /  grid: 9 /' deploy/config/offline.yaml >"$work/offline.yaml"
grep -q "count: 2" "$work/offline.yaml" && grep -q "grid: 9" "$work/offline.yaml" \
  && grep -q "^  grid: 9" "$work/offline.yaml" || fail "could not derive the small config"

# Stages before their inputs exist: a one-line error naming what is missing.
set +e; "$bin" fits --config "$work/offline.yaml" --bundle "$work/bundle" >"$work/err0" 2>&1; rc=$?; set -e
[ "$rc" -eq 2 ] || { cat "$work/err0"; fail "fits without a bundle: expected exit 2, got $rc"; }

run() { "$bin" "$@" --config "$work/offline.yaml" --bundle "$work/bundle" --no-plots; }
run gaits >"$work/log" 2>&1 || { cat "$work/log"; fail "gaits stage failed"; }

# Bad obstacle settings are refused naming the key: a negative height, a release before the
# onset, an unknown scenario, and (against the gaits) a face whose top is above the hip.
source "$src/tests/support/expect_refusal.sh"
bad() { sed "$1" "$work/offline.yaml" >"$work/bad.yaml"; }
bad 's/^        height_above_toe: 0.03/        height_above_toe: -0.01/'
expect_refusal "$bin" "height_above_toe" stumbles --config "$work/bad.yaml" --bundle "$work/bundle" --no-plots
bad '0,/^      release_phase: 0.65/s//      release_phase: 0.55/'
expect_refusal "$bin" "release_phase" stumbles --config "$work/bad.yaml" --bundle "$work/bundle" --no-plots
bad '0,/^      hold_torque_limit: 20.0$/{/^      hold_torque_limit: 20.0$/d}'  # a missing key (once escaped as YAML's InvalidNode)
expect_refusal "$bin" "hold_torque_limit: missing" stumbles --config "$work/bad.yaml" --bundle "$work/bundle" --no-plots
expect_refusal "$bin" "is not one of" stumbles --config "$work/offline.yaml" --bundle "$work/bundle" --scenario nowhere
bad 's/^        height_above_toe: 0.03/        height_above_toe: 0.9/'
expect_refusal "$bin" "above the hip" stumbles --config "$work/bad.yaml" --bundle "$work/bundle" --no-plots
run stumbles >"$work/log" 2>&1 || { cat "$work/log"; fail "stumbles stage failed (not every recovery succeeded?)"; }
cat "$work/log"
grep -q "20 of 20 recoveries succeed" "$work/log" || fail "not every recovery succeeded"
run fits >"$work/log" 2>&1 || { cat "$work/log"; fail "fits stage failed"; }
cat "$work/log"
run targetsets >"$work/log" 2>&1 || { cat "$work/log"; fail "targetsets stage failed"; }
cat "$work/log"
grep -q "0 failures inside X_T" "$work/log" || fail "failures left inside X_T"
run reach >"$work/log" 2>&1 || { cat "$work/log"; fail "reach stage failed"; }
cat "$work/log"
grep -q "sampled heel strikes, 0 outside" "$work/log" || fail "a sampled heel strike fell outside X_R"
for f in stumbles.json stumbles.md fits.json fits.md targetsets.json targetsets.md reach.json reach.md; do
  [ -s "$work/bundle/$f" ] || fail "missing $f"
  case $f in *.json) grep -q "$(sha256sum "$work/bundle/$f" | cut -d' ' -f1)" "$work/bundle/manifest.json" \
    || fail "manifest checksum does not match $f";; esac
done
run targetsets >"$work/log" 2>&1
grep -q "is up to date" "$work/log" || { cat "$work/log"; fail "second targetsets run was not skipped"; }

# The experiment, small: 1 sampled and 2 audit k_h per feasible K_h, no oracle, no Ipopt.
experiment="$2"
"$experiment" --help | grep -q -- "--in-process" || fail "experiment --help does not list --in-process"
"$experiment" --in-process --config "$work/offline.yaml" --bundle "$work/bundle" --out "$work/report" \
  --sampled 1 --audit 2 --oracle-grid 0 --no-ipopt --no-plots \
  --perturbed-onsets 2 --held-out-k-h 2 --adversarial-grid 3 --adversarial-refine 1 --adversarial-onsets 3 >"$work/log" 2>&1 || { cat "$work/log"; fail "experiment failed"; }
# The robustness study (default on): 2 perturbed onsets x 2 step lengths x 10 K_h; every
# held-out human at every feasible K_h (2 k_h each); one adversarial search per feasible K_h;
# unsound counted only among planned trials, and the in/outside X_T split within the unsound.
grep -q "## Robustness" "$work/report/report.md" || fail "report.md has no robustness section"
python3 - "$work/report/report.json" <<'PY' || fail "report.json's robustness counts do not add up"
import json, sys
j = json.load(open(sys.argv[1])); r = j["robustness"]; feasible = j["feasible_k_h"]
p = r["perturbed_onsets"]; s = p["summary"]
assert s["trials"] == len(p["trials"]) == 40, s
assert p["starts"] == 4 + p["walks_fell"], p
assert s["unsound"] <= s["planned"] <= s["trials"] - s["refused"], s
assert s["unsound_landed_in_target"] + s["unsound_landed_outside_target"] <= s["unsound"], s
assert all(t["landing"] is not None for t in p["trials"] if t["planned"] and t["cause"] == "recovered"), "a recovered plan without a heel strike"
assert all(t["onset_offset_rad"] <= r["settings"]["onset_region_angle_rad"] for t in p["trials"] if t["planned"]), "a plan outside the onset region"
assert all(not t["planned"] for t in p["trials"] if t["refused"]), "a refused onset was planned"
assert [h["variant"] for h in r["held_out_humans"]] == ["gains=0.8", "gains=1.2", "delay=0.02", "delay=0.04", "noise=0.0262"]
for h in r["held_out_humans"]:
    assert h["summary"]["trials"] == 2 * feasible, h["summary"]
assert len(r["adversarial"]["k_h"]) == feasible
# The k_h search: 3 grid points and the refinement's one, unless it lies beyond K_h's end (the
# worst at an end); then 3 onsets, each a nominal-knee stumble and, if planned, a trial.
at_end = lambda c: min(abs(c["worst_k_h"] - 0.1 * c["k_h_index"]), abs(c["worst_k_h"] - 0.1 * (c["k_h_index"] + 1))) < 1e-9
for c in r["adversarial"]["k_h"]:
    o = c["onsets"]; k_h_search = c["simulations"] - 3 - o["planned"]
    assert k_h_search == 4 or (k_h_search == 3 and at_end(c)), c
    assert o["refused"] + o["planned"] <= 3 and o["unsound"] <= o["planned"], c
PY
expect_refusal "$experiment" "--held-out: held-out human 'speed=2': unknown key 'speed'" --in-process --config "$work/offline.yaml" \
  --bundle "$work/bundle" --out "$work/r4" --held-out speed=2
grep -q "feasible K̄h |" "$work/report/report.md" || { cat "$work/log"; fail "report.md has no feasible count"; }
python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['k_h_subintervals'] == 20, j['k_h_subintervals']; assert j['trials'] == j['feasible_k_h']" "$work/report/report.json" \
  || fail "report.json does not hold the expected counts"
set +e; "$experiment" --in-process --config "$work/offline.yaml" --bundle "$work/nowhere" --out "$work/r2" >"$work/err" 2>&1; rc=$?; set -e
[ "$rc" -eq 2 ] && grep -q "manifest.json" "$work/err" || { cat "$work/err"; fail "missing bundle: expected exit 2 naming manifest.json"; }

# Editing a stumbles key reruns the stumbles stage but not the gaits stage (each stage hashes
# only the config sections it reads).
sed -i 's/^  convergence_tolerance: 0.02  # recovered/  convergence_tolerance: 0.021 # recovered/' "$work/offline.yaml"
grep -q "convergence_tolerance: 0.021" "$work/offline.yaml" || fail "could not edit the stumbles section"
run gaits >"$work/log" 2>&1
grep -q "is up to date" "$work/log" || { cat "$work/log"; fail "a stumbles edit re-solved the gaits"; }
run stumbles >"$work/log" 2>&1 || { cat "$work/log"; fail "stumbles rerun failed"; }
grep -q "is up to date" "$work/log" && { cat "$work/log"; fail "a stumbles edit did not rerun the stage"; }

# A truncated fits.json: targetsets refuses it and names the file.
head -c 1000 "$work/bundle/fits.json" >"$work/t" && cp "$work/t" "$work/bundle/fits.json"
set +e; run targetsets --force >"$work/err" 2>&1; rc=$?; set -e
[ "$rc" -eq 2 ] || { cat "$work/err"; fail "truncated fits.json: expected exit 2, got $rc"; }
grep -q "fits.json" "$work/err" || { cat "$work/err"; fail "the error does not name fits.json"; }
# A corrupted (same length, one byte changed) stumbles.json: fits refuses it.
python3 - "$work/bundle/stumbles.json" <<'PY'
import sys
p = sys.argv[1]; b = bytearray(open(p, 'rb').read()); i = b.index(b'"k"') + 5
b[i] = ord('7') if b[i] != ord('7') else ord('3'); open(p, 'wb').write(bytes(b))
PY
set +e; run fits --force >"$work/err" 2>&1; rc=$?; set -e
[ "$rc" -eq 2 ] || { cat "$work/err"; fail "corrupted stumbles.json: expected exit 2, got $rc"; }
grep -q "stumbles.json" "$work/err" || { cat "$work/err"; fail "the error does not name stumbles.json"; }
set +e; "$experiment" --in-process --config "$work/offline.yaml" --bundle "$work/bundle" --out "$work/r3" >"$work/err" 2>&1; rc=$?; set -e
[ "$rc" -eq 2 ] && grep -q "fits.json" "$work/err" || { cat "$work/err"; fail "truncated fits.json: expected exit 2 naming it"; }
echo "offline_stumbles_test: all checks passed"
