#!/usr/bin/env bash
# Configures and builds TRIP-RTD into build/ (Release, Ninja, -j2 for the 2-core machines).
# Warnings are errors when CI=true. Extra arguments go to the CMake configure step;
# TRIPRTD_BUILD_TARGET builds one target instead of all (the main job: triprtd_main_job).
set -euo pipefail
cd "$(dirname "$0")/.."

werror=OFF
if [ "${CI:-}" = "true" ]; then werror=ON; fi
jobs="${TRIPRTD_JOBS:-2}"

export NINJA_STATUS="${NINJA_STATUS:-[%f/%t, %es] }"  # done/total and elapsed on every line
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DTRIPRTD_WERROR="$werror" "$@"
cmake --build build -j "$jobs" ${TRIPRTD_BUILD_TARGET:+--target "$TRIPRTD_BUILD_TARGET"}
