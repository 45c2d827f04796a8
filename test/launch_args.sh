#!/usr/bin/env bash
# Every argument of every launch file in launch/ is documented (doc=, so that
# `roslaunch --ros-args FILE` says what it is), and none is listed as required: each has a
# default (roslaunch lists an argument with an empty default as required). No master needed.
# Usage: launch_args.sh SOURCE_DIR BUILD_DIR
set -uo pipefail
src="$1"
build="$2"
export ROS_HOME="${build}/ros_home/launch_args"
mkdir -p "${ROS_HOME}"
# $(find stand_in_line) in the launch files: the package is this source tree.
export ROS_PACKAGE_PATH="${src}${ROS_PACKAGE_PATH:+:${ROS_PACKAGE_PATH}}"
status=0
n=0
for f in "${src}"/launch/*.launch; do
  n=$((n + 1))
  if ! out=$(roslaunch --ros-args "${f}" 2>&1); then
    echo "FAIL: roslaunch --ros-args ${f} failed:" >&2
    echo "${out}" >&2
    status=1
    continue
  fi
  if grep -q "undocumented" <<<"${out}"; then
    echo "FAIL: ${f}: arguments without doc=:" >&2
    grep "undocumented" <<<"${out}" >&2
    status=1
  fi
  if grep -q "Required Arguments" <<<"${out}"; then
    echo "FAIL: ${f}: arguments listed as required (no default, or an empty one):" >&2
    echo "${out}" >&2
    status=1
  fi
  if ! grep -q "Optional Arguments" <<<"${out}"; then
    echo "FAIL: ${f}: roslaunch --ros-args listed no argument:" >&2
    echo "${out}" >&2
    status=1
  fi
done
((n > 0)) || { echo "FAIL: no launch file in ${src}/launch" >&2; exit 1; }
((status == 0)) && echo "launch_args: ${n} launch files, every argument documented, none required"
exit ${status}
