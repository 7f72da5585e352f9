#!/usr/bin/env bash
# Conformance: recordings from triprtd::mcap must open in the reference implementation.
#   run_node_check.sh SAMPLE_WRITER CHECKER_DIR OUT_DIR
# Exits 77 (ctest SKIP_RETURN_CODE) only when node or the checker's node_modules is missing.
set -euo pipefail
writer=$1
checker_dir=$2
out=$3
if ! command -v node >/dev/null 2>&1; then
  echo "SKIP: node is not installed (needed for tools/mcap_check; tools/install_deps.sh sets it up when node/npm exist)"
  exit 77
fi
if [ ! -d "$checker_dir/node_modules/@mcap/core" ] || [ ! -d "$checker_dir/node_modules/fzstd" ]; then
  echo "SKIP: $checker_dir/node_modules is missing (run: npm ci --prefix tools/mcap_check)"
  exit 77
fi
rm -rf "$out"
mkdir -p "$out"
"$writer" "$out"
node "$checker_dir/mcap_check.mjs" --expect "$out/expected.json" "$out"/*.mcap
