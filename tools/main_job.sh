#!/usr/bin/env bash
# The main job: installs what is missing, builds, creates the offline artifacts if absent, and
# runs what the project can do so far, printing and writing its report.
#
# Today: (1) the offline bundle: gait library — 10 periodic gaits (0.30–0.55 m) optimised with Ipopt and
# checked on the full hybrid model under the nominal phase-based controller — into the
# artifact bundle out/bundle/ (skipped when the bundle is up to date with its config);
# (2) the nominal RABBIT model walking 10 steps under a joint PD controller, into
# out/simulate/. As the stumble, reachability, planner and DDS stages land, this grows into
# the paper's full experiment (see ../shared/DESIGN.md §7).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${TRIPRTD_OUT:-out}"

echo "== 1/4 dependencies"
bash tools/install_deps.sh
echo "== 2/4 build"
bash tools/build.sh
echo "== 3/4 offline artifacts: gaits, stumbles, fits, target sets, reachable sets"
start=$(date +%s)
for stage in gaits stumbles fits targetsets reach; do
  ./build/tools/offline/triprtd_offline "$stage" --config deploy/config/offline.yaml --bundle "$out/bundle"
done
echo "offline stages: $(( $(date +%s) - start )) s wall"
echo "== 4/4 simulate the nominal model under joint PD"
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
Not yet part of the main job (open issues): planner, DDS deployment, experiment report.
TXT
