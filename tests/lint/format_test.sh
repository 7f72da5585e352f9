#!/bin/bash
# The tree is formatted (.clang-format at the root, clang-format 16 as tools/install_deps.sh
# installs it): every .h/.cc of libs, services, tools, tests and idl, fixtures aside.
# Usage: format_test.sh [SOURCE_ROOT]   lists each misformatted file with clang-format's first
#                                       complaint, and fails
#        format_test.sh --self-test     shows that a misformatted file fails the check
# Fix a tree with: clang-format-16 -i $(git ls-files '*.h' '*.cc')
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
format=${CLANG_FORMAT:-clang-format-16}
if ! command -v "$format" > /dev/null; then
  echo "$format not found (tools/install_deps.sh installs it)"
  [[ ${CI:-} == true ]] && exit 1
  exit 77
fi

check_tree() {
  local root=$1 bad=0
  while IFS= read -r -d '' file; do
    if ! out=$("$format" --style=file:"$root/.clang-format" --dry-run --Werror "$file" 2>&1); then
      echo "MISFORMATTED ${file#"$root"/}: $(grep -m1 'error:' <<< "$out" | sed 's/^[^ ]* //')"
      bad=$((bad + 1))
    fi
  done < <(find "$root"/libs "$root"/services "$root"/tools "$root"/tests "$root"/idl \
             \( -path '*/fixtures' -o -path '*/node_modules' \) -prune -o \
             \( -name '*.h' -o -name '*.cc' \) -print0 2> /dev/null)
  ((bad == 0))
}

if [[ ${1:-} == --self-test ]]; then
  tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  root=$(cd "$here/../.." && pwd)
  mkdir -p "$tmp/libs/demo"
  cp "$root/.clang-format" "$tmp/"
  printf 'int Add(int a, int b) { return a + b; }\n' > "$tmp/libs/demo/ok.cc"
  check_tree "$tmp" || { echo "FAIL: a formatted file was refused"; exit 1; }
  printf 'int  Add(int a,int b){\nreturn a+b;}\n' > "$tmp/libs/demo/bad.cc"
  if out=$(check_tree "$tmp"); then echo "FAIL: a misformatted file passed"; exit 1; fi
  echo "caught: $out"
  echo "PASS: a misformatted file fails the check"
  exit 0
fi

root=${1:-$(cd "$here/../.." && pwd)}
if ! out=$(check_tree "$root"); then
  echo "$out"
  echo "FAIL: $(grep -c '^MISFORMATTED' <<< "$out") files are not formatted ($format -i FILE fixes one)"
  exit 1
fi
echo "PASS: every source file is formatted ($($format --version | head -1))"
