#!/bin/bash
# Held-out humans stay held out (issue 18, DESIGN.md §7): the code that builds the library,
# fits the trajectories, labels the target sets and builds the reachable sets — libs/stumble's
# library and fits, libs/targetset, libs/reach, libs/config, libs/bundle, tools/offline — never
# names a held-out human: not the header stumble/human_variant.h, not HumanVariant or
# WithHuman, not the ToeCatchConfig fields only a variant sets (reaction_delay,
# final_hip_offset, final_knee_offset). So the labelling cannot see them, whatever the config.
# Usage: held_out_test.sh [SOURCE_ROOT]   (default: the tree this script is in)
#        held_out_test.sh --self-test     (shows that a violation is caught)
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
pattern='human_variant\.h|HumanVariant|WithHuman|HeldOut|reaction_delay|final_hip_offset|final_knee_offset'

check_tree() {
  local root=$1 violations=0 files=0
  local -a offline=(libs/stumble/src/recovery_library.cc libs/stumble/src/stumble_fits.cc
                    libs/stumble/src/trajectory_fit.cc libs/stumble/src/stumble_io.cc
                    libs/stumble/include/triprtd/stumble/recovery_library.h
                    libs/stumble/include/triprtd/stumble/stumble_fits.h
                    libs/targetset libs/reach libs/config libs/bundle tools/offline)
  for path in "${offline[@]}"; do
    [[ -e $root/$path ]] || { echo "MISSING $path (update held_out_test.sh)"; violations=$((violations + 1)); continue; }
    while IFS= read -r file; do
      files=$((files + 1))
      while IFS= read -r hit; do
        echo "VIOLATION ${file#"$root"/}:$hit"
        violations=$((violations + 1))
      done < <(grep -nE "$pattern" "$file")
    done < <(find "$root/$path" -type f \( -name '*.cc' -o -name '*.h' \))
  done
  echo "held-out humans: $files offline files checked, $violations violations"
  ((violations == 0))
}

if [[ ${1:-} == --self-test ]]; then
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  root=$(cd "$here/../.." && pwd)
  for path in libs/stumble libs/targetset libs/reach libs/config libs/bundle tools/offline; do
    mkdir -p "$work/$(dirname "$path")"
    cp -r "$root/$path" "$work/$path"
  done
  check_tree "$work" >/dev/null || { echo "self-test: the clean copy failed"; exit 1; }
  echo '#include "triprtd/stumble/human_variant.h"' >> "$work/libs/targetset/src/target_set.cc"
  report=$(check_tree "$work")
  if grep -q "VIOLATION libs/targetset/src/target_set.cc" <<< "$report"; then
    echo "self-test: a held-out human in the labelling is caught"
    exit 0
  fi
  echo "self-test: the violation was not caught"
  exit 1
fi
check_tree "${1:-$(cd "$here/../.." && pwd)}"
