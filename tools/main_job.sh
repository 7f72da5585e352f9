#!/usr/bin/env bash
# The main job: installs what is missing, builds, creates the offline artifacts if absent, and
# runs what the project can do so far, printing and writing its report.
#
# Today: (1) the offline bundle out/bundle/ — gaits (Ipopt), stumbles, fits, target sets,
# reachable sets — each stage skipped when up to date; (2) the paper's experiment in one
# process (planner subproblems in sequence, TRIP-RTD against the nominal knee on the full
# model) into out/report/; (3) the nominal RABBIT model walking under joint PD into
# out/simulate/. The DDS deployment of the experiment (DESIGN.md §5) is still to come.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${TRIPRTD_OUT:-out}"

echo "== 1/5 dependencies"
bash tools/install_deps.sh
echo "== 2/5 build"
bash tools/build.sh
echo "== 3/5 offline artifacts: gaits, stumbles, fits, target sets, reachable sets"
start=$(date +%s)
for stage in gaits stumbles fits targetsets reach; do
  ./build/tools/offline/triprtd_offline "$stage" --config deploy/config/offline.yaml --bundle "$out/bundle"
done
echo "offline stages: $(( $(date +%s) - start )) s wall"
echo "== 4/5 the paper's experiment, in process (10 step lengths x 10 K_h, 10 K_p subproblems each)"
./build/tools/experiment/triprtd_experiment --in-process --config deploy/config/offline.yaml \
  --bundle "$out/bundle" --out "$out/report" | grep -v "^- "
echo "== 5/5 simulate the nominal model under joint PD"
./build/tools/simulate/triprtd_simulate --config deploy/config/simulate_demo.yaml --out "$out/simulate"

echo
echo "== report: $out/bundle/gaits.md"
for report in gaits stumbles fits targetsets reach; do cat "$out/bundle/$report.md"; echo; done
cat <<TXT

main job done:
- gait library: $out/bundle/gaits.json (manifest $out/bundle/manifest.json, report
  $out/bundle/gaits.md, per-gait plots in $out/bundle/plots/gait_NN/: profile.png (q_d and u_ff
  against θ), stick_figure.png/.gif, joint_angles.png);
- PD walking demo: $out/simulate/ (trajectory.csv, steps.csv, summary.json, stick figures).
- stumble library: $out/bundle/stumbles.json (+ stumbles.md; example animation in
  $out/bundle/plots/stumble_example/{recovery,nominal_knee}/);
- eq. (9) fits: $out/bundle/fits.json (+ fits.md); target sets: $out/bundle/targetsets.json
  (+ targetsets.md, Fig. 2a-style plots in $out/bundle/plots/targetsets/).
- heel-strike joint reachable sets: $out/bundle/reach.json (+ reach.md: sampled containment
  and tightness).
- the experiment: $out/report/report.json and report.md (feasible K_h, TRIP-RTD against the
  nominal knee, audit, unsound plans, oracle, planning times for the exact path and Ipopt), and
  $out/report/plots/ (fig2b_reachable_sets.png; fig3_trip_rtd/ and fig3_nominal/ stick figures).
Not yet part of the main job (open issues): the DDS deployment (the experiment runs in one
process).
TXT
