#!/usr/bin/env bash
# Soak (issue 9): 10 000 planning rounds through the deployment (deploy/system/soak.yaml):
# RSS of every process (≤ 5 % growth from the first 1 000 rounds to the last), p99 of the first
# 1 000 against the last 1 000, and no /dev/shm file left behind. Writes OUT/report_soak/
# latency.md/json; exit 1 if a limit is broken or a round is lost.
set -euo pipefail
usage() {
  cat <<TXT
usage: tools/soak.sh [--out DIR] [--requests N] [--profile loopback_udp|shm]
  --out DIR        where the bundle is (DIR/bundle) and the report goes (DIR/report_soak); default out
  --requests N     planning rounds (default 10000; windows of 1000)
  --profile P      participant profile of every process (default loopback_udp; shm: over /dev/shm)
TXT
}
out=out requests=10000 profile=loopback_udp
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --requests) requests="$2"; shift 2 ;;
    --profile) profile="$2"; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "tools/soak.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
cd "$(dirname "$0")/.."
[ -s "$out/bundle/manifest.json" ] || { echo "tools/soak.sh: no bundle in $out/bundle (run tools/main_job.sh or triprtd_offline all)" >&2; exit 2; }
mkdir -p "$out/logs"
status="$out/launch_status_soak.json"
shm_before=$(mktemp)
shm_after=$(mktemp)
trap 'rm -f "$shm_before" "$shm_after"' EXIT
# Fast DDS's segments and semaphores only: other programs' /dev/shm files are not this run's.
ls /dev/shm | sed -n "/fastrtps/p" | sort >"$shm_before"
rc=0
TRIPRTD_OUT="$out" TRIPRTD_LAUNCH_STATUS="$status" TRIPRTD_SOAK_REQUESTS="$requests" TRIPRTD_SOAK_PROFILE="$profile" \
  ./build/tools/launch/triprtd_launch deploy/system/soak.yaml --bundle "$out/bundle" --status-file "$status" \
  --log-dir "$out/logs" || rc=$?
ls /dev/shm | sed -n "/fastrtps/p" | sort >"$shm_after"
leaked=$(comm -13 "$shm_before" "$shm_after" || true)
for pid in $(jq -r '.processes[].pid' "$status"); do
  if kill -0 "$pid" 2>/dev/null; then echo "soak: process $pid still running" >&2; rc=1; fi
done
if [ -n "$leaked" ]; then
  echo "soak: /dev/shm files left behind: $leaked" >&2
  rc=1
else
  echo "soak: no /dev/shm file left behind (profile $profile)"
fi
jq -c '.soak | {p99_first_us, p99_last_us, p99_last_over_first, rss_growth_max_pct, rss_growth_max_instance, failures}' \
  "$out/report_soak/latency.json" 2>/dev/null || true
exit "$rc"
