#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang 16 into build-fuzz/ and runs each on its
# corpus for a share of a total time, then prints a table per target (runs, exec/s, coverage,
# corpus size, crashes) and writes out/fuzz/report.{json,md}. Exits non-zero if any target
# crashed, leaked, timed out, ran out of memory or did not run. See --help.
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$(pwd)"

usage() {
  cat <<'EOF'
usage: tools/fuzz.sh [options]

Builds every fuzz target (cmake -DTRIPRTD_FUZZ=ON, clang++-16, ASan+UBSan) and runs them one
after another; the total time is split evenly across the targets.

  --total-seconds N   total fuzzing time over all targets (default 600)
  --targets A,B       only these targets (names as in the table, e.g. mcap_reader,topic_Health)
  --smoke             CI pass: each target runs --smoke-runs inputs (at most 10 s, -seed=1),
                      on a scratch copy of its seeds; report in <build-dir>/smoke unless --out
  --smoke-runs N      inputs per target with --smoke (default 2000)
  --build-dir DIR     build tree (default build-fuzz)
  --out DIR           report, logs and crash artifacts (default out/fuzz)
  --no-build          run what is already built in --build-dir
  --no-install        never install clang-16; exit 77 (ctest: skipped) if it is missing
  --list              print the targets and exit
  -h, --help          this text

Per run: -max_len from tests/fuzz/CMakeLists.txt (config YAML 8 KiB, bundle JSON and MCAP
64 KiB, CDR samples 1 KiB), -timeout=10 (s per input), -rss_limit_mb=2048 and
-malloc_limit_mb=2048. Corpora accumulate in <build-dir>/corpus/<target> (seeded from
tests/fixtures and the generated seeds); crashes are saved as <out>/artifacts/<target>/crash-*.
Reproduce one with: <build-dir>/tests/fuzz/<target>_fuzz <artifact>
EOF
}

total_seconds=600
targets_filter=""
smoke=0
smoke_runs=2000
build_dir="build-fuzz"
out_dir=""
do_build=1
do_install=1
list_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --total-seconds) total_seconds="$2"; shift 2 ;;
    --targets) targets_filter="$2"; shift 2 ;;
    --smoke) smoke=1; shift ;;
    --smoke-runs) smoke_runs="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --out) out_dir="$2"; shift 2 ;;
    --no-build) do_build=0; shift ;;
    --no-install) do_install=0; shift ;;
    --list) list_only=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "fuzz.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [ -z "$out_dir" ]; then
  if [ "$smoke" = 1 ]; then out_dir="$build_dir/smoke"; else out_dir="out/fuzz"; fi
fi

# ---- toolchain: clang 16 (Debian 12's clang 14 cannot compile libstdc++ 12's <expected>) ----
clang_packages=(clang-16 libclang-rt-16-dev libfuzzer-16-dev)
missing=()
for p in "${clang_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$do_install" = 0 ]; then
    echo "SKIP: ${missing[*]} not installed (tools/install_deps.sh installs them)"
    exit 77
  fi
  echo "fuzz.sh: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# ---- build ----
if [ "$do_build" = 1 ]; then
  start=$(date +%s)
  # The compiler only for a new tree: naming it again by another path makes CMake drop the cache.
  compiler=()
  if [ ! -f "$build_dir/CMakeCache.txt" ]; then compiler=(-DCMAKE_CXX_COMPILER=clang++-16); fi
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${compiler[@]}" \
    -DTRIPRTD_FUZZ=ON -DTRIPRTD_BUILD_TESTS=OFF -DTRIPRTD_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$build_dir" -j "${TRIPRTD_JOBS:-2}" --target triprtd_fuzzers
  echo "fuzz.sh: build took $(( $(date +%s) - start )) s"
fi
manifest="$build_dir/tests/fuzz/fuzz_targets.txt"
if [ ! -f "$manifest" ]; then
  echo "fuzz.sh: $manifest missing (build first, without --no-build)" >&2
  exit 2
fi

names=() bins=() max_lens=() seeds=()
while read -r name bin max_len seed_list; do
  [ -n "$name" ] || continue
  if [ -n "$targets_filter" ] && [[ ",$targets_filter," != *",$name,"* ]]; then continue; fi
  names+=("$name"); bins+=("$bin"); max_lens+=("$max_len"); seeds+=("$seed_list")
done < "$manifest"
if [ "$list_only" = 1 ]; then printf '%s\n' "${names[@]}"; exit 0; fi
n=${#names[@]}
if [ "$n" -eq 0 ]; then echo "fuzz.sh: no targets match '$targets_filter'" >&2; exit 2; fi

per_target=$(( total_seconds / n ))
if [ "$smoke" = 0 ] && [ "$per_target" -lt 1 ]; then per_target=1; fi
mkdir -p "$out_dir/logs" "$out_dir/artifacts"
# Reports go to the log; halt on the first UB report (the targets are built without recovery).
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export TRIPRTD_SOURCE_DIR="$repo"
# The file loaders' targets write each input to a scratch file: in memory where possible.
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi

if [ "$smoke" = 1 ]; then
  echo "fuzz.sh: smoke pass, $n targets, $smoke_runs inputs each (at most 10 s)"
else
  echo "fuzz.sh: $n targets, ${per_target} s each (${total_seconds} s in total)"
fi

rows=()
failed=0
run_start=$(date +%s)
for i in "${!names[@]}"; do
  name=${names[$i]}
  log="$out_dir/logs/$name.log"
  artifacts="$out_dir/artifacts/$name"
  mkdir -p "$artifacts"
  if [ "$smoke" = 1 ]; then
    corpus="$(mktemp -d)"
    limit=(-runs="$smoke_runs" -max_total_time=10 -seed=1)  # the same inputs every CI run
  else
    corpus="$build_dir/corpus/$name"
    limit=(-max_total_time="$per_target")
  fi
  mkdir -p "$corpus"
  IFS=',' read -r -a seed_paths <<< "${seeds[$i]}"
  for s in "${seed_paths[@]}"; do
    if [ -d "$s" ]; then cp -n "$s"/* "$corpus"/ 2>/dev/null || true
    elif [ -f "$s" ]; then cp -n "$s" "$corpus"/
    else echo "fuzz.sh: $name: seed $s missing" >&2; fi
  done
  printf '[%2d/%d] %-24s ' "$((i + 1))" "$n" "$name"
  t0=$(date +%s)
  # Its own TMPDIR, so that scratch files it leaves behind are found (and then removed).
  scratch=$(mktemp -d "${TMPDIR:-/tmp}/triprtd_fuzz_target.XXXXXX")
  set +e
  # -error_exitcode/-timeout_exitcode: libFuzzer's default 77 would read as "skipped" in ctest.
  TMPDIR="$scratch" "${bins[$i]}" "${limit[@]}" -max_len="${max_lens[$i]}" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=2048 -error_exitcode=1 -timeout_exitcode=3 -print_final_stats=1 \
    -close_fd_mask=1 -artifact_prefix="$artifacts/" "$corpus" > "$log" 2>&1
  rc=$?
  set -e
  secs=$(( $(date +%s) - t0 ))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  execs=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  # libFuzzer's average is whole runs per whole second: 0 for a run shorter than a second.
  if [ "${execs:-0}" = 0 ] && [ -n "$runs" ]; then execs=$(( runs / (secs > 0 ? secs : 1) )); fi
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | awk '{print $2}')
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | awk '{print $2}')
  corpus_size=$(find "$corpus" -type f | wc -l)
  crashes=$(find "$artifacts" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) \
    -newermt "@$t0" | wc -l)
  status=ok
  if [ "$rc" -ne 0 ] || [ "$crashes" -gt 0 ] || [ -z "$runs" ]; then
    status="FAIL (exit $rc)"
    failed=1
    [ "$crashes" -gt 0 ] || crashes=1
  fi
  left=$(ls -A "$scratch")
  rm -rf "$scratch"
  if [ -n "$left" ]; then
    status="FAIL (left scratch files behind: $(echo $left))"
    failed=1
  fi
  printf '%s\n' "$status: ${runs:-0} runs, ${execs:-0}/s, cov ${cov:-0}, corpus $corpus_size, ${secs} s"
  if [ "$status" != ok ]; then
    grep -m 5 -E 'ERROR|SUMMARY|runtime error|terminate called|deadly signal|Test unit written' "$log" | sed 's/^/    /' || true
  fi
  rows+=("$name|$secs|${runs:-0}|${execs:-0}|${cov:-0}|${ft:-0}|$corpus_size|$crashes|${rss:-0}|$status")
  if [ "$smoke" = 1 ]; then rm -rf "$corpus"; fi
done
wall=$(( $(date +%s) - run_start ))

# ---- table and report ----
md="$out_dir/report.md"
json="$out_dir/report.json"
{
  echo "# Fuzzing report"
  echo
  echo "$(date -u +%Y-%m-%dT%H:%M:%SZ), commit $(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)," \
       "clang $(clang++-16 -dumpversion 2>/dev/null || echo '?'), $n targets, ${wall} s of fuzzing" \
       "$([ "$smoke" = 1 ] && echo "(smoke: $smoke_runs inputs each)" || echo "(${per_target} s each)")."
  echo
  echo "| target | s | runs | exec/s | cov | ft | corpus | crashes | peak RSS MB | status |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"
  for r in "${rows[@]}"; do echo "| ${r//|/ | } |"; done
} > "$md"
{
  echo "{"
  echo "  \"date\": \"$(date -u +%Y-%m-%dT%H:%M:%SZ)\", \"seconds\": $wall, \"smoke\": $([ "$smoke" = 1 ] && echo true || echo false),"
  echo "  \"targets\": ["
  for j in "${!rows[@]}"; do
    IFS='|' read -r name secs runs execs cov ft corpus crashes rss status <<< "${rows[$j]}"
    sep=","; [ "$j" -eq $(( ${#rows[@]} - 1 )) ] && sep=""
    echo "    {\"name\": \"$name\", \"seconds\": $secs, \"runs\": $runs, \"exec_per_s\": $execs, \"cov\": $cov, \"ft\": $ft, \"corpus\": $corpus, \"crashes\": $crashes, \"peak_rss_mb\": $rss, \"status\": \"$status\"}$sep"
  done
  echo "  ]"
  echo "}"
} > "$json"
echo
column -t -s '|' <(printf 'target|s|runs|exec/s|cov|ft|corpus|crashes|rss_mb|status\n'; printf '%s\n' "${rows[@]}")
echo
echo "fuzz.sh: ${wall} s; report $md, $json; logs $out_dir/logs"
if [ "$failed" = 1 ]; then
  echo "fuzz.sh: FAILED: see the logs and $out_dir/artifacts" >&2
  exit 1
fi
