#!/usr/bin/env bash
# The main job: installs what is needed, builds (the CLI and the ROS nodes), detects the people of
# the shipped stereo sample (paper Table 1: JSON, and the overlay picture build/overlay.png), then
# runs the whole simulated coffee errand (Table 2) over ROS: roslaunch stand_in_line
# coffee_run.launch on the default scenario (data/scenarios/coffee.yaml: from the office, a line
# of three at the kiosk), headless, at 3x real time (~4 min wall); it prints the steps and exits 0
# when the cup is delivered. Arguments go to the launch (scenario:=..., realtime_factor:=...,
# rviz:=true). The same errand without ROS, faster: build/devel/lib/stand_in_line/sil coffee-run.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
"${SIL_ROOT}/scripts/deps.sh"
sil_configure_and_build
sample="${SIL_ROOT}/data/samples/two_people"
"${SIL_BUILD}/devel/lib/stand_in_line/sil" detect --left "${sample}/left.png" \
  --right "${sample}/right.png" --calib "${sample}" --camera-height 1.4 \
  --truth "${sample}/truth.json" --overlay "${SIL_BUILD}/overlay.png"
echo "overlay written to ${SIL_BUILD}/overlay.png" >&2
args=("$@")
[[ " $* " == *" realtime_factor:="* ]] || args+=("realtime_factor:=3")
"${SIL_ROOT}/scripts/coffee_run.sh" "${SIL_BUILD}" "${args[@]}"
