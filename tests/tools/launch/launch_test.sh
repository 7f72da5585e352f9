#!/usr/bin/env bash
# triprtd_launch with stand-in processes (bash one-liners; netns_ping for /dev/shm).
# Usage: launch_test.sh <triprtd_launch> <netns_ping> <case> <ready_standin>; one ctest entry
# per case (ready_standin: says READY=1 over sd_notify, then waits for SIGTERM).
source "$(dirname "$0")/../../support/cli_test_prelude.sh"
ping_bin="$2"
case_name="$3"
ready_bin="${4:-}"
source "$src/tests/support/dds_domain.sh"
triprtd_allocate_domains 1  # parallel cases do not discover each other's participants
touch "$work/offline.yaml"

# A system file with the common keys and the given services/driver YAML appended.
system() {
  local file="$work/$1.yaml"
  { echo "domain: $domain"
    echo "profiles: $src/deploy/dds/profiles.xml"
    echo "bundle: $work"
    echo "config: $work/offline.yaml"
    cat; } > "$file"
  echo "$file"
}
SLEEPER='{name: sleeper, binary: bash, count: 2, args: [-c, "exec sleep 300"]}'
TRAPPER="{name: trapper, binary: bash, args: [-c, \"trap 'echo TERM >> $work/trapper.txt; exit 0' TERM; while true; do sleep 0.05; done\"]}"
STUBBORN='{name: stubborn, binary: bash, args: [-c, "trap \"\" TERM; while true; do sleep 0.05; done"]}'
CRASHER='{name: crasher, binary: bash, args: [-c, "sleep 0.3; exit 3"]}'

alive() { [[ -e /proc/$1 ]] && ! grep -q '^State:.*Z' "/proc/$1/status" 2>/dev/null; }
pids() { jq -r '.processes[] | select(.pid > 0) | .pid' "$1"; }
# Every process the launcher started is gone (by pid, from its status file), within $2 s.
all_gone() {
  local deadline=$((SECONDS + ${2:-2})) pid
  for pid in $(pids "$1"); do
    while alive "$pid"; do (( SECONDS < deadline )) || fail "pid $pid still running"; sleep 0.05; done
  done
}
# Waits until the status file says phase $2 (launcher running in the background).
wait_phase() {
  local deadline=$((SECONDS + 10))
  until [[ -s $1 ]] && [[ $(jq -r .phase "$1" 2>/dev/null) == "$2" ]]; do
    (( SECONDS < deadline )) || fail "status never reached phase $2"
    sleep 0.05
  done
}
# Runs the launcher; sets rc, leaves stdout/stderr in $work/out.txt, $work/err.txt.
launch() { rc=0; "$bin" "$@" > "$work/out.txt" 2> "$work/err.txt" || rc=$?; }
expect_refused() {  # <file> <text the one-line error must contain>
  launch "$1"
  [[ $rc == 2 ]] || fail "$(basename "$1"): exit $rc, expected 2: $(cat "$work/err.txt")"
  [[ $(wc -l < "$work/err.txt") == 1 ]] || fail "not one line: $(cat "$work/err.txt")"
  grep -qF -- "$1:" "$work/err.txt" || fail "error does not name the file: $(cat "$work/err.txt")"
  grep -qF -- "$2" "$work/err.txt" || fail "error does not say '$2': $(cat "$work/err.txt")"
  echo "refused: $(cat "$work/err.txt")"
}

case "$case_name" in
validate)
  "$bin" --help | grep -q -- --on-failure || fail "--help"
  expect_refused "$(system top <<< "servics: []")" "servics: unknown key"
  expect_refused "$(system key <<< "services: [{name: a, binary: bash, cout: 3}]")" "services[0].cout: unknown key"
  expect_refused "$(system bin <<< "services: [{name: a, binary: triprtd_no_such_service}]")" \
    "services[0].binary: 'triprtd_no_such_service' not found"
  expect_refused "$(system nobin <<< "services: [{name: a}]")" "services[0].binary: missing"
  expect_refused "$(system count <<< "services: [$SLEEPER, {name: b, binary: bash, count: 0}]")" \
    "services[1].count: must be >= 1, got 0"
  expect_refused "$(system dup <<< "services: [$SLEEPER, $SLEEPER]")" "services[1].name: duplicate service name 'sleeper'"
  expect_refused "$(system dupdrv <<< "services: [$SLEEPER]
driver: {name: sleeper, binary: bash}")" "driver.name: duplicate"
  expect_refused "$(system braces <<< "services: [{name: a, binary: bash, args: [--id, {i}]}]")" "services[0].args: entry 1"
  expect_refused "$(system netns <<< "services: [{name: a, binary: bash, netns: triprtd_none_$$}]")" \
    "services[0].netns: network namespace 'triprtd_none_$$' does not exist"
  expect_refused "$(system profile <<< "services: [{name: a, binary: bash, profile: no_such_profile}]")" \
    "services[0].profile: participant profile 'no_such_profile' is not defined"
  expect_refused "$(system env <<< "services: [{name: a, binary: bash, netns: \"\${TRIPRTD_UNSET_$$}\"}]")" \
    "services[0].netns: environment variable TRIPRTD_UNSET_$$ is not set"
  expect_refused "$(system offset <<< "services: [{name: a, binary: bash, domain_offset: 300}]")" \
    "services[0].domain_offset: domain $domain + 300 must be in [0, 232]"
  # extra_profiles with {i}: a file per instance (deploy/security identities); each must exist.
  for i in 0 1; do echo '<dds/>' > "$work/site_$i.xml"; done
  per=$(system per <<< "services: [{name: w, binary: bash, count: 2, extra_profiles: [\"$work/site_{i}.xml\"]}]")
  launch "$per" --dry-run
  [[ $rc == 0 ]] || fail "dry run (extra_profiles {i}): $(cat "$work/err.txt")"
  grep -q -- "--instance w_0 --extra-profiles $work/site_0.xml" "$work/out.txt" || fail "{i}: $(cat "$work/out.txt")"
  grep -q -- "--instance w_1 --extra-profiles $work/site_1.xml" "$work/out.txt" || fail "{i}: $(cat "$work/out.txt")"
  rm "$work/site_1.xml"
  expect_refused "$per" "services[0].extra_profiles: file not found: $work/site_1.xml"
  # count from the environment (one file for several process counts), and {n} follows it.
  envcount=$(system envcount <<< "services: [{name: w, binary: bash, count: \"\${TRIPRTD_TEST_COUNT:-2}\", args: [-c, \"p {i} of {n}\"]}]")
  TRIPRTD_TEST_COUNT=3 launch "$envcount" --dry-run
  [[ $rc == 0 ]] || fail "dry run (count from the environment): $(cat "$work/err.txt")"
  grep -q -- "p 2 of 3" "$work/out.txt" || fail "count \${…}: $(cat "$work/out.txt")"
  launch "$envcount" --dry-run
  grep -q -- "p 1 of 2" "$work/out.txt" && ! grep -q -- "p 2 of" "$work/out.txt" || fail "count default: $(cat "$work/out.txt")"
  expect_refused "$(system badcount <<< "services: [{name: w, binary: bash, count: 2x}]")" \
    "services[0].count: must be an integer, got '2x'"
  expect_refused "$(system restart <<< "services: [{name: a, binary: bash, restart: sometimes}]")" \
    "services[0].restart: must be never or on-failure, got 'sometimes'"
  expect_refused "$(system limit <<< "services: [{name: a, binary: bash, restart_limit: -1}]")" \
    "services[0].restart_limit: must be in [0, 1000], got -1"
  expect_refused "$(system window <<< "services: [{name: a, binary: bash, restart_window_s: 0}]")" \
    "services[0].restart_window_s: must be in (0, 86400] s"
  expect_refused "$(system backoff <<< "services: [{name: a, binary: bash, restart_backoff_ms: 9000}]")" \
    "services[0].restart_backoff_ms: must be in [0, 5000] ms, got 9000"
  expect_refused "$(system drvrestart <<< "services: [$SLEEPER]
driver: {name: d, binary: bash, restart: on-failure}")" "driver.restart: unknown key"
  expect_refused "$(system empty <<< "services: []")" "services: expected a non-empty list"
  expect_refused "$(system yaml <<< "services: [a, b")" "not valid YAML"
  # --domain out of range, and a valid file under --dry-run (starts nothing).
  good=$(system good <<< "services: [$SLEEPER, $TRAPPER]")
  launch "$good" --domain 233; [[ $rc == 2 ]] || fail "--domain 233 accepted"
  launch "$good" --dry-run --domain 5
  [[ $rc == 0 ]] || fail "dry run: $(cat "$work/err.txt")"
  [[ $(wc -l < "$work/out.txt") == 3 ]] || fail "dry run lists $(wc -l < "$work/out.txt") processes"
  grep -q -- "--domain 5 --bundle $work --config $work/offline.yaml --instance sleeper_1" "$work/out.txt" ||
    fail "common flags: $(cat "$work/out.txt")"
  # domain_offset: that service alone on domain + offset.
  split=$(system split <<< "services: [$SLEEPER, {name: far, binary: bash, domain_offset: 1}]")
  launch "$split" --dry-run --domain 5
  [[ $rc == 0 ]] || fail "dry run (domain_offset): $(cat "$work/err.txt")"
  grep -q -- "--domain 6 .*--instance far_0" "$work/out.txt" || fail "domain_offset: $(cat "$work/out.txt")"
  grep -q -- "--domain 5 .*--instance sleeper_0" "$work/out.txt" || fail "domain_offset leaked: $(cat "$work/out.txt")"
  ;;
driver)
  # The driver's exit code is the launcher's; every service gets SIGTERM and is gone after.
  file=$(system driver <<EOF
services: [$SLEEPER, $TRAPPER]
driver: {name: drv, binary: bash, args: [-c, "sleep 0.3; exit 7"]}
EOF
)
  launch "$file" --status-file "$work/status.json"
  [[ $rc == 7 ]] || fail "exit $rc, expected the driver's 7: $(cat "$work/err.txt")"
  cat "$work/out.txt"
  for instance in sleeper_0 sleeper_1 trapper_0 drv_0; do
    grep -q "^  $instance " "$work/out.txt" || fail "table lacks $instance"
    [[ $(jq "[.processes[] | select(.instance == \"$instance\" and .pid > 0 and .host != \"\")] | length" \
      "$work/status.json") == 1 ]] || fail "status lacks $instance"
  done
  [[ $(jq -r '.phase, .exit_code' "$work/status.json" | tr '\n' ' ') == "stopped 7 " ]] || fail "final status"
  grep -q TERM "$work/trapper.txt" || fail "trapper got no SIGTERM"
  all_gone "$work/status.json"
  # A driver that succeeds, with everything stopping cleanly: 0.
  file=$(system driver0 <<< "services: [$TRAPPER]
driver: {name: drv, binary: bash, args: [-c, 'exit 0']}")
  launch "$file" --status-file "$work/status0.json"
  [[ $rc == 0 ]] || fail "exit $rc after a clean run: $(cat "$work/err.txt")"
  all_gone "$work/status0.json"
  ;;
crash)
  # --on-failure stop: a service exiting early is reported by name, pid and code; the rest are
  # stopped at once, whatever its restart policy.
  file=$(system crash <<< "services: [$SLEEPER, $CRASHER, $TRAPPER]")
  start=$SECONDS
  launch "$file" --on-failure stop --status-file "$work/status.json"
  [[ $rc == 1 ]] || fail "exit $rc, expected 1"
  pid=$(jq '.processes[] | select(.instance == "crasher_0") | .pid' "$work/status.json")
  grep -qF "service crasher_0 (pid $pid) exited unexpectedly: exit 3" "$work/err.txt" ||
    fail "no report: $(cat "$work/err.txt")"
  (( SECONDS - start < 5 )) || fail "took $((SECONDS - start)) s"
  all_gone "$work/status.json"
  ;;
keep)
  # --on-failure keep: the crash is reported, the others run on until SIGTERM.
  file=$(system keep <<< "services: [$SLEEPER, $CRASHER]")
  "$bin" "$file" --on-failure keep --status-file "$work/status.json" 2> "$work/err.txt" & launcher=$!
  deadline=$((SECONDS + 10))
  until grep -q "crasher_0 .*exit 3" "$work/err.txt"; do
    (( SECONDS < deadline )) || fail "crash not reported"; sleep 0.05
  done
  sleep 0.3
  for pid in $(jq '.processes[] | select(.service == "sleeper") | .pid' "$work/status.json"); do
    alive "$pid" || fail "sleeper $pid was stopped despite --on-failure keep"
  done
  kill -TERM "$launcher"
  rc=0; wait "$launcher" || rc=$?
  [[ $rc == 1 ]] || fail "exit $rc after a failure, expected 1"
  all_gone "$work/status.json"
  ;;
sigkill)
  # A service ignoring SIGTERM is SIGKILLed after --stop-timeout-ms and reported.
  file=$(system sigkill <<< "services: [$SLEEPER, $STUBBORN]
driver: {name: drv, binary: bash, args: [-c, 'sleep 0.2']}")
  start=$SECONDS
  launch "$file" --stop-timeout-ms 300 --status-file "$work/status.json"
  [[ $rc == 1 ]] || fail "exit $rc, expected 1 (a SIGKILL was needed)"
  pid=$(jq '.processes[] | select(.instance == "stubborn_0") | .pid' "$work/status.json")
  grep -qF "stubborn_0 (pid $pid) did not stop within 300 ms: SIGKILL" "$work/err.txt" ||
    fail "no report: $(cat "$work/err.txt")"
  [[ $(jq '.processes[] | select(.instance == "stubborn_0") | .killed' "$work/status.json") == true ]] || fail "killed"
  [[ $(jq '[.processes[] | select(.killed)] | length' "$work/status.json") == 1 ]] || fail "others were killed"
  (( SECONDS - start < 5 )) || fail "took $((SECONDS - start)) s"
  all_gone "$work/status.json"
  ;;
signal)
  # SIGINT (as from ^C) stops everything cleanly: exit 0.
  file=$(system signal <<< "services: [$SLEEPER, $TRAPPER]")
  "$bin" "$file" --status-file "$work/status.json" > /dev/null & launcher=$!
  wait_phase "$work/status.json" running
  kill -INT "$launcher"
  rc=0; wait "$launcher" || rc=$?
  [[ $rc == 0 ]] || fail "exit $rc after SIGINT"
  grep -q TERM "$work/trapper.txt" || fail "trapper got no SIGTERM"
  all_gone "$work/status.json"
  ;;
orphans)
  # A SIGKILLed launcher leaves nothing behind (PR_SET_PDEATHSIG), even a SIGTERM-ignorer.
  file=$(system orphans <<< "services: [$SLEEPER, $STUBBORN, $TRAPPER]")
  "$bin" "$file" --status-file "$work/status.json" > /dev/null & launcher=$!
  wait_phase "$work/status.json" running
  kill -KILL "$launcher"
  wait "$launcher" || true
  all_gone "$work/status.json" 3
  ;;
shm)
  # A SIGKILLed participant's /dev/shm files are removed; those of a live participant the
  # launcher did not start (the reader, sharing the domain) stay.
  "$ping_bin" --role reader --profile shm --domain "$domain" --hold-ms -1 > "$work/reader.txt" 2>&1 & reader=$!
  trap 'kill $reader 2>/dev/null; rm -rf "$work"' EXIT
  file=$(system shm <<EOF
profile: shm
services:
  - {name: writer, binary: $ping_bin, args: [--role, writer, --ignore-sigterm, --hold-ms, "-1"]}
driver: {name: drv, binary: bash, args: [-c, "for i in \$(seq 200); do grep -q received $work/reader.txt && exit 0; sleep 0.05; done; exit 1"]}
EOF
)
  launch "$file" --stop-timeout-ms 500 --status-file "$work/status.json"
  cat "$work/err.txt"
  grep -q received "$work/reader.txt" || fail "no sample over SHM: $(cat "$work/reader.txt")"
  [[ $rc == 1 ]] || fail "exit $rc, expected 1 (SIGKILL needed)"
  mapfile -t removed < <(jq -r '.processes[] | select(.instance == "writer_0") | .shm_removed[]' "$work/status.json")
  (( ${#removed[@]} >= 2 )) || fail "removed ${#removed[@]} files of the killed writer"
  printf 'removed %s\n' "${removed[@]}"
  for name in "${removed[@]}"; do [[ ! -e /dev/shm/$name ]] || fail "/dev/shm/$name still there"; done
  printf '%s\n' "${removed[@]}" | grep -qE '^fastrtps_[0-9a-f]{16}$' || fail "the writer's own segment was not removed"
  alive "$reader" || fail "the reader died"
  mapfile -t kept < <(ls -l "/proc/$reader/fd" | sed -n 's|.* -> /dev/shm/||p')
  (( ${#kept[@]} >= 1 )) || fail "the reader holds no /dev/shm lock"
  for name in "${kept[@]}"; do
    [[ -e /dev/shm/$name && -e /dev/shm/${name%_?l} ]] || fail "the live reader's /dev/shm/$name was removed"
  done
  kill -TERM "$reader"; wait "$reader" || fail "reader exit $?"
  trap 'rm -rf "$work"' EXIT
  # What the reader's clean exit left (peer ports the killed writer had open): ours, remove.
  for name in "${kept[@]}"; do
    if flock -n "/dev/shm/$name" true 2>/dev/null; then
      seg=${name%_?l}; rm -f "/dev/shm/$name" "/dev/shm/$seg" "/dev/shm/sem.${seg}_mutex"
    fi
  done
  all_gone "$work/status.json"
  ;;
respawn)
  # The default (--on-failure restart, each service restart: on-failure): a service that dies is
  # started again after its backoff, appends to its log, gets its start number in
  # $TRIPRTD_RESTART and {restart_suffix}, and its readiness (sd_notify READY=1) is timed. The
  # driver ends the run once the status file shows the replacement ready. Exit 1: the system
  # kept serving, but a crash is never a clean run.
  [[ -x $ready_bin ]] || fail "no ready_standin given"
  mkdir -p "$work/logs"
  file=$(system respawn <<EOF
services:
  - $SLEEPER
  - name: phoenix
    binary: bash
    restart_backoff_ms: 50
    args: [-c, "echo start \$TRIPRTD_RESTART > $work/phoenix{restart_suffix}.txt; echo said start \$TRIPRTD_RESTART; [ -e $work/reborn ] || { touch $work/reborn; exit 3; }; exec $ready_bin"]
driver: {name: drv, binary: bash, args: [-c, "for i in \$(seq 200); do jq -e '.processes[] | select(.instance == \"phoenix_0\") | .restarts[0].ready_unix_s != null' $work/status.json >/dev/null 2>&1 && exit 0; sleep 0.05; done; exit 9"]}
EOF
)
  launch "$file" --status-file "$work/status.json" --log-dir "$work/logs"
  cat "$work/err.txt"
  [[ $rc == 1 ]] || fail "exit $rc, expected 1 (a service crashed, and was restarted)"
  p='.processes[] | select(.instance == "phoenix_0")'
  [[ $(jq "$p | .restarts | length" "$work/status.json") == 1 ]] || fail "restarts: $(jq -c "$p | .restarts" "$work/status.json")"
  old=$(jq "$p | .restarts[0].old_pid" "$work/status.json")
  new=$(jq "$p | .restarts[0].pid" "$work/status.json")
  [[ $old -gt 0 && $new -gt 0 && $old != "$new" ]] || fail "pids $old -> $new"
  grep -qF "service phoenix_0 (pid $old) exited unexpectedly: exit 3" "$work/err.txt" || fail "crash not reported"
  grep -qF "restarting phoenix_0 in 50 ms (restart 1 of 5 within 60.000 s)" "$work/err.txt" || fail "restart not announced"
  grep -qF "restarted phoenix_0 as pid $new (was $old, exit 3)" "$work/err.txt" || fail "restart not reported"
  grep -qE "phoenix_0 ready [0-9.]+ s after its restart; out for [0-9.]+ s since exit 3" "$work/err.txt" || fail "readiness not reported"
  jq -e "$p | .restarts[0] | .cause == \"exit 3\" and .backoff_ms == 50 and .time_to_ready_s >= 0 and .time_to_ready_s < 2 and .outage_s >= .time_to_ready_s + 0.05" \
    "$work/status.json" > /dev/null || fail "restart record: $(jq -c "$p | .restarts[0]" "$work/status.json")"
  jq -e "$p | .ready_unix_s == null and .failed == false" "$work/status.json" > /dev/null || fail "first start: $(jq -c "$p" "$work/status.json")"
  # A process that never says READY=1 has no readiness time; none is invented.
  jq -e '[.processes[] | select(.service == "sleeper") | .time_to_ready_s == null] | all' "$work/status.json" > /dev/null \
    || fail "sleeper readiness invented"
  [[ $(cat "$work/phoenix.txt") == "start 0" && $(cat "$work/phoenix-restart1.txt") == "start 1" ]] \
    || fail "{restart_suffix}/TRIPRTD_RESTART: $(cat "$work"/phoenix*.txt)"
  jq -e "$p | .command_line | contains(\"phoenix-restart1.txt\")" "$work/status.json" > /dev/null \
    || fail "the status does not show the running command: $(jq -r "$p | .command_line" "$work/status.json")"
  grep -q "said start 0" "$work/logs/phoenix_0.log" && grep -q "said start 1" "$work/logs/phoenix_0.log" \
    || fail "the log was not appended: $(cat "$work/logs/phoenix_0.log")"
  grep -q "ready_standin: sd_notify returned 1" "$work/logs/phoenix_0.log" || fail "sd_notify had no socket"
  all_gone "$work/status.json"
  ;;
storm)
  # A service that dies at once on every start is restarted restart_limit times (backoff
  # doubling), then reported FAILED; the launcher stops everything and exits 1 naming it.
  file=$(system storm <<< "services: [$SLEEPER, {name: storm, binary: bash, restart_limit: 3, restart_backoff_ms: 10, args: [-c, 'exit 4']}]")
  start=$SECONDS
  launch "$file" --status-file "$work/status.json"
  cat "$work/err.txt"
  [[ $rc == 1 ]] || fail "exit $rc, expected 1"
  grep -qF "service storm_0 FAILED: it ended 4 times within 60.000 s (restart_limit 3), the last with exit 4: stopping" \
    "$work/err.txt" || fail "not reported as failed"
  jq -e '.processes[] | select(.instance == "storm_0") | .failed and ([.restarts[].backoff_ms] == [10, 20, 40])' \
    "$work/status.json" > /dev/null || fail "storm record: $(jq -c '.processes[] | select(.instance == "storm_0")' "$work/status.json")"
  jq -e '.phase == "stopped" and .exit_code == 1' "$work/status.json" > /dev/null || fail "final status"
  (( SECONDS - start < 5 )) || fail "took $((SECONDS - start)) s"
  all_gone "$work/status.json"
  ;;
never)
  # restart: never: the service's exit stops everything, as --on-failure stop would.
  file=$(system never <<< "services: [$SLEEPER, {name: once, binary: bash, restart: never, args: [-c, 'sleep 0.2; exit 5']}]")
  launch "$file" --status-file "$work/status.json"
  [[ $rc == 1 ]] || fail "exit $rc, expected 1"
  grep -qF "service once_0 is not restarted (restart: never): stopping" "$work/err.txt" || fail "not reported: $(cat "$work/err.txt")"
  jq -e '.processes[] | select(.instance == "once_0") | .restarts == [] and .restart_policy.restart == "never"' \
    "$work/status.json" > /dev/null || fail "record: $(jq -c '.processes[] | select(.instance == "once_0")' "$work/status.json")"
  all_gone "$work/status.json"
  ;;
overlay)
  # One system file, variants by overlay and --without (no copies, no text edits).
  base=$(system base <<< "services: [$SLEEPER, {name: keeper, binary: bash, args: [-c, \"exec sleep 1\"]}]
driver: {name: runner, binary: bash, args: [-c, \"exit 0\"]}")
  cat > "$work/over.yaml" <<'YAML'
services:
  - {name: sleeper, binary: bash, args: [-c, "echo replaced"]}
  - {name: added, binary: bash, args: [-c, "echo added"]}
driver: {name: other_runner, binary: bash, args: [-c, "echo driver replaced"]}
YAML
  launch "$base" --overlay "$work/over.yaml" --dry-run
  [[ $rc == 0 ]] || fail "overlay dry run: $(cat "$work/err.txt")"
  cat "$work/out.txt"
  # The replaced service keeps its place (first) and takes the overlay's count (1) and args.
  [[ $(awk '{print $1}' "$work/out.txt" | tr '\n' ' ') == "sleeper_0 keeper_0 added_0 other_runner_0 " ]] \
    || fail "overlay order/instances: $(awk '{print $1}' "$work/out.txt" | tr '\n' ' ')"
  grep -q "^sleeper_0 .* echo replaced " "$work/out.txt" || fail "the service was not replaced"
  grep -q "echo driver replaced .*\[driver\]$" "$work/out.txt" || fail "the driver was not replaced"
  launch "$base" --overlay "$work/over.yaml" --without keeper --without other_runner --dry-run
  [[ $rc == 0 ]] || fail "--without dry run: $(cat "$work/err.txt")"
  [[ $(awk '{print $1}' "$work/out.txt" | tr '\n' ' ') == "sleeper_0 added_0 " ]] \
    || fail "--without: $(awk '{print $1}' "$work/out.txt" | tr '\n' ' ')"
  # Refusals name what is wrong, in one line.
  refused() {  # <text> <launcher args...>
    local text=$1; shift
    launch "$@"
    [[ $rc == 2 && $(wc -l < "$work/err.txt") == 1 ]] || fail "exit $rc, expected one line and 2: $(cat "$work/err.txt")"
    grep -qF -- "$text" "$work/err.txt" || fail "error does not say '$text': $(cat "$work/err.txt")"
    echo "refused: $(cat "$work/err.txt")"
  }
  refused "--without nobody: no service or driver of that name (there are: sleeper, keeper, runner (driver))" \
    "$base" --without nobody --dry-run
  echo "servics: []" > "$work/bad_over.yaml"
  refused "$work/bad_over.yaml:1: servics: unknown key" "$base" --overlay "$work/bad_over.yaml" --dry-run
  echo "services: [{name: runner, binary: bash}]" > "$work/dup_over.yaml"
  refused "$work/dup_over.yaml:1: services[0].name: duplicate name 'runner' (also the driver)" \
    "$base" --overlay "$work/dup_over.yaml" --dry-run
  refused "--without left no service" "$base" --without sleeper --without keeper --dry-run
  ;;
*) fail "unknown case $case_name" ;;
esac
echo "PASS: $case_name"
