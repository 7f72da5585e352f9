#!/usr/bin/env bash
# DDS across two network namespaces (deploy/netns/netns.sh), with the multi-host profile.
# Usage: netns_test.sh <triprtd_launch> <netns_ping> <case>
#   ping    a KneeTorque sample from namespace A arrives in B; the participants' sockets are
#           bound to the veth addresses only and no multicast group is joined
#   launch  the launcher starts services inside the namespaces (writers in A, the driver in B)
#           and deploy/system/multi_host_netns.yaml validates against them
# Exit 77 (ctest SKIP_RETURN_CODE) with the exact error where namespaces cannot be created.
source "$(dirname "$0")/../../support/cli_test_prelude.sh"
ping_bin="$2"
case_name="$3"
netns="$src/deploy/netns/netns.sh"
PATH="$PATH:/usr/sbin:/sbin"

if ! reason=$("$netns" check 2>&1); then
  echo "SKIP: $reason"
  exit 77
fi
export TRIPRTD_NETNS_A="triprtd_a_$$" TRIPRTD_NETNS_B="triprtd_b_$$" TRIPRTD_NETNS_DIR="$work/netns"
a=$TRIPRTD_NETNS_A b=$TRIPRTD_NETNS_B addr_a=10.231.0.1 addr_b=10.231.0.2
children=()
cleanup() {
  local pid
  for pid in "${children[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  "$netns" down
  rm -rf "$work"
}
trap cleanup EXIT
"$netns" up "$TRIPRTD_NETNS_DIR"
source "$src/tests/support/dds_domain.sh"
triprtd_allocate_domains 1

wait_for() {  # <file> <text> <seconds>
  local deadline=$((SECONDS + $3))
  until grep -q "$2" "$1" 2>/dev/null; do (( SECONDS < deadline )) || fail "no '$2' in $1: $(cat "$1")"; sleep 0.05; done
}
# Every UDP socket in namespace $1 is bound to address $2 (never 0.0.0.0, *, or IPv6), and
# it has at least the metatraffic and user unicast sockets.
check_sockets() {
  local ns=$1 addr=$2
  ip netns exec "$ns" ss -u -a -n -p > "$work/ss_$ns.txt"
  cat "$work/ss_$ns.txt"
  local locals
  locals=$(awk 'NR > 1 { print $4 }' "$work/ss_$ns.txt")
  (( $(wc -w <<< "$locals") >= 2 )) || fail "$ns: fewer than 2 UDP sockets"
  local l
  for l in $locals; do [[ $l == "$addr":* ]] || fail "$ns: socket bound to $l, expected only $addr"; done
  # Only the all-hosts group the kernel joins on every interface; Fast DDS's default
  # discovery group 239.255.0.1 would show here.
  local groups
  groups=$(ip -n "$ns" maddr show | awk '$1 == "inet" { print $2 }' | sort -u)
  [[ $groups == 224.0.0.1 ]] || fail "$ns: IPv4 multicast groups: $groups"
}
ping_args=(--profiles "$src/deploy/dds/profiles.xml" --profile multi_host_udp --domain "$domain")

case "$case_name" in
ping)
  ip netns exec "$b" "$ping_bin" --role reader "${ping_args[@]}" --extra-profiles "$work/netns/multi_host_b.xml" \
    --hold-ms 60000 --instance reader > "$work/reader.txt" 2>&1 & children+=($!)
  ip netns exec "$a" "$ping_bin" --role writer "${ping_args[@]}" --extra-profiles "$work/netns/multi_host_a.xml" \
    --hold-ms 60000 --instance writer > "$work/writer.txt" 2>&1 & children+=($!)
  wait_for "$work/reader.txt" received 20
  cat "$work/writer.txt" "$work/reader.txt"
  # The writer announced only its veth address.
  grep -q "peer locator UDPv4:\[$addr_a\]" "$work/reader.txt" || fail "writer's locator"
  [[ $(grep -c "peer locator" "$work/reader.txt") == 1 ]] || fail "more than one locator announced"
  check_sockets "$a" "$addr_a"
  check_sockets "$b" "$addr_b"
  for pid in "${children[@]}"; do kill -TERM "$pid"; wait "$pid" || fail "ping pid $pid exit $?"; done
  children=()
  ;;
launch)
  # The system file itself: real names, fake binaries (the services need a bundle to run).
  mkdir -p "$work/bin"
  for s in planner_worker arbiter human_prediction knee_tracker simulator; do
    printf '#!/bin/sh\nexit 0\n' > "$work/bin/triprtd_$s"; chmod +x "$work/bin/triprtd_$s"
  done
  "$bin" "$src/deploy/system/multi_host_netns.yaml" --dry-run --bin-dir "$work/bin" --bundle "$work" > "$work/dry.txt" ||
    fail "multi_host_netns.yaml does not validate"
  [[ $(grep -c "^planner_worker_[0-9] *$a .*--extra-profiles $work/netns/multi_host_a.xml" "$work/dry.txt") == 10 ]] ||
    fail "workers not in $a: $(cat "$work/dry.txt")"
  [[ $(grep -c " $b .*--profile multi_host_udp .*--extra-profiles $work/netns/multi_host_b.xml" "$work/dry.txt") == 4 ]] ||
    fail "arbiter/prediction/tracker/simulator not in $b: $(cat "$work/dry.txt")"
  # Stand-ins through the launcher: two writers in A, the reader in B as the driver; the
  # driver's exit code (0: a sample crossed) is the launcher's.
  cat > "$work/system.yaml" <<EOF
domain: $domain
profiles: $src/deploy/dds/profiles.xml
profile: multi_host_udp
bundle: $work
config: $src/deploy/config/offline.yaml
services:
  - name: writer
    binary: $ping_bin
    count: 2
    args: [--role, writer, --hold-ms, "-1"]
    netns: \${TRIPRTD_NETNS_A}
    extra_profiles: ["\${TRIPRTD_NETNS_DIR}/multi_host_a.xml"]
driver:
  name: reader
  binary: $ping_bin
  args: [--role, reader, --timeout-ms, "20000"]
  netns: \${TRIPRTD_NETNS_B}
  extra_profiles: ["\${TRIPRTD_NETNS_DIR}/multi_host_b.xml"]
EOF
  rc=0
  "$bin" "$work/system.yaml" --status-file "$work/status.json" > "$work/out.txt" 2> "$work/err.txt" || rc=$?
  cat "$work/out.txt" "$work/err.txt"
  [[ $rc == 0 ]] || fail "launcher exit $rc"
  grep -q "netns_ping reader_0: received" "$work/out.txt" || fail "no sample"
  [[ $(jq -r '[.processes[] | .netns] | join(" ")' "$work/status.json") == "$a $a $b" ]] || fail "netns in status"
  for pid in $(jq '.processes[].pid' "$work/status.json"); do
    [[ ! -e /proc/$pid ]] || grep -q '^State:.*Z' "/proc/$pid/status" || fail "pid $pid still running"
  done
  ;;
*) fail "unknown case $case_name" ;;
esac
# down is idempotent: once here, once more on exit.
"$netns" down
[[ ! -e /run/netns/$a && ! -e /run/netns/$b ]] || fail "namespaces left after down"
echo "PASS: netns $case_name"
