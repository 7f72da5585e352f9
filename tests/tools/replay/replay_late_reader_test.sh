#!/usr/bin/env bash
# `triprtd_replay play --wait-for-readers 1` with a reader that joins late on one of the played
# topics (the committed fixture's SensorState and KneeTorque; readers: two recorders). The
# replay must hold back every topic's first message until the late reader has matched (and the
# settle time after it), then deliver every message to both: the early recorder's first
# KneeTorque is later than the late recorder's start, and each recorder holds all 1176 samples
# of its topic. Usage: replay_late_reader_test.sh <triprtd_replay> <triprtd_recorder>
source "$(dirname "$0")/../../support/cli_test_prelude.sh"
recorder="$2"
fixture="$src/tests/fixtures/replay_stumble.mcap"
source "$src/tests/support/dds_domain.sh"
triprtd_allocate_domains 1
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -9 "$pid" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

record() {  # <name> <topic>: a recorder of one topic in the background
  "$recorder" --domain "$domain" --topics "$2" --out "$work/$1.mcap" --stats-file "$work/$1.json" \
    --bundle "$work/no_bundle" --instance "recorder_$1" >"$work/$1.log" 2>&1 &
  pids+=($!)
}
count() {  # <name> <topic>: messages the recorder recorded on the topic
  python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["counts"].get(sys.argv[2], 0))' \
    "$work/$1.json" "$2"
}
first_ns() {  # <name> <topic>
  python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["topics"][sys.argv[2]]["first_ns"])' \
    "$work/$1.json" "$2"
}

record early KneeTorque
"$bin" play "$fixture" --domain "$domain" --fast --topics 'SensorState|KneeTorque' \
  --wait-for-readers 1 --wait-timeout 60 >"$work/play.out" 2>"$work/play.err" &
play=$!
pids+=("$play")
sleep 3
kill -0 "$play" 2>/dev/null || fail "play exited before SensorState had a reader: $(cat "$work/play.err")"
grep -q "messages on" "$work/play.err" && fail "play started before SensorState had a reader: $(cat "$work/play.err")"
late_start_ns=$(date +%s%N)
record late SensorState

for _ in $(seq 600); do
  kill -0 "$play" 2>/dev/null || break
  sleep 0.1
done
kill -0 "$play" 2>/dev/null && fail "play still running 60 s after the late reader joined: $(cat "$work/play.err")"
rc=0
wait "$play" || rc=$?
[[ $rc -eq 0 ]] || fail "play exited $rc: $(cat "$work/play.err")"
grep -q "every topic has 1 matched reader" "$work/play.err" || fail "play: $(cat "$work/play.err")"
grep -q "published 2352 messages" "$work/play.err" || fail "play: $(cat "$work/play.err")"

# The recorders drain and write their stats at SIGINT.
kill -INT "${pids[0]}" "${pids[2]}"
for pid in "${pids[0]}" "${pids[2]}"; do
  wait "$pid" || fail "a recorder exited $?: $(cat "$work/early.log" "$work/late.log")"
done
pids=()
early=$(count early KneeTorque) late=$(count late SensorState)
[[ $early -eq 1176 ]] || fail "the early reader recorded $early of 1176 KneeTorque samples"
[[ $late -eq 1176 ]] || fail "the late reader recorded $late of 1176 SensorState samples"
early_first=$(first_ns early KneeTorque)
((early_first > late_start_ns)) \
  || fail "the first KneeTorque ($early_first ns) came before the late reader started ($late_start_ns ns)"
echo "replay_late_reader_test: OK (the first message $(((early_first - late_start_ns) / 1000000)) ms after the late reader started; 1176 + 1176 samples delivered)"
