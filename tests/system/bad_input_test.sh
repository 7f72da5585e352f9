#!/usr/bin/env bash
# Bad input for every service (issue 9).
#  1. At start: a malformed XML profiles file, an XML file that is not Fast DDS's, a malformed
#     offline config, and a bundle with a changed, truncated, missing or unparsable file → every
#     binary refuses with exit 2 and one line on stderr that names the file.
#  2. Running: each of planner_worker, arbiter, knee_tracker, human_prediction and recorder is
#     started as its own process and fed, on every topic it reads, NaN/inf/out-of-range
#     fields, enum values outside the IDL's, unknown request ids and malformed CDR
#     (triprtd_bad_input checks the answers: an error naming the field, a fallback, the
#     nominal knee, a Health error); it must still serve a good message, still be running,
#     stop on SIGTERM with exit 0 and its summary, and never print a crash.
#  3. The knee tracker's safety envelope, one limit at a time (tight --q-min/--q-max,
#     --rate-max, --torque-max): a plannable recovery command is refused naming the angle or
#     rate limit, or its torque is clamped to the limit and flagged; each with a Health error.
#     Bad limits (and an unknown --safety item) are refused at start by the tracker and the
#     planner workers alike, naming them.
# Usage: bad_input_test.sh BUILD_DIR BUNDLE_DIR
source "$(dirname "$0")/../support/cli_test_prelude.sh"
build="$1"
bundle_dir="$2"
cd "$src"
[ -s "$bundle_dir/bundle/manifest.json" ] || fail "no small bundle in $bundle_dir (the system.bundle test makes it)"
config="$bundle_dir/offline.yaml"
source "$src/tests/support/dds_domain.sh"
triprtd_allocate_domains 10  # one per target below (run_target moves on to the next)
worker="$build/services/planner_worker/triprtd_planner_worker"
arbiter="$build/services/arbiter/triprtd_arbiter"
prediction="$build/services/human_prediction/triprtd_human_prediction"
tracker="$build/services/knee_tracker/triprtd_knee_tracker"
recorder="$build/services/recorder/triprtd_recorder"
simulator="$build/tools/experiment/triprtd_simulator"
bench="$build/tools/bench/triprtd_latency_bench"
injector="$build/tests/system/triprtd_bad_input"
replay="$build/tools/replay/triprtd_replay"

source "$(dirname "$0")/../support/expect_refusal.sh"

# ---- 1. at start ----
printf '<?xml version="1.0"?>\n<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles><participant profile_name="x"><rtps>\n' >"$work/cut.xml"
printf '<html><body/></html>\n' >"$work/html.xml"
printf 'biped: [1, 2\n  gaits: }\n' >"$work/broken.yaml"
# What each binary needs besides the file under test (the bundle loaders read the bundle first).
b_args="--bundle $bundle_dir/bundle --config $config"
declare -A extra=([planner_worker]="--worker-id 0 $b_args" [knee_tracker]="$b_args" [simulator]="$b_args"
                  [latency_bench]="$b_args" [recorder]="--out $work/r.mcap")
for b in "$worker" "$arbiter" "$prediction" "$tracker" "$recorder" "$simulator" "$bench"; do
  name=$(basename "$b"); name=${name#triprtd_}
  # shellcheck disable=SC2086
  for xml in cut html; do expect_refusal "$b" "$work/$xml.xml: Fast DDS rejected" ${extra[$name]:-} --profiles "$work/$xml.xml" --domain "$domain"; done
done
corrupt() {  # <name> <how>: a copy of the bundle with one file spoiled
  rm -rf "$work/b_$1"
  cp -r "$bundle_dir/bundle" "$work/b_$1"
  case "$2" in
    append) printf ' ' >>"$work/b_$1/fits.json" ;;
    truncate) truncate -s 100 "$work/b_$1/targetsets.json" ;;
    remove) rm "$work/b_$1/reach.json" ;;
    manifest) echo '{"files": ' >"$work/b_$1/manifest.json" ;;
  esac
}
corrupt changed append
corrupt cut truncate
corrupt missing remove
corrupt manifest manifest
declare -A own=([planner_worker]="--worker-id 0")
for b in "$worker" "$tracker" "$simulator" "$bench"; do
  name=$(basename "$b"); name=${name#triprtd_}
  extra[$name]=${own[$name]:-}
  # shellcheck disable=SC2086
  {
    expect_refusal "$b" "fits.json: checksum mismatch" ${extra[$name]:-} --bundle "$work/b_changed" --config "$config" --domain "$domain"
    expect_refusal "$b" "targetsets.json: checksum mismatch" ${extra[$name]:-} --bundle "$work/b_cut" --config "$config" --domain "$domain"
    expect_refusal "$b" "reach.json: cannot open" ${extra[$name]:-} --bundle "$work/b_missing" --config "$config" --domain "$domain"
    expect_refusal "$b" "manifest.json: malformed manifest" ${extra[$name]:-} --bundle "$work/b_manifest" --config "$config" --domain "$domain"
    expect_refusal "$b" "$work/broken.yaml:2: not valid YAML" ${extra[$name]:-} --bundle "$bundle_dir/bundle" --config "$work/broken.yaml" --domain "$domain"
  }
done

# ---- 2. running ----
injector_args=()  # extra flags for the injector's next run
# The service under test, killed on any exit (a failed check must not leave it running).
target_pid=
trap '[ -n "$target_pid" ] && kill -9 "$target_pid" 2>/dev/null; rm -rf "$work"' EXIT
run_target() {  # <target> <ready line pattern> <summary line pattern> <binary> <args...>
  local target="$1" ready="$2" summary="$3" bin="$4"
  shift 4
  local log="$work/$target.log"
  "$bin" --domain "$domain" --instance "$target" "$@" >"$log" 2>&1 &
  local pid=$!
  target_pid=$pid
  for _ in $(seq 100); do grep -q "$ready" "$log" && break; sleep 0.1; done
  grep -q "$ready" "$log" || { kill -9 "$pid"; fail "$target did not get ready: $(cat "$log")"; }
  local rc=0
  # In the scratch folder (deploy/ linked in: the config's paths are relative to the source
  # root), with core dumps on: an injector that crashes (seen once in 340 runs, at teardown
  # after its checks had passed) leaves its core there, not in the source tree, for the
  # backtrace below.
  [ -e "$work/deploy" ] || ln -s "$src/deploy" "$work/deploy"
  (cd "$work" && ulimit -c unlimited && exec "$injector" --target "$target" --domain "$domain" \
    --bundle "$bundle_dir/bundle" --config "$config" "${injector_args[@]}") >"$work/inject_$target.txt" 2>&1 || rc=$?
  cat "$work/inject_$target.txt"
  kill -0 "$pid" 2>/dev/null || { cat "$log"; fail "$target died under bad input"; }
  if [[ $rc -gt 128 ]]; then
    echo "the injector itself died by signal $((rc - 128)) (its last line above says how far it got)"
    core=$(ls "$work"/core* 2>/dev/null | head -n 1 || true)
    if [ -n "$core" ] && command -v gdb >/dev/null; then
      gdb -batch -ex "thread apply all bt 25" "$injector" "$core" 2>/dev/null | grep -E "^(#|Thread)" | head -n 150
    else
      echo "no core to read (core_pattern: $(cat /proc/sys/kernel/core_pattern 2>/dev/null))"
    fi
  fi
  [[ $rc -eq 0 ]] || { tail -n 60 "$log"; fail "$target: the injector's checks failed (exit $rc)"; }
  kill -TERM "$pid"
  rc=0
  wait "$pid" || rc=$?
  target_pid=
  [[ $rc -eq 0 ]] || { cat "$log"; fail "$target exited $rc after SIGTERM"; }
  grep -q "$summary" "$log" || fail "$target wrote no shutdown summary: $(tail -n 5 "$log")"
  if grep -qiE "terminate called|segmentation|core dumped|AddressSanitizer|runtime error" "$log"; then
    cat "$log"
    fail "$target printed a crash"
  fi
  echo "[ summary ] $(grep "$summary" "$log" | tail -n 1)"
  domain=$((domain + 1))
}
run_target planner_worker serving stopping "$worker" --worker-id 0 --subintervals 10 --bundle "$bundle_dir/bundle" --config "$config"
run_target arbiter serving stopping "$arbiter" --workers 1 --deadline-ms 300 --startup-wait-ms 0
run_target knee_tracker "step lengths" "commands (" "$tracker" --bundle "$bundle_dir/bundle" --config "$config"
# The safety envelope, one limit at a time, each far inside what the planner commands.
injector_args=(--envelope angle)
run_target knee_tracker "step lengths" "commands (" "$tracker" --bundle "$bundle_dir/bundle" --config "$config" --q-min -0.01 --q-max 0.01
injector_args=(--envelope rate)
run_target knee_tracker "step lengths" "commands (" "$tracker" --bundle "$bundle_dir/bundle" --config "$config" --rate-max 0.01
injector_args=(--envelope torque --torque-max 0.5)
run_target knee_tracker "step lengths" "commands (" "$tracker" --bundle "$bundle_dir/bundle" --config "$config" --torque-max 0.5
injector_args=()
expect_refusal "$tracker" "safety envelope: KneeEnvelope: need q_min < q_max" --q-min 0.5 --q-max 0.1 --bundle "$bundle_dir/bundle" --config "$config"
expect_refusal "$tracker" "safety envelope: KneeEnvelope.torque_max must be > 0" --torque-max -1 --bundle "$bundle_dir/bundle" --config "$config"
# The workers certify plans inside the same envelope (the same flags): bad limits and an unknown
# --safety item are refused at start naming them.
expect_refusal "$worker" "knee envelope: KneeEnvelope: need q_min < q_max" --worker-id 0 --q-min 0.5 --q-max 0.1 --bundle "$bundle_dir/bundle" --config "$config"
expect_refusal "$worker" "knee envelope: KneeEnvelope.rate_max must be finite and > 0" --worker-id 0 --rate-max -1 --bundle "$bundle_dir/bundle" --config "$config"
expect_refusal "$worker" "knee envelope: KneeEnvelope.q_max must be finite" --worker-id 0 --q-max inf --bundle "$bundle_dir/bundle" --config "$config"
expect_refusal "$worker" "'bogus' is not one of auto, none, knee, ground, obstacle" --worker-id 0 --safety knee,bogus --bundle "$bundle_dir/bundle" --config "$config"
run_target human_prediction "predictor" stopping "$prediction"
run_target recorder serving stopping "$recorder" --out "$work/garbage.mcap" --stats-file "$work/garbage.json"
# The recorder kept what came, as it came, in a complete file.
"$replay" info --check "$work/garbage.mcap" >"$work/info.txt" 2>&1 || fail "recording after garbage: $(cat "$work/info.txt")"
jq -e '.recorded > 0 and .recorded == .received' "$work/garbage.json" >/dev/null || fail "recorder stats: $(cat "$work/garbage.json")"
echo "PASS: bad input"
