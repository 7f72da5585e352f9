#!/bin/bash
# The static checks (.clang-tidy at the root) on every translation unit of libs/ and services/
# in the build's compile_commands.json, with clang-tidy 16 (tools/install_deps.sh installs it):
# no finding. clang 16 takes C++23 as -std=c++2b and needs libstdc++ 12's <expected> told that
# it has concepts (as tools/fuzz.sh does).
# Usage: tidy_test.sh BUILD_DIR [SOURCE_ROOT]   (JOBS=N: parallel runs, default 2)
set -uo pipefail
build=$1
root=${2:-$(cd "$(dirname "$0")/../.." && pwd)}
tidy=${CLANG_TIDY:-clang-tidy-16}
if ! command -v "$tidy" > /dev/null; then
  echo "$tidy not found (tools/install_deps.sh installs it)"
  [[ ${CI:-} == true ]] && exit 1
  exit 77
fi
[[ -f $build/compile_commands.json ]] || { echo "FAIL: no $build/compile_commands.json"; exit 1; }
mapfile -t units < <(jq -r '.[].file' "$build/compile_commands.json" | grep -E "^$root/(libs|services)/" | sort -u)
((${#units[@]} > 0)) || { echo "FAIL: no translation unit of libs/ or services/ in the compile commands"; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
start=$(date +%s)
# Each unit under a time limit, retried once after a hang or a crash (tidy_unit.sh); a unit
# not checked to the end — killed, crashed, timed out, or the code did not compile — fails the
# test, never an empty log read as clean.
printf '%s\n' "${units[@]}" | xargs -P "${JOBS:-2}" -I{} sh "$(dirname "$0")/tidy_unit.sh" \
  "$tidy" "$build" {} "$out" "${TIDY_UNIT_TIMEOUT_S:-300}"
for note in retried_units degraded_units; do
  [[ -s $out/$note ]] && sed "s|^$root/|$note: |" "$out/$note"
done
if [[ -s $out/failed_units ]]; then
  sed "s|^$root/||" "$out/failed_units"
  echo "FAIL: $(wc -l < "$out/failed_units") translation units were not checked to the end"
  exit 1
fi
findings=$(cat "$out"/*.log | grep -E '^/.*: (warning|error): ' | sort -u)
n=$(grep -c . <<< "$findings")
echo "clang-tidy: ${#units[@]} translation units in $(( $(date +%s) - start )) s"
if ((n > 0)); then
  echo "$findings" | sed "s|^$root/||"
  echo "$findings" | sed -E 's/.*\[([^]]+)\]$/\1/' | sort | uniq -c | sort -rn
  echo "FAIL: $n clang-tidy findings"
  exit 1
fi
echo "PASS: no clang-tidy finding in libs/ and services/"
