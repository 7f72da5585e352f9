#!/usr/bin/env bash
# Builds TRIP-RTD with g++ and -fsanitize=address,undefined (-fno-sanitize-recover=undefined,
# -fno-omit-frame-pointer) into build-asan/ and runs its tests there. See --help.
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$(pwd)"

usage() {
  cat <<'EOF'
usage: tools/sanitize.sh [options] [-- extra ctest arguments]

Configures build-asan/ (g++, Release, -DTRIPRTD_SANITIZE=address,undefined, no benchmarks),
builds everything and runs ctest there with the sanitizer options and the suppressions in
tests/sanitizers/ (each says why; only for system libraries built without ASan).

  --build-dir DIR   build tree (default build-asan)
  --sanitize LIST   -fsanitize list (default address,undefined)
  --all             every test, including the multi-process system/replay tests
                    (default: ctest -LE 'system|replay|fuzz', see below)
  --no-build        run the tests of what is already built
  -j N              ctest parallelism (default 2)
  -h, --help        this text

By default the labels `system` and `replay` (whole deployments under the launcher: ten
planner workers, lockstep co-simulation and real-time latency limits, which ASan's 2-3x
slowdown turns into timeouts, not findings) and `fuzz` are left out; every unit test, the
in-process service tests and the CLI tests run.
EOF
}

build_dir="build-asan"
sanitize="address,undefined"
all=0
do_build=1
jobs=2
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift 2 ;;
    --sanitize) sanitize="$2"; shift 2 ;;
    --all) all=1; shift ;;
    --no-build) do_build=0; shift ;;
    -j) jobs="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "sanitize.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

if [ "$do_build" = 1 ]; then
  start=$(date +%s)
  # The compiler only for a new tree: naming it again (even the same one by another path) makes
  # CMake drop the cache, and every object is rebuilt.
  compiler=()
  if [ ! -f "$build_dir/CMakeCache.txt" ]; then compiler=(-DCMAKE_CXX_COMPILER=g++); fi
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${compiler[@]}" \
    -DTRIPRTD_SANITIZE="$sanitize" -DTRIPRTD_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$build_dir" -j "${TRIPRTD_JOBS:-2}"
  echo "sanitize.sh: build took $(( $(date +%s) - start )) s"
fi

supp="$repo/tests/sanitizers"
# new_delete_type_mismatch=0: Fast DDS 2.9.1 itself deletes its statistics reader/writer
# implementations (allocated 64 bytes as StatisticsReaderImpl/StatisticsWriterImpl in
# RTPSReader/RTPSWriter's constructor) through a base type of 56 bytes in ~RTPSReader and
# ~RTPSWriter: every test that destroys a DDS reader or writer aborted there (53 of them), all
# in libfastrtps.so. ASan's suppression files cannot name that check, so it is off for the run
# (tests/sanitizers/README.md). Everything else stays on: leaks (with lsan.supp), ODR,
# initialisation order, and UBSan halts on the first report.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:check_initialization_order=1:new_delete_type_mismatch=0}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$supp/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp}"

filter=()
if [ "$all" = 0 ]; then filter=(-LE 'system|replay|fuzz'); fi
start=$(date +%s)
set +e
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" "${filter[@]}" "${extra[@]}"
rc=$?
set -e
echo "sanitize.sh: ctest took $(( $(date +%s) - start )) s (exit $rc); ASAN_OPTIONS=$ASAN_OPTIONS"
exit "$rc"
