#!/usr/bin/env bash
# End-to-end checks of triprtd_simulate: --help, a short walk with every output file and
# picture, and one-line errors (exit 2) for bad configs. Usage: simulate_cli_test.sh BINARY
source "$(dirname "$0")/../../support/cli_test_prelude.sh"

"$bin" --help | grep -q -- "--config" || fail "--help does not list --config"

# A short walk: 3 steps, all outputs written, pictures are real PNG/GIF/SVG files.
"$bin" --config "$src/deploy/config/simulate_demo.yaml" --out "$work/out" --steps 3 >"$work/log" 2>&1 \
  || { cat "$work/log"; fail "demo run failed"; }
grep -q "3 step(s) completed, status completed_steps" "$work/log" || { cat "$work/log"; fail "demo did not complete 3 steps"; }
for f in trajectory.csv steps.csv summary.json stick_figure.png stick_figure.svg stick_figure.gif joint_angles.png; do
  [ -s "$work/out/$f" ] || fail "missing or empty output $f"
done
head -c 8 "$work/out/stick_figure.png" | od -An -c | grep -q "P   N   G" || fail "stick_figure.png is not a PNG"
head -c 6 "$work/out/stick_figure.gif" | grep -q "GIF8" || fail "stick_figure.gif is not a GIF"
[ "$(wc -l <"$work/out/steps.csv")" -eq 4 ] || fail "steps.csv should have a header and 3 rows"
grep -q '"status": "completed_steps"' "$work/out/summary.json" || fail "summary.json lacks the status"

# Bad input: one clear line naming file and key, exit status 2.
expect_error() {  # expect_error PATTERN ARGS...
  local pattern="$1"; shift
  set +e; "$bin" "$@" --out "$work/bad" --no-plots >"$work/err" 2>&1; local rc=$?; set -e
  [ "$rc" -eq 2 ] || { cat "$work/err"; fail "expected exit 2 for $*, got $rc"; }
  grep -q -- "$pattern" "$work/err" || { cat "$work/err"; fail "expected '$pattern' for $*"; }
}
expect_error "simulate_typo.yaml:4: controller.kpp: unknown key" --config "$src/tests/fixtures/simulate_typo.yaml"
expect_error "unknown parameter set" --config "$src/deploy/config/simulate_demo.yaml" --param-set robot
expect_error "config file not found" --config "$work/none.yaml"
expect_error "steps" --config "$src/deploy/config/simulate_demo.yaml" --steps 0
sed "s#params_file: deploy/config/biped_params.yaml#params_file: $src/tests/fixtures/biped_params_negative_mass.yaml#" \
  "$src/deploy/config/simulate_demo.yaml" >"$work/neg.yaml"
expect_error "biped_params_negative_mass.yaml:5: parameter_sets.rabbit.femur.mass: must be > 0, got -6.8" --config "$work/neg.yaml"
echo "simulate_cli_test: all checks passed"
