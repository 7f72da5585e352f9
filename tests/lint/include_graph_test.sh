#!/bin/bash
# The include graph (STYLE.md, issue 20): a library includes only its own headers and those of
# the libraries it links (libs/<lib>/CMakeLists.txt, transitively), so no library includes
# services/ or tools/; no service includes a header of tools/.
# Usage: include_graph_test.sh [SOURCE_ROOT]   (default: the tree this script is in)
#        include_graph_test.sh --self-test     (shows that each rule catches a violation)
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)

check_tree() {
  local root=$1 violations=0
  declare -A deps
  for dir in "$root"/libs/*/; do
    local lib; lib=$(basename "$dir")
    [[ -f $dir/CMakeLists.txt ]] || continue
    deps[$lib]=$(grep -o 'triprtd::[a-z_]*' "$dir/CMakeLists.txt" | sed 's/triprtd:://' | sort -u | tr '\n' ' ')
  done
  # The libraries a library may include: itself and its dependencies' closure.
  closure() {
    local -A seen=()
    local todo=("$1") next
    while ((${#todo[@]})); do
      next=${todo[0]}; todo=("${todo[@]:1}")
      [[ -n ${seen[$next]:-} ]] && continue
      seen[$next]=1
      for d in ${deps[$next]:-}; do todo+=("$d"); done
    done
    echo "${!seen[@]}"
  }
  for lib in "${!deps[@]}"; do
    local allowed; allowed=" $(closure "$lib") "
    while IFS= read -r hit; do
      local file=${hit%%:*} rest=${hit#*:} line target
      line=${rest%%:*}
      target=$(sed -E 's/.*#include "([^"]+)".*/\1/' <<< "$rest")
      if [[ $target == triprtd/* ]]; then
        local used; used=$(cut -d/ -f2 <<< "$target")
        if [[ $allowed != *" $used "* ]]; then
          echo "VIOLATION ${file#"$root"/}:$line includes $target: libs/$lib does not link triprtd::$used (it links: ${deps[$lib]:-nothing})"
          violations=$((violations + 1))
        fi
      elif [[ ! -f $root/libs/$lib/src/$target && ! -f $(dirname "$file")/$target ]]; then
        echo "VIOLATION ${file#"$root"/}:$line includes \"$target\", which is not a header of libs/$lib"
        violations=$((violations + 1))
      fi
    done < <(grep -rnE '^\s*#\s*include "' "$root/libs/$lib" --include='*.h' --include='*.cc' | sed -E 's/^([^:]+):([0-9]+):/\1:\2:/')
  done
  # Services: nothing from tools/ (a header found under tools/ and not under services/ or libs/).
  while IFS= read -r hit; do
    local file=${hit%%:*} rest=${hit#*:} line target
    line=${rest%%:*}
    target=$(sed -E 's/.*#include "([^"]+)".*/\1/' <<< "$rest")
    [[ $target == triprtd/* ]] && continue
    if compgen -G "$root/tools/*/$target" > /dev/null || [[ -f $root/tools/$target ]]; then
      if ! compgen -G "$root/services/*/$target" > /dev/null && [[ ! -f $root/services/$target ]]; then
        echo "VIOLATION ${file#"$root"/}:$line includes \"$target\" from tools/: services do not depend on tools"
        violations=$((violations + 1))
      fi
    fi
  done < <(grep -rnE '^\s*#\s*include "' "$root/services" --include='*.h' --include='*.cc')
  # And no service links a tools target.
  while IFS= read -r hit; do
    echo "VIOLATION ${hit#"$root"/}: a service links a tools/ target"
    violations=$((violations + 1))
  done < <(grep -rnE 'triprtd_(offline|simulate|experiment|launch|replay)_[a-z_]*' "$root/services" --include=CMakeLists.txt)
  ((violations == 0))
}

if [[ ${1:-} == --self-test ]]; then
  tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  mk() { mkdir -p "$(dirname "$tmp/$1")"; printf '%s\n' "$2" > "$tmp/$1"; }
  mk libs/low/CMakeLists.txt 'triprtd_cc_library(NAME low SRCS src/a.cc)'
  mk libs/low/src/a.cc '#include "triprtd/low/a.h"'
  mk libs/high/CMakeLists.txt 'triprtd_cc_library(NAME high SRCS src/b.cc DEPS triprtd::low)'
  mk libs/high/src/b.cc '#include "triprtd/low/a.h"'
  mk services/s/CMakeLists.txt 'add_library(s a.cc)'
  mk services/s/a.cc '#include "triprtd/high/b.h"'
  mk tools/t/tool.h '#pragma once'
  check_tree "$tmp" > /dev/null || { echo "FAIL: a clean tree was refused"; exit 1; }
  declare -A bad=(
    [upward]='libs/low/src/a.cc|#include "triprtd/high/b.h"'
    [lib_includes_service]='libs/low/src/a.cc|#include "a_service.h"'
    [service_includes_tool]='services/s/a.cc|#include "tool.h"'
    [service_links_tool]='services/s/CMakeLists.txt|target_link_libraries(s triprtd_offline_support)'
  )
  for name in "${!bad[@]}"; do
    rm -rf "$tmp.case" && cp -r "$tmp" "$tmp.case"
    entry=${bad[$name]}
    printf '%s\n' "${entry#*|}" >> "$tmp.case/${entry%%|*}"
    if out=$(check_tree "$tmp.case"); then
      echo "FAIL: $name was not caught"; rm -rf "$tmp.case"; exit 1
    fi
    echo "caught $name: $out"
    rm -rf "$tmp.case"
  done
  echo "PASS: each rule catches its violation"
  exit 0
fi

root=${1:-$(cd "$here/../.." && pwd)}
if ! out=$(check_tree "$root"); then
  echo "$out"
  echo "FAIL: $(grep -c '^VIOLATION' <<< "$out") include-graph violations"
  exit 1
fi
echo "PASS: libraries include only what they link; services include nothing from tools/"
