#!/usr/bin/env bash
# The hot path before and after a change, in one run (issue 19): builds reach_bench and
# planner_bench of a base revision in a git worktree, then runs the base's and this tree's
# benches alternately (--rounds times each, so drift hits both alike) on the online hot path —
# one composition of X_R, one exact-path subproblem (compose + X_C + solve) and the sequential
# sweep of the 10 K_p of one K_h — and writes a table of medians, p99 and heap allocations per
# call with the after/before ratios. Figures per benchmark: the median over the rounds of each
# round's per-call median (and p99). The worktree and its build stay in $TMPDIR for reruns
# (remove: git worktree remove DIR). Run it alone on the machine (timings), from any folder.
#   tools/bench/hot_path_compare.sh --base REV [--rounds N] [--min-time S] [--out DIR]
set -euo pipefail
usage() {
  sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
  cat <<'USAGE'
Options:
  --base REV      the revision to compare with (a commit, tag or branch; required)
  --rounds N      alternated rounds per side (default 3)
  --min-time S    google-benchmark minimum time per benchmark [s] (default 2)
  --out DIR       output folder (default out/report_bench/hot_path)
USAGE
}
base='' rounds=3 min_time=2 out=out/report_bench/hot_path
while [ $# -gt 0 ]; do
  case "$1" in
    --base) base="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --min-time) min_time="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "hot_path_compare.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$base" ] || { echo "hot_path_compare.sh: --base REV is required (see --help)" >&2; exit 2; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "hot_path_compare.sh: --rounds: '$rounds' is not a positive integer" >&2; exit 2; }
[[ "$min_time" =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "hot_path_compare.sh: --min-time: '$min_time' is not a number of seconds" >&2; exit 2; }
cd "$(dirname "$0")/../.."
root=$PWD
git rev-parse --verify --quiet "$base^{commit}" > /dev/null ||
  { echo "hot_path_compare.sh: --base: '$base' is not a revision of this repository" >&2; exit 2; }
for b in reach_bench planner_bench; do
  [ -x "build/tests/bench/$b" ] || { echo "hot_path_compare.sh: missing build/tests/bench/$b (build first: tools/build.sh)" >&2; exit 2; }
done
mkdir -p "$out"
worktree="${TMPDIR:-/tmp}/triprtd_bench_base_$(git rev-parse --short "$base")"
if [ ! -d "$worktree" ]; then git worktree add --detach "$worktree" "$base" > /dev/null; fi
echo "[1/2] building the base's benches ($base) in $worktree"
cmake -S "$worktree" -B "$worktree/build" -G Ninja -DCMAKE_BUILD_TYPE=Release > "$out/base_configure.log" 2>&1 ||
  { echo "hot_path_compare.sh: configuring the base failed, see $out/base_configure.log" >&2; exit 1; }
cmake --build "$worktree/build" -j2 --target reach_bench planner_bench > "$out/base_build.log" 2>&1 ||
  { echo "hot_path_compare.sh: building the base failed, see $out/base_build.log" >&2; exit 1; }

filter='BM_ComposeHeelStrikeSet|BM_Subproblem_Exact|BM_SequentialSweep_Exact'
start=$SECONDS
echo "[2/2] $rounds alternated rounds (base, then this tree)"
for r in $(seq 1 "$rounds"); do
  for side in base after; do
    dir=$root/build
    [ "$side" = base ] && dir=$worktree/build
    for b in reach_bench planner_bench; do
      # The benches read their fixtures from the working directory: each side its own tree's.
      src=$root
      [ "$side" = base ] && src=$worktree
      (cd "$src" && "$dir/tests/bench/$b" --benchmark_filter="$filter" \
        --benchmark_min_time="$min_time" --benchmark_format=json) > "$out/$side.$b.$r.json" 2> "$out/$side.$b.$r.log" ||
        { echo "hot_path_compare.sh: $side $b failed, see $out/$side.$b.$r.log" >&2; exit 1; }
    done
    echo "  round $r/$rounds $side done (elapsed $((SECONDS - start)) s)"
  done
done

# One row per benchmark: medians over rounds of median_us, p99_us and allocations, both sides.
jq -s --arg base "$base ($(git rev-parse --short "$base"))" --argjson rounds "$rounds" --arg after "$(git rev-parse --short HEAD)$(git diff --quiet HEAD || echo ' + working tree')" '
  def med: sort | .[(length / 2 | floor)];
  [ .[] | .side as $side | .benchmarks[] | {side: $side, name: (.name | sub("/min_time:.*"; "")),
      median_us, p99_us, allocations: (.allocations // null)} ] as $rows
  | [ $rows | group_by(.name)[] | . as $g | {
        benchmark: $g[0].name,
        before: {median_us: ([$g[] | select(.side == "base") | .median_us] | med),
                 p99_us: ([$g[] | select(.side == "base") | .p99_us] | med),
                 allocations: ([$g[] | select(.side == "base") | .allocations] | med)},
        after: {median_us: ([$g[] | select(.side == "after") | .median_us] | med),
                p99_us: ([$g[] | select(.side == "after") | .p99_us] | med),
                allocations: ([$g[] | select(.side == "after") | .allocations] | med)} }
      | .ratio_median = (.after.median_us / .before.median_us)
      | .ratio_p99 = (.after.p99_us / .before.p99_us) ]
  | {base: $base, after: $after, rounds: $rounds, benchmarks: .}' \
  <(for f in "$out"/base.*.json; do jq '. + {side: "base"}' "$f"; done) \
  <(for f in "$out"/after.*.json; do jq '. + {side: "after"}' "$f"; done) > "$out/hot_path.json"
{
  echo "# The hot path before ($(jq -r .base "$out/hot_path.json")) and after ($(jq -r .after "$out/hot_path.json")), $rounds alternated rounds"
  echo
  echo "Per call, median over the rounds of each round's median and p99 [µs]; heap allocations per call."
  echo
  echo "| benchmark | before median / p99 [µs] | after median / p99 [µs] | after / before (median, p99) | allocations before → after |"
  echo "|---|---|---|---|---|"
  jq -r '.benchmarks[] | "| \(.benchmark) | \(.before.median_us * 10 | round / 10) / \(.before.p99_us * 10 | round / 10) | \(.after.median_us * 10 | round / 10) / \(.after.p99_us * 10 | round / 10) | \(.ratio_median * 100 | round / 100), \(.ratio_p99 * 100 | round / 100) | \(if .before.allocations == null then "–" else (.before.allocations * 10 | round / 10) end) → \(if .after.allocations == null then "–" else (.after.allocations * 10 | round / 10) end) |"' "$out/hot_path.json"
} > "$out/hot_path.md"
cat "$out/hot_path.md"
echo "wrote $out/hot_path.md and $out/hot_path.json"
