#!/usr/bin/env bash
# Two network namespaces joined by a veth pair: a two-host deployment on one machine
# (DESIGN.md §5: multi-host is tested with namespaces the test creates and removes).
#
#   netns.sh check           can this machine create namespaces? (prints the exact error if not)
#   netns.sh up OUT_DIR      create A and B, and fill deploy/dds/multi_host.xml.in into
#                            OUT_DIR/multi_host_a.xml and OUT_DIR/multi_host_b.xml
#   netns.sh down            delete A and B (and with them the veth pair); idempotent
#   netns.sh fill HOST PEER [PEER...]   print multi_host.xml.in filled for HOST
#
# Environment (defaults): TRIPRTD_NETNS_A (triprtd_a), TRIPRTD_NETNS_B (triprtd_b),
# TRIPRTD_NETNS_ADDR_A (10.231.0.1), TRIPRTD_NETNS_ADDR_B (10.231.0.2), TRIPRTD_NETNS_PREFIX (30).
# The addresses exist only inside the namespaces (10.231.0.0/30: private, and unlikely to be
# a real network here); the host's interfaces, routes and firewall are never touched. Tests
# suffix the names with their pid, so parallel runs get separate namespace pairs.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
template="$here/../dds/multi_host.xml.in"
ns_a="${TRIPRTD_NETNS_A:-triprtd_a}"
ns_b="${TRIPRTD_NETNS_B:-triprtd_b}"
addr_a="${TRIPRTD_NETNS_ADDR_A:-10.231.0.1}"
addr_b="${TRIPRTD_NETNS_ADDR_B:-10.231.0.2}"
prefix="${TRIPRTD_NETNS_PREFIX:-30}"
PATH="$PATH:/usr/sbin:/sbin"  # iproute2, also under ctest or sudo

die() { echo "netns.sh: $*" >&2; exit 1; }
exists() { [[ -e /run/netns/$1 ]]; }

# The template with @HOST_ADDRESS@ replaced and the block between the PEERS_BEGIN and
# PEERS_END markers repeated once per peer (deploy/dds/README.md). The template's header
# comment, which explains the placeholders, is replaced by a line saying what was filled.
fill() {
  local host="$1"; shift
  (( $# >= 1 )) || die "fill: at least one peer address"
  awk -v host="$host" -v peers="$*" '
    !body && /^<!--/ { header = 1 }
    header { if (/-->/) { header = 0; body = 1
               print "<!-- multi_host.xml.in filled by deploy/netns/netns.sh: host " host ", peers " peers " -->" }
             next }
    /<dds/ { body = 1 }
    /<!-- PEERS_BEGIN -->/ { inblock = 1; next }
    /<!-- PEERS_END -->/ {
      n = split(peers, list, " ")
      for (p = 1; p <= n; ++p) { text = block; gsub(/@PEER_ADDRESS@/, list[p], text); printf "%s", text }
      inblock = 0; block = ""; next
    }
    inblock { block = block $0 "\n"; next }
    { gsub(/@HOST_ADDRESS@/, host); print }
  ' "$template"
}

cmd_check() {
  local probe="triprtd_probe_$$" err
  if ! err=$(ip netns add "$probe" 2>&1); then
    echo "cannot create network namespaces: ip netns add $probe: $err"
    return 1
  fi
  ip netns del "$probe"
}

cmd_down() {
  local ns
  for ns in "$ns_a" "$ns_b"; do
    if exists "$ns"; then ip netns del "$ns"; fi  # deleting a namespace deletes its veth end
  done
}

cmd_up() {
  local out="${1:-}"
  [[ -n $out ]] || die "up: give the folder for the filled XML files"
  [[ $ns_a != "$ns_b" ]] || die "TRIPRTD_NETNS_A and TRIPRTD_NETNS_B are both '$ns_a'"
  # Never adopt (and later delete) a namespace someone else made.
  for ns in "$ns_a" "$ns_b"; do exists "$ns" && die "namespace $ns exists already (netns.sh down first?)"; done
  mkdir -p "$out"
  trap 'cmd_down' EXIT  # a failure half way removes what this call made
  ip netns add "$ns_a"
  ip netns add "$ns_b"
  # Both ends are created inside the namespaces: no name can collide on the host.
  ip link add veth_a netns "$ns_a" type veth peer name veth_b netns "$ns_b"
  ip -n "$ns_a" addr add "$addr_a/$prefix" dev veth_a
  ip -n "$ns_b" addr add "$addr_b/$prefix" dev veth_b
  for ns in "$ns_a" "$ns_b"; do ip -n "$ns" link set lo up; done
  ip -n "$ns_a" link set veth_a up
  ip -n "$ns_b" link set veth_b up
  # The kernel sets the carrier (IFF_RUNNING) asynchronously, up to ~1 s later (linkwatch),
  # and Fast DDS skips interfaces without it: "All whitelist interfaces were filtered out".
  local tries=0
  until ip -n "$ns_a" -o link show veth_a | grep -q 'state UP' && ip -n "$ns_b" -o link show veth_b | grep -q 'state UP'; do
    (( ++tries <= 100 )) || die "veth pair not up after 5 s: $(ip -n "$ns_a" -o link show veth_a)"
    sleep 0.05
  done
  fill "$addr_a" "$addr_b" > "$out/multi_host_a.xml"
  fill "$addr_b" "$addr_a" > "$out/multi_host_b.xml"
  if grep -n '@[A-Z_]*@' "$out/multi_host_a.xml" "$out/multi_host_b.xml"; then die "placeholders left"; fi
  trap - EXIT
  echo "netns.sh: $ns_a ($addr_a on veth_a) <-> $ns_b ($addr_b on veth_b); profiles in $out"
}

case "${1:-}" in
  check) cmd_check ;;
  up) cmd_up "${2:-}" ;;
  down) cmd_down ;;
  fill) shift; (( $# >= 2 )) || die "fill HOST PEER [PEER...]"; fill "$@" ;;
  *) sed -n '2,16p' "$0" >&2; exit 2 ;;
esac
