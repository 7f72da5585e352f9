#!/usr/bin/env bash
# The main job: installs what is missing, builds what it runs, creates the offline artifacts if
# absent, and runs the paper's experiment in one process and over the DDS deployment, printing
# the paper-comparison table first and writing the report and its pages.
#
# (1) The offline bundle out/bundle/ — gaits (Ipopt), stumbles, fits, target sets, reachable
# sets — each stage skipped when up to date. (2) The paper's experiment in one process (the
# subproblems in sequence, exact and Ipopt; plots) into out/report/, its table printed at once.
# (3) The same experiment through the multi-process DDS deployment (deploy/system/loopback.yaml:
# the planner workers, arbiter, human prediction, knee tracker, the simulator as driver in
# lockstep with the tracker; every decision compared with the in-process planner; the
# real-time mode at 0, 10, 50 and 100 ms added latency) into out/report_dds/, every topic
# recorded by the recorder into out/recordings/experiment.mcap. (4) The nominal RABBIT model
# walking under joint PD into out/simulate/. (5) report.html for both reports.
# The benchmark command, tools/bench/benchmarks.sh, run after this, builds and runs the rest:
# the other catch scenarios' chains and the three side by side (tools/experiment/scenarios.sh),
# the latency benchmarks (plain, floor, DDS Security), the soak, the bridge on/off comparison,
# and record and replay (the recording replayed and recorded again, the recorder's throughput
# and CPU overhead).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${TRIPRTD_OUT:-out}"

# A step that fails is named at once and in the final summary, and the job exits 1; the steps
# after it still run (what they report does not depend on it), except where it is an input.
failed=()
step() {
  local name=$1 rc=0
  shift
  "$@" || rc=$?
  if ((rc != 0)); then
    echo "main job: FAILED (exit $rc): $name"
    failed+=("$name")
  fi
  return 0
}
# Runs a command, printing only the lines of its standard output that match PATTERN (its
# errors go to standard error unfiltered); its exit status is the command's.
filtered() {
  local pattern=$1
  shift
  "$@" | { grep -E --line-buffered "$pattern" || true; }
  return "${PIPESTATUS[0]}"
}

job_start=$SECONDS
elapsed() { echo "$((SECONDS - job_start)) s"; }
echo "== 1/6 dependencies"
bash tools/install_deps.sh
echo "== 2/6 build: what the main job runs (the tests build with tools/run_tests.sh; elapsed $(elapsed))"
# The offline tool first: the gait library (Ipopt, one thread) is made while the rest builds
# (the build has the machine's cores; the gaits' times in gaits.md are then the shared
# machine's, their CPU times their own).
TRIPRTD_BUILD_TARGET=triprtd_offline bash tools/build.sh
mkdir -p "$out/logs"
offline_start=$(date +%s)  # the gaits start
./build/tools/offline/triprtd_offline gaits --config deploy/config/offline.yaml --bundle "$out/bundle" \
  > "$out/logs/gaits.log" 2>&1 &
gaits_pid=$!
trap '[[ -n $gaits_pid ]] && kill "$gaits_pid" 2> /dev/null; true' EXIT  # a failed build stops it
echo "gaits: started beside the build (progress: $out/logs/gaits.log)"
TRIPRTD_BUILD_TARGET=triprtd_main_job bash tools/build.sh
after_build=$(date +%s)
echo "== 3/6 offline artifacts: gaits, stumbles, fits, target sets, reachable sets (elapsed $(elapsed))"
gaits_rc=0
wait "$gaits_pid" || gaits_rc=$?
gaits_pid=""
cat "$out/logs/gaits.log"
((gaits_rc == 0)) || { echo "main job: FAILED (exit $gaits_rc): the gait library"; exit 1; }
for stage in stumbles fits targetsets reach; do
  ./build/tools/offline/triprtd_offline "$stage" --config deploy/config/offline.yaml --bundle "$out/bundle"
done  # every later step needs the bundle: a failure here ends the job (set -e)
echo "offline stages: $(( $(date +%s) - after_build )) s wall after the build (the gaits from $(( after_build - offline_start )) s before its end, beside it)"
echo "== 4/6 the paper's experiment, in process (10 step lengths x 10 K_h, 10 K_p subproblems each; elapsed $(elapsed))"
step "the experiment in process" filtered '^($|[^-]|-[^ ])' ./build/tools/experiment/triprtd_experiment --in-process \
  --config deploy/config/offline.yaml --bundle "$out/bundle" --out "$out/report"
# A side-by-side table from an earlier bundle would be stale (the benchmark command writes it).
if [ -f "$out/report/scenarios.md" ] && [ "$out/bundle/reach.json" -nt "$out/report/scenarios.md" ]; then
  rm -f "$out/report/scenarios.md"
fi
paper_table() { sed -n '/^| | ours | the paper |/,/^$/p' "$1" 2>/dev/null || true; }
echo "The paper's comparison ($out/report/report.md):"
paper_table "$out/report/report.md"
echo "== 5/6 the paper's experiment through the DDS deployment (on loopback, recorded; elapsed $(elapsed))"
export TRIPRTD_OUT="$out"
# The deployment's processes log into $out/logs; the driver's progress lines are shown here.
dds_experiment() {
  rm -f "$out/logs/simulator_0.log"
  ./build/tools/launch/triprtd_launch deploy/system/loopback.yaml --bundle "$out/bundle" \
    --status-file "$out/launch_status.json" --log-dir "$out/logs" &
  local launch_pid=$! rc=0
  tail -n +1 -F --pid="$launch_pid" "$out/logs/simulator_0.log" 2> /dev/null |
    grep --line-buffered -E '^(  [0-9]+/[0-9]+ |simulator: (real time|[0-9]+ step lengths))' &
  local tail_pid=$!
  wait "$launch_pid" || rc=$?
  wait "$tail_pid" || true
  return "$rc"
}
step "the experiment through the DDS deployment" dds_experiment
echo "== 6/6 simulate the nominal model under joint PD (elapsed $(elapsed))"
step "the PD walking demo" ./build/tools/simulate/triprtd_simulate --config deploy/config/simulate_demo.yaml \
  --out "$out/simulate"
echo "== the report pages: report.html, in process and over DDS (figures embedded; elapsed $(elapsed))"
step "report.html (in process)" tools/experiment/report_html.sh in-process --report "$out/report" \
  --bundle "$out/bundle"
step "report.html (over DDS)" tools/experiment/report_html.sh dds --report "$out/report_dds" \
  --recordings "$out/recordings"

echo
echo "== report: the paper's comparison, in process ($out/report/report.md) and over DDS ($out/report_dds/report.md)"
echo "In process:"
paper_table "$out/report/report.md"
echo "Over the DDS deployment:"
paper_table "$out/report_dds/report.md"
sed -n '/^## The deployment/,$p' "$out/report_dds/report.md" 2>/dev/null || echo "(no DDS report)"
echo "== report: the offline bundle ($out/bundle/*.md)"
for report in gaits stumbles fits targetsets reach; do cat "$out/bundle/$report.md"; echo; done
cat <<TXT

main job done:
- gait library: $out/bundle/gaits.json (manifest $out/bundle/manifest.json, report
  $out/bundle/gaits.md, per-gait plots in $out/bundle/plots/gait_NN/: profile.png (q_d and u_ff
  against θ), stick_figure.png/.gif, joint_angles.png);
- PD walking demo: $out/simulate/ (trajectory.csv, steps.csv, summary.json, stick figures).
- stumble library: $out/bundle/stumbles.json (+ stumbles.md; example animation and trip.png in
  $out/bundle/plots/stumble_example/{recovery,nominal_knee}/);
- eq. (9) fits: $out/bundle/fits.json (+ fits.md); target sets: $out/bundle/targetsets.json
  (+ targetsets.md, Fig. 2a-style plots in $out/bundle/plots/targetsets/).
- heel-strike joint reachable sets: $out/bundle/reach.json (+ reach.md: sampled containment
  and tightness).
- the experiment: $out/report/report.json and report.md (feasible K_h, TRIP-RTD against the
  nominal knee, audit, unsound plans, oracle, planning times for the exact path and Ipopt), and
  $out/report/plots/ (fig2b_reachable_sets.png; fig3_trip_rtd/ and fig3_nominal/ stick figures).
- the experiment through the DDS deployment: $out/report_dds/report.json and report.md (the
  same report, plus the deployment: latencies, the comparison with the in-process planner, the
  real-time mode), $out/launch_status.json (where each process ran) and $out/logs/ (one log per
  process).
- the recording of that run: $out/recordings/experiment.mcap (MCAP, opens in Foxglove with
  deploy/foxglove/triprtd.json and in the mcap CLI).
- the benchmark command, run alone after this: tools/bench/benchmarks.sh (the three catch
  scenarios side by side, the latency benchmark, floor, DDS Security, the soak, the bridge
  on/off, record and replay: into $out/report/scenarios.md, $out/report_dds/latency.md, floor/,
  bridge_compare/, $out/report_dds_secure/, $out/report_soak/, $out/report_record/ and
  $out/recordings/replayed.mcap; both report pages again with what it adds).
- one page each, self-contained (tables and figures; open in a browser): $out/report/report.html
  and $out/report_dds/report.html (with the latency histograms and links to the recordings).
TXT
if ((${#failed[@]} > 0)); then
  echo
  echo "main job: ${#failed[@]} step(s) FAILED:"
  for name in "${failed[@]}"; do echo "- $name"; done
  exit 1
fi
echo "main job: every step passed ($(elapsed) wall)"
