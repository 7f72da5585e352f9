#!/usr/bin/env bash
# report.html: one self-contained page per report — the report's Markdown (the paper-comparison
# table first) and its figures embedded, rendered by pandoc (Debian's package) from the files the
# experiment and the benches already write; no figure is drawn here. Two kinds of page:
#   in-process  REPORT/report.md, REPORT/scenarios.md; Fig. 2a (BUNDLE/plots/targetsets), Fig. 2b
#               (the reachable sets), Fig. 3 (stick figures, trip and joint-angle plots, the
#               animations) for TRIP-RTD and the nominal knee, the robustness landings
#   dds         REPORT/report.md, REPORT/latency.md and latency_table/latency_table.md when
#               present, the latency histograms (tools/plot/latency_histogram.gp, from the
#               latency bench's latency_rounds.json), links to the recordings
# Writes REPORT/report.html (or --out FILE) and says which figures it found.
#   tools/experiment/report_html.sh in-process|dds --report DIR [--bundle DIR]
#       [--recordings DIR] [--out FILE]
set -euo pipefail
usage() {
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
  cat <<'USAGE'
Options:
  --report DIR      the report folder (required; out/report or out/report_dds)
  --bundle DIR      the bundle whose target-set plots are Fig. 2a (in-process; default out/bundle)
  --recordings DIR  recordings to link (dds; default out/recordings)
  --out FILE        the page (default REPORT/report.html)
USAGE
}
kind="" report="" bundle=out/bundle recordings=out/recordings out=""
while [ $# -gt 0 ]; do
  case "$1" in
    in-process|dds) kind="$1"; shift ;;
    --report) report="$2"; shift 2 ;;
    --bundle) bundle="$2"; shift 2 ;;
    --recordings) recordings="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "report_html.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
die() { echo "report_html.sh: $*" >&2; exit 2; }
[ -n "$kind" ] || die "say which page: in-process or dds (see --help)"
[ -n "$report" ] || die "--report DIR is required"
[ -s "$report/report.md" ] || die "--report: no report.md in '$report' (run the experiment first)"
command -v pandoc > /dev/null || die "pandoc is missing (tools/install_deps.sh installs it)"
plots_dir="$(cd "$(dirname "$0")/../plot" && pwd)"
report="$(cd "$report" && pwd)"
[ -n "$out" ] || out="$report/report.html"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
page="$work/page.md"
figures=0

# A figure when its file exists (absolute path: pandoc embeds it), else a line saying so.
figure() {
  local file=$1 caption=$2
  if [ -s "$file" ]; then
    printf '![%s](%s)\n\n' "$caption" "$file" >> "$page"
    figures=$((figures + 1))
  else
    printf '*%s: not in this run (%s).*\n\n' "$caption" "${file#"$PWD"/}" >> "$page"
  fi
}
# A Markdown file's content, its first heading demoted when it is not the page's first part.
section() {
  local file=$1 demote=$2
  [ -s "$file" ] || return 0
  if [ "$demote" = 1 ]; then sed 's/^#/##/' "$file" >> "$page"; else cat "$file" >> "$page"; fi
  printf '\n\n' >> "$page"
}

if [ "$kind" = in-process ]; then
  title="TRIP-RTD experiment (in process)"
  section "$report/report.md" 0
  section "$report/scenarios.md" 1
  printf '## Figures\n\n' >> "$page"
  printf '### Fig. 2a: target sets X_T, one per step length\n\n' >> "$page"
  shopt -s nullglob
  targetsets=("$bundle"/plots/targetsets/targetset_*.png)
  shopt -u nullglob
  if [ ${#targetsets[@]} -eq 0 ]; then
    figure "$bundle/plots/targetsets/targetset_00.png" "Fig. 2a, X_T"
  fi
  # One paragraph of small panels (report.css lays them out three to a row).
  for f in "${targetsets[@]}"; do
    n="${f##*targetset_}"
    printf '![Fig. 2a, X_T of step length %s](%s) ' "${n%.png}" "$(cd "$(dirname "$f")" && pwd)/$(basename "$f")" >> "$page"
    figures=$((figures + 1))
  done
  printf '\n\n' >> "$page"
  printf '### Fig. 2b: reachable sets X_R and where the trials land\n\n' >> "$page"
  figure "$report/plots/fig2b_reachable_sets.png" "Fig. 2b, X_R(k_p*; K_h) inside X_T"
  printf '### Safety over the whole step: the swing foot above the ground and the obstacle\n\n' >> "$page"
  figure "$report/plots/swing_clearance.png" "The swing foot's height reachable set over the step, with the ground and the obstacle"
  for who in trip_rtd nominal; do
    label=$([ "$who" = trip_rtd ] && echo "TRIP-RTD's knee" || echo "the nominal knee")
    printf '### Fig. 3: the trip with %s\n\n' "$label" >> "$page"
    d="$report/plots/fig3_$who"
    figure "$d/stick_figure.png" "Fig. 3, stick figures, $label"
    figure "$d/stick_figure.gif" "Fig. 3, animation, $label"
    figure "$d/trip.png" "Fig. 3, toe force and trunk pitch, $label"
    figure "$d/joint_angles.png" "Fig. 3, joint angles, $label"
  done
  printf '### Robustness: landings off nominal\n\n' >> "$page"
  figure "$report/plots/robustness_landings.png" "Robustness, landings of perturbed onsets and held-out humans"
else
  title="TRIP-RTD experiment over the DDS deployment"
  section "$report/report.md" 0
  section "$report/latency.md" 1
  section "$report/latency_table/latency_table.md" 1
  printf '## Figures\n\n' >> "$page"
  printf '### Latency: stumble event to knee command\n\n' >> "$page"
  rounds="$report/latency_rounds.json"
  if [ -s "$rounds" ] && command -v gnuplot > /dev/null; then
    for series in spaced back_to_back; do
      jq -r --arg s "$series" '.series[] | select(.what == $s) | .rounds[] | select(.e2e_us != null) | .e2e_us' \
        "$rounds" > "$work/$series.dat"
      [ -s "$work/$series.dat" ] || continue
      sort -n "$work/$series.dat" -o "$work/$series.dat"
      count=$(wc -l < "$work/$series.dat")
      median=$(sed -n "$((count / 2 + 1))p" "$work/$series.dat")
      p99=$(sed -n "$(((99 * (count - 1)) / 100 + 1))p" "$work/$series.dat")
      gnuplot -e "dir='$plots_dir/'; data='$work/$series.dat'; out='$work/latency_$series.png'; series='$series'; median=$median; p99=$p99" \
        "$plots_dir/latency_histogram.gp" 2> "$work/gnuplot.log" ||
        { cat "$work/gnuplot.log" >&2; die "gnuplot failed on the latency histogram"; }
      figure "$work/latency_$series.png" "Latency histogram, $series rounds"
    done
  else
    figure "$rounds" "Latency histograms (the latency bench's rounds file)"
  fi
  printf '## Recordings\n\n' >> "$page"
  shopt -s nullglob
  mcaps=("$recordings"/*.mcap)
  shopt -u nullglob
  if [ ${#mcaps[@]} -eq 0 ]; then
    printf '*No recording in %s.*\n\n' "$recordings" >> "$page"
  fi
  for f in "${mcaps[@]}"; do
    abs="$(cd "$(dirname "$f")" && pwd)/$(basename "$f")"
    printf -- '- [%s](file://%s) (%s bytes; open in Foxglove or `mcap info`)\n' "$(basename "$f")" "$abs" \
      "$(stat -c %s "$f")" >> "$page"
  done
  if [ ${#mcaps[@]} -gt 0 ]; then
    layout="$(cd "$(dirname "$0")/../.." && pwd)/deploy/foxglove/triprtd.json"
    printf '\nIn Foxglove (*Open local file*), import the layout [triprtd.json](file://%s): the walker as a stick figure with the obstacle (WalkerScene), the knee'"'"'s reference, angle and torque and the trunk pitch (WalkerPlot), the planning rounds'"'"' KneeCommand and PlanResult. A running deployment is watched live the same way through `triprtd_foxglove_bridge` (README, "See a trial in Foxglove").\n' \
      "$layout" >> "$page"
  fi
  printf '\n' >> "$page"
fi

mkdir -p "$(dirname "$out")"
pandoc --from gfm --to html5 --standalone --self-contained --wrap=none --metadata pagetitle="$title" \
  --css "$plots_dir/report.css" --resource-path "$work:$report" "$page" -o "$out.tmp" 2> "$work/pandoc.log" ||
  { cat "$work/pandoc.log" >&2; die "pandoc failed"; }
mv "$out.tmp" "$out"
echo "report_html: $out ($figures figures embedded, $(stat -c %s "$out") bytes)"
