#!/usr/bin/env bash
# The record/replay part of the main job (DESIGN.md §6), into OUT/report_record/record.{md,json}:
#  1. the full experiment's recording (made by the recorder in deploy/system/loopback.yaml during
#     the DDS run): per topic, what the simulator wrote or took against what was recorded;
#  2. the recording opened by the reference MCAP reader (@mcap/core, tools/mcap_check);
#  3. round trip: the recording replayed as fast as possible and recorded again
#     (deploy/system/replay_roundtrip.yaml): identical payloads per topic; the re-recording's
#     rate is the recorder's throughput under the fastest publisher this machine has;
#  4. CPU overhead: a short DDS experiment (one step length) with and without the recorder,
#     alternated 3 times: wall and CPU time of all its processes, and the recorder's own CPU.
# Usage: tools/replay/record_replay_report.sh [OUT_DIR]   (default: $TRIPRTD_OUT or out)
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

# 1. Sent against recorded. Exact for what the simulator wrote; at least what it took (it stops
# reading a round's PlanResults after a grace period); and what the protocol implies: one
# HumanPrediction, PlanRequest and KneeCommand per StumbleEvent, one PlanResult per worker each.
"$replay" info --json "$rec/experiment.mcap" >"$dir/experiment_info.json"
r="$out/report_dds/report.json"
count_of() { jq "[.[0].channels[] | select(.topic == \"$1\") | .messages] | add // 0" "$2"; }
lost=0
sent_rows=""
row() {  # topic, how it was counted, expected, recorded, ok
  sent_rows+="| $1 | $2 | $3 | $4 | $5 |"$'\n'
  [ "$5" = yes ] || lost=$((lost + 1))
}
info="$dir/experiment_info.json"
for topic in $(jq -r ".deployment.messages.written_by_simulator | keys[]" "$r"); do
  sent=$(jq ".deployment.messages.written_by_simulator.$topic" "$r"); got=$(count_of "$topic" "$info")
  row "$topic" "written by the simulator" "$sent" "$got" "$([ "$sent" -eq "$got" ] && echo yes || echo NO)"
done
for topic in $(jq -r ".deployment.messages.taken_by_simulator | keys[]" "$r"); do
  took=$(jq ".deployment.messages.taken_by_simulator.$topic" "$r"); got=$(count_of "$topic" "$info")
  row "$topic" "taken by the simulator (at least)" "$took" "$got" "$([ "$got" -ge "$took" ] && echo yes || echo NO)"
done
events=$(count_of StumbleEvent "$info")
for topic in HumanPrediction PlanRequest KneeCommand; do
  got=$(count_of "$topic" "$info")
  row "$topic" "one per StumbleEvent" "$events" "$got" "$([ "$got" -eq "$events" ] && echo yes || echo NO)"
done
requests=$(count_of PlanRequest "$info")
got=$(count_of PlanResult "$info")
row PlanResult "10 workers × PlanRequest" "$((10 * requests))" "$got" "$([ "$got" -eq $((10 * requests)) ] && echo yes || echo NO)"
echo "sent against recorded: $lost checks fail"

# 2. The reference reader.
if command -v node >/dev/null && [ -d tools/mcap_check/node_modules ]; then
  node tools/mcap_check/mcap_check.mjs "$rec/experiment.mcap" >"$dir/mcap_check.json" && check="accepted" || check="REFUSED"
else
  check="not run (node or tools/mcap_check/node_modules missing)"
fi
echo "reference MCAP reader (@mcap/core): $check"

# 3. Round trip.
TRIPRTD_REPLAY_IN="$rec/experiment.mcap" TRIPRTD_REPLAY_OUT="$rec/replayed.mcap" \
  "$launch" deploy/system/replay_roundtrip.yaml --domain 19 --settle-ms 1500 --log-dir "$out/logs" \
  --status-file "$out/launch_status_replay.json" >"$dir/roundtrip_launch.txt" 2>&1 \
  || { cat "$dir/roundtrip_launch.txt"; fail "the round trip failed"; }
"$replay" compare "$rec/experiment.mcap" "$rec/replayed.mcap" --topics '(?!Health).*' >"$dir/roundtrip_compare.txt" \
  && roundtrip="identical payloads on every topic" || roundtrip="DIFFERENT (see roundtrip_compare.txt)"
cat "$dir/roundtrip_compare.txt"
stats="$rec/replayed.mcap.json"
# Over the replayed topics only (the recorder's own Health spans its whole life).
throughput=$(jq '[.topics | to_entries[] | select(.key != "Health") | .value] as $t
  | ((($t | map(.last_ns) | max) - ($t | map(.first_ns) | min)) / 1e9) as $s
  | {messages: ($t | map(.messages) | add), payload_bytes: ($t | map(.bytes) | add), seconds: $s}
  | . + {msgs_per_s: (.messages / $s), mb_per_s: (.payload_bytes / $s / 1e6)}' "$stats" | jq --argjson cpu "$(jq .cpu_s "$stats")" '. + {cpu_s: $cpu}')
echo "recorder throughput: $(jq -c . <<<"$throughput")"

# 4. CPU overhead on a short experiment, with and without the recorder, alternated.
short_args='[--workers, "10", --out, "'"$dir"'/short_report", --only-step-lengths, "4", --sampled, "1", --audit, "2", --oracle-grid, "0"]'
sed '/^driver:/,$d' deploy/system/loopback.yaml >"$dir/with.yaml"
printf 'driver:\n  name: simulator\n  binary: triprtd_simulator\n  args: %s\n' "$short_args" >>"$dir/with.yaml"
# Without: the same file less the recorder's entry (up to the next entry or the driver).
awk '/^  - name: recorder/{skip=1; next} skip && /^(  - name:|driver:)/{skip=0} !skip' "$dir/with.yaml" >"$dir/without.yaml"
grep -q "binary: triprtd_recorder" "$dir/without.yaml" && fail "could not remove the recorder from the system file"
# CPU of this shell's finished children (the launcher reaps every process it starts): `times`
# must run in this shell, not in a $(…) subshell.
cpu_now() {
  times >"$dir/times.txt"
  tail -n 1 "$dir/times.txt" | awk '{ split($1, u, /[ms]/); split($2, s, /[ms]/); print u[1] * 60 + u[2] + s[1] * 60 + s[2] }'
}
runs="[]"
for i in 1 2 3; do
  for variant in without with; do
    cpu_now >"$dir/c0"; c0=$(cat "$dir/c0"); t0=$(date +%s.%N)
    TRIPRTD_OUT="$dir/short_$variant" "$launch" "$dir/$variant.yaml" --bundle "$out/bundle" --domain 21 \
      --settle-ms 1000 --log-dir "$out/logs" >"$dir/short_$variant.txt" 2>&1 || fail "short run $variant failed"
    t1=$(date +%s.%N); cpu_now >"$dir/c1"; c1=$(cat "$dir/c1")
    rcpu=0
    [ "$variant" = with ] && rcpu=$(jq .cpu_s "$dir/short_with/recordings/experiment_recorder.json")
    tick=$(jq .deployment.tick_round_trip.median_us "$dir/short_report/report.json")
    runs=$(jq -c --arg v "$variant" --argjson w "$(jq -n "$t1 - $t0")" --argjson c "$(jq -n "$c1 - $c0")" \
      --argjson r "$rcpu" --argjson k "$tick" '. + [{variant: $v, wall_s: $w, cpu_s: $c, recorder_cpu_s: $r, tick_median_us: $k}]' <<<"$runs")
    echo "short run $i $variant: $(jq -c '.[-1]' <<<"$runs")"
  done
done
summary=$(jq -c 'def med: sort | .[length / 2 | floor];
  {without_wall_s: ([.[] | select(.variant == "without") | .wall_s] | med),
   with_wall_s: ([.[] | select(.variant == "with") | .wall_s] | med),
   without_cpu_s: ([.[] | select(.variant == "without") | .cpu_s] | med),
   with_cpu_s: ([.[] | select(.variant == "with") | .cpu_s] | med),
   recorder_cpu_s: ([.[] | select(.variant == "with") | .recorder_cpu_s] | med),
   without_tick_us: ([.[] | select(.variant == "without") | .tick_median_us] | med),
   with_tick_us: ([.[] | select(.variant == "with") | .tick_median_us] | med)}' <<<"$runs")
exp_info="$dir/experiment_info.json"
jq -n --argjson info "$(cat "$exp_info")" --argjson throughput "$throughput" --argjson overhead "$summary" \
  --argjson runs "$runs" --arg check "$check" --arg roundtrip "$roundtrip" --argjson lost "$lost" \
  '{recording: {messages: $info[0].messages, duration_s: $info[0].duration_s, chunks: $info[0].chunks},
    topics_with_sent_not_recorded: $lost, reference_reader: $check, roundtrip: $roundtrip,
    throughput: $throughput, overhead: $overhead, overhead_runs: $runs}' >"$dir/record.json"

size=$(stat -c %s "$rec/experiment.mcap")
{
  echo "## Record and replay"
  echo
  echo "The full experiment through the deployment, recorded by \`triprtd_recorder\` (every topic, zstd chunks):"
  echo "$(jq '.[0].messages' "$exp_info") messages in $(jq '.[0].chunks' "$exp_info") chunks over"\
       "$(jq '.[0].duration_s | . * 10 | round / 10' "$exp_info") s, $((size / 1000000)) MB ($rec/experiment.mcap)."
  echo
  echo "| topic | expected count | expected | recorded | holds |"
  echo "|---|---|---|---|---|"
  printf '%s' "$sent_rows"
  echo
  jq -r '"- The recorder during that run: \(.cpu_s * 10 | round / 10) s CPU in \(.wall_s | round) s (\(.cpu_s / .wall_s * 100 | round) % of one core), \(.recorded) of \(.received) received samples recorded."' "$rec/experiment_recorder.json"
  echo "- Reference MCAP reader (@mcap/core 2.2.2, indexed and streamed, CRCs checked): **$check**."
  echo "- Round trip (replayed as fast as possible, recorded again): **$roundtrip**."
  jq -r '"- Recorder throughput during the round trip: \(.messages) messages in \(.seconds * 100 | round / 100) s = **\(.msgs_per_s | round) messages/s, \(.mb_per_s * 100 | round / 100) MB/s** of payload (recorder CPU \(.cpu_s * 10 | round / 10) s)."' <<<"$throughput"
  jq -r '"- CPU overhead on a short experiment (step length 4, 10 K̄h, 1 + 2 trials each; median of 3 alternated runs): wall \(.without_wall_s * 10 | round / 10) s without, \(.with_wall_s * 10 | round / 10) s with the recorder (×\(.with_wall_s / .without_wall_s * 100 | round / 100)); CPU of all processes \(.without_cpu_s * 10 | round / 10) s → \(.with_cpu_s * 10 | round / 10) s (×\(.with_cpu_s / .without_cpu_s * 100 | round / 100)); the recorder itself \(.recorder_cpu_s * 100 | round / 100) s; lockstep tick median \(.without_tick_us | round) → \(.with_tick_us | round) µs."' <<<"$summary"
} >"$dir/record.md"
cat "$dir/record.md"
[ "$lost" -eq 0 ] || fail "samples sent but not recorded"
[ "$roundtrip" = "identical payloads on every topic" ] || fail "round trip differs"
