#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs what the project can do so far.
#
# Today that is the biped foundation: the nominal RABBIT model walks 10 steps under the joint
# PD controller (deploy/config/simulate_demo.yaml); the trajectory, per-step records, summary
# and stick-figure pictures go to out/simulate/. As the gait, planner and DDS stages land,
# this script grows into the paper's full experiment (see ../shared/DESIGN.md §7).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== 1/3 dependencies"
bash tools/install_deps.sh
echo "== 2/3 build"
bash tools/build.sh
echo "== 3/3 simulate the nominal model"
out="${TRIPRTD_OUT:-out}/simulate"
./build/tools/simulate/triprtd_simulate --config deploy/config/simulate_demo.yaml --out "$out"

cat <<TXT

main job done: simulated the RABBIT biped (prosthesis on alternate stance legs) from the
textbook impact pose under the joint PD controller, with heel strikes located by root finding
and the impact map applied at each; outputs are in $out/ (trajectory.csv, steps.csv,
summary.json, stick_figure.png/.svg/.gif, joint_angles.png).
Not yet part of the main job (open issues): gaits, stumbles, reachable sets, planner, DDS
deployment, experiment report.
TXT
