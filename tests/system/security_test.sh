#!/usr/bin/env bash
# DDS Security (deploy/security, deploy/dds/README.md: secure_loopback_udp), on a
# test-unique domain. Case "stack": deploy/system/loopback_secure.yaml, every process on its
# own identity, runs a short experiment that decides exactly what the in-process planner
# decides, and the recorder (its own identity, all topics) gets every round.
# Case "access": a running knee tracker on its own identity. The publisher each time is
# `triprtd_replay play` with the fixture's KneeCommand (tests/fixtures/replay_stumble.mcap):
#   1. unauthenticated (plain loopback_udp): never matched; its commands (and a lockstep
#      SensorState stream) played for seconds never reach the tracker, while a plain recorder
#      on the same domain gets every one
#   2. authenticated, not authorised (replay's and the simulator's identities): Fast DDS
#      refuses the KneeCommand writer; replay exits 2 with one line naming the topic
#   2b. forged permissions (the simulator's identity with a permissions document granting
#      KneeCommand, signed by a CA the tracker does not trust): the writer exists locally but
#      the tracker never matches it
#   2c. impersonation (a certificate with the arbiter's subject from another identity CA,
#      with the arbiter's genuine signed permissions): never matched
#   4. KneeTorque: refused for the arbiter and replay identities, allowed for the tracker's
#   3. positive control, last: the arbiter's identity, the same fixture and topic, waiting for
#      the reader as 1 does → the tracker receives the command (else the refusals above would
#      prove nothing)
# The tracker's debug log ("knee_tracker: request …", one per accepted command) is counted
# after every case, and its exit summary must say 1 command and 0 ticks. Optionally (root and
# python3) the loopback traffic of the domain's ports is captured: "KneeCommand" appears in
# a plain run's packets (the control) and in none of the secure run's, but for the signed
# permissions documents that the authentication handshake carries in the clear (by the spec).
# Every process is stopped by pid; no /dev/shm file may be new.
# Usage: security_test.sh BUILD_DIR BUNDLE_DIR access|stack
set -euo pipefail
build="$1"
bundle_dir="$2"
case_name="$3"
src="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$src"
work="$(mktemp -d)"
pids=()
cleanup() {
  local pid
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ -n "${KEEP_WORK:-}" ]; then echo "kept $work"; else rm -rf "$work"; fi  # KEEP_WORK=1: debug
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
replay="$build/tools/replay/triprtd_replay"
tracker_bin="$build/services/knee_tracker/triprtd_knee_tracker"
fixture="$src/tests/fixtures/replay_stumble.mcap"
profiles="$src/deploy/dds/profiles.xml"
source "$src/tests/support/dds_domain.sh"
triprtd_allocate_domains 1
command -v openssl >/dev/null || { echo "SKIP: openssl not installed (deploy/security/make_security.sh needs it)"; exit 77; }
[ -s "$bundle_dir/bundle/manifest.json" ] || fail "no small bundle in $bundle_dir (the system.bundle test makes it)"
source "$src/tests/support/dds_shm.sh"
shm_list >"$work/shm_before"

sec="$work/security"
workers=1; [ "$case_name" = stack ] && workers=10
deploy/security/make_security.sh --out "$sec" --workers "$workers" --days 2 >"$work/make_security.txt" ||
  { cat "$work/make_security.txt"; fail "make_security.sh"; }
# Idempotent: a second run keeps the CA and the keys and rewrites the documents.
ca_before=$(sha256sum "$sec/ca/identity_ca.pem" "$sec/arbiter/key.pem")
deploy/security/make_security.sh --out "$sec" --workers "$workers" --days 2 >/dev/null ||
  fail "make_security.sh, second run"
[ "$ca_before" = "$(sha256sum "$sec/ca/identity_ca.pem" "$sec/arbiter/key.pem")" ] || fail "second run replaced keys"
deploy/security/make_security.sh --out "$work" >/dev/null 2>&1 && fail "make_security.sh wrote into a foreign folder"

if [ "$case_name" = stack ]; then
  # The system file's services as they are; a short experiment as the driver
  # (overlays/secure_short_experiment.yaml). Discovery with
  # security costs a handshake per pair of the 15 participants (seconds on 2 loaded cores);
  # the simulator waits only for its own matches, so the launcher settles 5 s first (else the
  # first round can miss the prediction → arbiter match and fall back).
  export TRIPRTD_OUT="$work" TRIPRTD_SECURITY="$sec"
  mkdir -p "$work/logs"
  rc=0
  "$build/tools/launch/triprtd_launch" deploy/system/loopback_secure.yaml \
    --overlay tests/system/overlays/secure_short_experiment.yaml --domain "$domain" --bundle "$bundle_dir/bundle" \
    --config "$bundle_dir/offline.yaml" --settle-ms 5000 --status-file "$work/status.json" \
    --log-dir "$work/logs" >"$work/launch.txt" 2>&1 || rc=$?
  [ "$rc" -eq 0 ] || { cat "$work/launch.txt"; tail -n 8 "$work"/logs/*.log; fail "launcher exit $rc"; }
  [ "$(jq '[.processes[] | select(.command_line | contains("--profile secure_loopback_udp"))] | length' \
    "$work/status.json")" -eq 15 ] || fail "not every process on secure_loopback_udp"
  [ "$(jq '[.processes[].command_line | capture("--extra-profiles (?<f>[^ ]+)").f] | unique | length' \
    "$work/status.json")" -eq 15 ] || fail "not 15 distinct identities"
  for pid in $(jq -r '.processes[].pid' "$work/status.json"); do
    if kill -0 "$pid" 2>/dev/null; then fail "process $pid still running after the launcher exited"; fi
  done
  r="$work/report/report.json"
  jq -e '.trip_rtd_successes == .trials and .trials > 0' "$r" >/dev/null || fail "the experiment did not run"
  jq -e '.deployment.comparison_with_in_process | .decisions_compared > 0 and .decisions_equal == .decisions_compared
         and .feasible_sets_equal == .subproblems_compared' "$r" >/dev/null ||
    fail "the secure deployment decided differently: $(jq -c .deployment.comparison_with_in_process "$r")"
  rounds=$(jq '.deployment.rounds' "$r")
  counts="$work/recordings/experiment_secure_recorder.json"
  for topic in StumbleEvent HumanPrediction KneeCommand; do
    [ "$(jq ".counts.$topic" "$counts")" -eq "$rounds" ] || fail "$topic: $(jq ".counts.$topic" "$counts") recorded, $rounds rounds"
  done
  # The workers join each round themselves: nothing relays a PlanRequest.
  [ "$(jq '.counts.PlanRequest // 0' "$counts")" -eq 0 ] || fail "PlanRequest: $(jq .counts.PlanRequest "$counts") recorded, expected none"
  [ "$(jq '.counts.PlanResult' "$counts")" -eq $((10 * rounds)) ] || fail "PlanResult: $(jq .counts.PlanResult "$counts") recorded"
  leaked=$(shm_leaked "$work/shm_before")
  [ -z "$leaked" ] || fail "/dev/shm files left behind: $leaked"
  echo "stack: 15 processes on 15 identities; $(jq '.trials' "$r") trials recovered, $rounds rounds, decisions" \
    "equal to the in-process planner: $(jq -c '.deployment.comparison_with_in_process | [.decisions_equal, .decisions_compared]' "$r");" \
    "recorded: $(jq -c .counts "$counts")"
  echo "PASS security.stack"
  exit 0
fi
[ "$case_name" = access ] || fail "unknown case '$case_name' (access or stack)"

# identity NAME SITE: ids=(the participant flags of NAME's identity, SITE its filled profile;
# the plain loopback_udp profile for NAME "plain").
identity() {
  if [ "$1" = plain ]; then
    ids=(--profiles "$profiles" --profile loopback_udp --domain "$domain")
  else
    ids=(--profiles "$profiles" --extra-profiles "$2" --profile secure_loopback_udp --domain "$domain")
  fi
}
site() { echo "$sec/$1/secure.xml"; }

# The tracker, on its own identity; debug logs every accepted command.
identity knee_tracker "$(site knee_tracker)"
"$tracker_bin" "${ids[@]}" --bundle "$bundle_dir/bundle" \
  --config "$bundle_dir/offline.yaml" --instance knee_tracker_0 --log-level debug >"$work/tracker.log" 2>&1 &
tracker_pid=$!
pids+=("$tracker_pid")
for _ in $(seq 100); do grep -q "knee_tracker: domain" "$work/tracker.log" && break; sleep 0.1; done
grep -q "knee_tracker: domain" "$work/tracker.log" || { cat "$work/tracker.log"; fail "the tracker did not start"; }
received() { grep -c "knee_tracker: request" "$work/tracker.log" || true; }
expect_received() {  # N, case: the tracker has accepted N commands so far
  local n; n=$(received)
  [ "$n" -eq "$1" ] || { cat "$work/tracker.log"; fail "$2: the tracker received $n commands, expected $1"; }
}

# play NAME SITE ARGS...: replay with NAME's identity (SITE: its filled profile); sets rc,
# leaves stderr in $work/play.txt with Fast DDS's own log lines (colored, multi-line) dropped.
play() {
  local name="$1" site_file="$2"; shift 2
  rc=0
  identity "$name" "$site_file"
  timeout 60 "$replay" play "$fixture" "${ids[@]}" "$@" >"$work/play_all.txt" 2>&1 || rc=$?
  grep "^triprtd_replay:" "$work/play_all.txt" >"$work/play.txt" || true
}
expect_unmatched() {  # case
  [ "$rc" -eq 2 ] || { cat "$work/play_all.txt"; fail "$1: replay exit $rc, expected 2 (no reader matched)"; }
  grep -q "topic 'KneeCommand': 0 of 1 readers matched" "$work/play.txt" ||
    { cat "$work/play_all.txt"; fail "$1: expected 'KneeCommand: 0 of 1 readers matched'"; }
}
expect_refused() {  # topic, case
  [ "$rc" -eq 2 ] || { cat "$work/play_all.txt"; fail "$2: replay exit $rc, expected 2 (writer refused)"; }
  [ "$(wc -l <"$work/play.txt")" -eq 1 ] || { cat "$work/play_all.txt"; fail "$2: not one line of its own"; }
  grep -q "DDS topic '$1': could not create a DataWriter" "$work/play.txt" ||
    { cat "$work/play_all.txt"; fail "$2: the error does not name $1"; }
  grep -q "$1 topic not found in allow rule" "$work/play_all.txt" ||
    { cat "$work/play_all.txt"; fail "$2: Fast DDS did not refuse it by the permissions"; }
  echo "$2: refused: $(cat "$work/play.txt")"
}

# Optional wire capture (root, python3): the UDP payloads to this domain's ports on lo,
# searched for the topic name. Ports 7400 + 250·domain … +249 (RTPS, deploy/dds/README.md).
capture_pid=""
start_capture() {  # file
  capture_pid=""
  [ "$(id -u)" -eq 0 ] && command -v python3 >/dev/null || return 0
  python3 - "$1" "$((7400 + 250 * domain))" <<'PY' &
import signal, socket, struct, sys, time
out, base = sys.argv[1], int(sys.argv[2])
stop = []
signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(0x0003))
s.setsockopt(socket.SOL_SOCKET, 33, 64 << 20)  # SO_RCVBUFFORCE: no drops under load
s.bind(("lo", 0))
s.settimeout(0.2)
open(out + ".ready", "w").close()
found, handshakes, packets, end = 0, 0, 0, time.time() + 30
while not stop and time.time() < end:
    try:
        frame = s.recv(65535)
    except socket.timeout:
        continue
    if len(frame) < 42 or frame[12:14] != b"\x08\x00" or frame[23] != 17:
        continue
    ihl = (frame[14] & 0x0F) * 4
    dport = struct.unpack("!H", frame[14 + ihl + 2:14 + ihl + 4])[0]
    if not base <= dport < base + 250:
        continue
    packets += 1
    payload = frame[14 + ihl + 8:]
    # The authentication handshake carries each side's signed permissions document in the
    # clear (DDS Security 1.1 §9.3.2.5, c.perm): its "<topic>KneeCommand</topic>" is public
    # by design and counted apart; any other occurrence (discovery, data) is a leak.
    in_permissions = payload.count(b"<topic>KneeCommand</topic>")
    found += payload.count(b"KneeCommand") > in_permissions
    handshakes += in_permissions > 0
with open(out, "w") as f:
    f.write(f"{packets} {found} {handshakes}\n")
PY
  capture_pid=$!
  pids+=("$capture_pid")
  for _ in $(seq 100); do [ -e "$1.ready" ] && break; sleep 0.05; done
}
stop_capture() {
  [ -n "$capture_pid" ] || return 0
  kill -TERM "$capture_pid" 2>/dev/null || true
  wait "$capture_pid" 2>/dev/null || true
}

# ---- 1. unauthenticated ----
play plain "" --topics KneeCommand --wait-for-readers 1 --wait-timeout 6
expect_unmatched "1 (unauthenticated)"
# ... and publishing anyway, to a plain recorder on the same domain (which must get them: the
# control for this case and for the wire check): the command and the lockstep SensorState
# stream, 15 times (~4 s).
identity plain ""
"$build/services/recorder/triprtd_recorder" "${ids[@]}" --bundle "$bundle_dir/bundle" \
  --config "$bundle_dir/offline.yaml" --out "$work/plain.mcap" --stats-file "$work/plain_recorder.json" \
  --topics KneeCommand SensorState >"$work/recorder.log" 2>&1 &
recorder_pid=$!
pids+=("$recorder_pid")
start_capture "$work/capture_plain.txt"
play plain "" --topics KneeCommand SensorState --loops 15 --wait-for-readers 1 --wait-timeout 20
[ "$rc" -eq 0 ] || { cat "$work/play_all.txt"; fail "1 (unauthenticated): replay exit $rc publishing"; }
stop_capture
kill -TERM "$recorder_pid"
wait "$recorder_pid" || { cat "$work/recorder.log"; fail "1: the plain recorder failed"; }
plain_got=$(jq '.counts.KneeCommand' "$work/plain_recorder.json")
plain_states=$(jq '.counts.SensorState' "$work/plain_recorder.json")
[ "$plain_got" -eq 15 ] || fail "1: the plain recorder got $plain_got of 15 KneeCommands (the control)"
# The fixture's own SensorState count, per replay.
per_replay=$("$replay" info --json "$fixture" | jq '[.[0].channels[] | select(.topic == "SensorState") | .messages] | add')
[ "$plain_states" -eq $((15 * per_replay)) ] || fail "1: the plain recorder got $plain_states of $((15 * per_replay)) SensorStates"
sleep 1
expect_received 0 "1 (unauthenticated)"
echo "1 (unauthenticated): never matched by the tracker; 15 x (1 KneeCommand + $per_replay SensorState) published," \
  "the plain recorder got $plain_got commands and $plain_states states, the tracker 0 and 0 ticks"

# ---- 2. authenticated, not authorised for KneeCommand ----
for who in replay simulator; do
  play "$who" "$(site "$who")" --topics KneeCommand --wait-for-readers 1 --wait-timeout 6
  expect_refused KneeCommand "2 ($who's identity)"
done
expect_received 0 "2 (not authorised)"

# ---- 2b. forged permissions: granted KneeCommand by a CA nobody trusts ----
forged="$work/forged"
mkdir -p "$forged"
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$forged/ca_key.pem" 2>/dev/null
openssl req -x509 -new -key "$forged/ca_key.pem" -days 2 -subj "/C=DE/O=TRIP-RTD/CN=TRIP-RTD Permissions CA" \
  -addext "keyUsage=critical,keyCertSign,digitalSignature" -out "$forged/ca.pem" 2>/dev/null
sed 's|<topic>StumbleEvent</topic>|<topic>StumbleEvent</topic><topic>KneeCommand</topic>|' \
  "$sec/simulator/permissions.xml" >"$forged/permissions.xml"
grep -q KneeCommand "$forged/permissions.xml" || fail "2b: could not forge the permissions"
for doc in permissions governance; do
  src_doc="$forged/permissions.xml"; [ "$doc" = governance ] && src_doc="$sec/governance.xml"
  openssl smime -sign -in "$src_doc" -text -out "$forged/$doc.p7s" -signer "$forged/ca.pem" \
    -inkey "$forged/ca_key.pem" 2>/dev/null || fail "2b: signing"
done
sed -e "s|$sec/ca/permissions_ca.pem|$forged/ca.pem|" -e "s|$sec/governance.p7s|$forged/governance.p7s|" \
  -e "s|$sec/simulator/permissions.p7s|$forged/permissions.p7s|" "$(site simulator)" >"$forged/secure.xml"
play simulator "$forged/secure.xml" --topics KneeCommand --wait-for-readers 1 --wait-timeout 6
expect_unmatched "2b (forged permissions)"
expect_received 0 "2b (forged permissions)"
echo "2b (forged permissions): writer created locally, never matched by the tracker, 0 received"

# ---- 2c. impersonation: the arbiter's subject, certified by another identity CA ----
rogue="$work/rogue"
mkdir -p "$rogue"
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$rogue/ca_key.pem" 2>/dev/null
openssl req -x509 -new -key "$rogue/ca_key.pem" -days 2 -subj "/C=DE/O=TRIP-RTD/CN=TRIP-RTD Identity CA" \
  -addext "basicConstraints=critical,CA:TRUE" -out "$rogue/ca.pem" 2>/dev/null
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$rogue/key.pem" 2>/dev/null
openssl req -new -key "$rogue/key.pem" -subj "/C=DE/O=TRIP-RTD/CN=arbiter" -out "$rogue/cert.csr" 2>/dev/null
openssl x509 -req -in "$rogue/cert.csr" -CA "$rogue/ca.pem" -CAkey "$rogue/ca_key.pem" -CAcreateserial \
  -CAserial "$rogue/ca.srl" -days 2 -out "$rogue/cert.pem" 2>/dev/null || fail "2c: rogue certificate"
sed -e "s|$sec/ca/identity_ca.pem|$rogue/ca.pem|" -e "s|$sec/arbiter/cert.pem|$rogue/cert.pem|" \
  -e "s|$sec/arbiter/key.pem|$rogue/key.pem|" "$(site arbiter)" >"$rogue/secure.xml"
play arbiter "$rogue/secure.xml" --topics KneeCommand --wait-for-readers 1 --wait-timeout 6
expect_unmatched "2c (impersonated arbiter)"
expect_received 0 "2c (impersonated arbiter)"
echo "2c (impersonated arbiter): not authenticated by the tracker, 0 received"

# ---- 4. KneeTorque: only the tracker's identity may write it ----
for who in arbiter replay; do
  play "$who" "$(site "$who")" --topics KneeTorque --fast
  expect_refused KneeTorque "4 ($who's identity)"
done
play knee_tracker "$(site knee_tracker)" --topics KneeTorque --fast
[ "$rc" -eq 0 ] || { cat "$work/play_all.txt"; fail "4: the tracker's identity could not write KneeTorque"; }
echo "4: KneeTorque refused for arbiter and replay, written with the tracker's identity"

# ---- 3. positive control: the arbiter's identity ----
start_capture "$work/capture_secure.txt"
play arbiter "$(site arbiter)" --topics KneeCommand --wait-for-readers 1 --wait-timeout 20
[ "$rc" -eq 0 ] || { cat "$work/play_all.txt"; fail "3 (arbiter): replay exit $rc"; }
stop_capture
for _ in $(seq 50); do [ "$(received)" -ge 1 ] && break; sleep 0.1; done
expect_received 1 "3 (arbiter)"
echo "3 (arbiter): matched, 1 KneeCommand received"

# The tracker's own count at exit.
kill -TERM "$tracker_pid"
rc=0; wait "$tracker_pid" || rc=$?
[ "$rc" -eq 0 ] || { cat "$work/tracker.log"; fail "tracker exit $rc"; }
grep -q "knee_tracker: 1 commands (0 rejected), 0 ticks" "$work/tracker.log" ||
  { cat "$work/tracker.log"; fail "the tracker's summary is not '1 commands (0 rejected), 0 ticks'"; }
grep "knee_tracker: 1 commands" "$work/tracker.log" | sed 's/^.*knee_tracker:/tracker summary:/'

# The wire: the topic name is plaintext on loopback_udp (discovery), never on the secure run.
if [ -s "$work/capture_plain.txt" ] && [ -s "$work/capture_secure.txt" ]; then
  read -r plain_packets plain_found _ <"$work/capture_plain.txt"
  read -r secure_packets secure_found secure_handshakes <"$work/capture_secure.txt"
  [ "$plain_found" -gt 0 ] || fail "capture: no plaintext 'KneeCommand' in $plain_packets plain packets (capture broken?)"
  [ "$secure_found" -eq 0 ] || fail "capture: 'KneeCommand' in $secure_found of $secure_packets secure packets"
  echo "wire: 'KneeCommand' in $plain_found of $plain_packets packets of the plain run; in none of the" \
    "$secure_packets of the secure run (but in the permissions documents of $secure_handshakes handshake packets)"
else
  echo "note: no loopback capture (needs root and python3): the wire check was not run"
fi

for pid in "${pids[@]}"; do
  if kill -0 "$pid" 2>/dev/null; then fail "process $pid still running"; fi
done
leaked=$(shm_leaked "$work/shm_before")
[ -z "$leaked" ] || fail "/dev/shm files left behind: $leaked"
echo "PASS security.access"
