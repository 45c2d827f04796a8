#!/usr/bin/env bash
# Installs the Debian packages the package needs. package.xml is the one list of dependencies:
# each of its keys maps to Debian packages below, and an unmapped key is an error. Idempotent:
# apt runs only when something is missing.
#   scripts/deps.sh          install what is missing
#   scripts/deps.sh --check  only check that package.xml and the map agree (used by the tests)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

# A message package's key maps to its C++ headers and to its Python module: the nodes build
# against the one, and rostopic echo / hz, rosbag and rospy load the other (without it:
# "Cannot load message class"). ros_base's Recommends (rosbash, the Python messages) are not
# installed (--no-install-recommends): what users type is named here. tf2_tools' echo.py imports
# numpy, which Debian's tf2-tools does not depend on.
declare -A APT=(
  [stand_in_line_msgs]=""  # ./stand_in_line_msgs, built with the package
  [catkin]="catkin python3-catkin-pkg"
  [eigen]="libeigen3-dev"
  [libopencv-dev]="libopencv-dev"
  [yaml-cpp]="libyaml-cpp-dev"
  [nlohmann-json3-dev]="nlohmann-json3-dev"
  [bullet]="libbullet-dev"
  [urdfdom]="liburdfdom-dev"
  [gtest]="libgtest-dev googletest"
  [benchmark]="libbenchmark-dev"
  [libpcl-all-dev]="libpcl-dev"
  [clang-format]="clang-format"
  [clang-tidy]="clang-tidy"
  [clang]="clang libclang-rt-14-dev llvm"
  [message_generation]="ros-message-generation"
  [message_runtime]="ros-message-runtime"
  [roscpp]="libroscpp-dev"
  [std_msgs]="libstd-msgs-dev python3-std-msgs"
  [geometry_msgs]="libgeometry-msgs-dev python3-geometry-msgs"
  [sensor_msgs]="libsensor-msgs-dev python3-sensor-msgs"
  [nav_msgs]="libnav-msgs-dev python3-nav-msgs"
  [visualization_msgs]="libvisualization-msgs-dev python3-visualization-msgs"
  [diagnostic_msgs]="libdiagnostic-msgs-dev python3-diagnostic-msgs"
  [actionlib]="libactionlib-dev"
  [actionlib_msgs]="libactionlib-msgs-dev python3-actionlib-msgs"
  [move_base_msgs]="libmove-base-msgs-dev python3-move-base-msgs"
  [message_filters]="libmessage-filters-dev"
  [tf2_ros]="libtf2-ros-dev"
  [tf2_geometry_msgs]="libtf2-geometry-msgs-dev"
  [rosbag]="librosbag-dev python3-rosbag"
  [std_srvs]="libstd-srvs-dev python3-std-srvs"
  [stereo_msgs]="libstereo-msgs-dev python3-stereo-msgs"
  [image_transport]="libimage-transport-dev image-transport-tools"
  [diagnostic_updater]="libdiagnostic-updater-dev python3-diagnostic-updater"
  [tf2_msgs]="python3-tf2-msgs"
  [rosgraph_msgs]="python3-rosgraph-msgs"
  [rosbash]="rosbash"
  [tf2_tools]="tf2-tools python3-numpy"
  [robot_state_publisher]="ros-robot-state-publisher"
  [rviz]="rviz"
  [xvfb]="xvfb xauth"
  [imagemagick]="imagemagick"
  [cv_bridge]="libcv-bridge-dev"
  [dynamic_reconfigure]="libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure"
  [libespeak-ng-dev]="libespeak-ng-dev"
  [ros_base]="ros-base-dev"
  [rostest]="python3-rostest librostest-dev"
  [roslaunch]="python3-roslaunch"
  [catkin_lint]="catkin-lint"
  [slurm-wlm]="slurm-wlm"
  [munge]="munge"
  [parallel]="parallel"
)
# The toolchain itself, which package.xml does not name.
TOOLCHAIN="cmake make g++ pkg-config"

# Both packages' manifests: the package's and its messages' (built with it).
keys=$(sed -n 's/.*<\(buildtool_depend\|depend\|build_depend\|exec_depend\|test_depend\)>\([^<]*\)<.*/\2/p' \
  "${SIL_ROOT}/package.xml" "${SIL_ROOT}/stand_in_line_msgs/package.xml" | sort -u)
missing_map=()
packages="${TOOLCHAIN}"
for key in ${keys}; do
  if [[ -z "${APT[${key}]+x}" ]]; then missing_map+=("${key}"); else packages+=" ${APT[${key}]}"; fi
done
if ((${#missing_map[@]})); then
  echo "deps.sh: package.xml keys without a Debian package in scripts/deps.sh: ${missing_map[*]}" >&2
  exit 1
fi
for key in "${!APT[@]}"; do
  if ! grep -qx "${key}" <<<"${keys}"; then
    echo "deps.sh: '${key}' is mapped in scripts/deps.sh but not declared in package.xml" >&2
    exit 1
  fi
done
[[ "${1:-}" == "--check" ]] && { echo "deps.sh: package.xml and the apt map agree"; exit 0; }

need=()
for p in ${packages}; do
  dpkg-query -W -f='${Status}' "${p}" 2>/dev/null | grep -q "install ok installed" || need+=("${p}")
done
if ((${#need[@]})); then
  echo "deps.sh: installing ${need[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  ${SUDO} apt-get update -qq
  DEBIAN_FRONTEND=noninteractive ${SUDO} apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
