#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds (warnings are errors under CI=true),
# and runs every test through ctest. Benchmarks are separate (see README).
set -euo pipefail
cd "$(dirname "$0")/.."

bash tools/install_deps.sh
bash tools/build.sh
ctest --test-dir build --output-on-failure -j 2 "$@"
