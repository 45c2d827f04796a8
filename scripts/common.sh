# Shared by the scripts: the repository root, a PATH with Debian's python3 first (the pyenv
# python3 has no ROS modules), ROS on the loopback (ros_env.sh), and the configure step.
set -euo pipefail
SIL_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
SIL_BUILD="${SIL_ROOT}/build"
export ROS_HOME="${SIL_BUILD}/ros_home"
# shellcheck source=ros_env.sh
source "${SIL_ROOT}/scripts/ros_env.sh"

# Configures and builds the given make targets into build/, logging to build/logs/; on failure
# prints the log's tail.
sil_configure_and_build() {
  local logs="${SIL_BUILD}/logs"
  mkdir -p "${logs}"
  # ccache, where a developer installed it, shares objects between clones (CI has none).
  local launcher=()
  if command -v ccache >/dev/null 2>&1; then
    launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
  # SIL_CMAKE_ARGS: more cache settings (scripts/sanitize.sh, scripts/fuzz.sh).
  local extra=()
  read -r -a extra <<<"${SIL_CMAKE_ARGS:-}"
  cmake -S "${SIL_ROOT}" -B "${SIL_BUILD}" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 "${extra[@]}" \
    >"${logs}/configure.log" 2>&1 || { tail -40 "${logs}/configure.log"; echo "configure failed" >&2; return 1; }
  make -C "${SIL_BUILD}" -j"$(nproc)" "$@" >"${logs}/build.log" 2>&1 ||
    { tail -60 "${logs}/build.log"; echo "build failed (${logs}/build.log)" >&2; return 1; }
  # catkin caches the devel space's environment (catkin_generated/setup_cached.sh, which ctest's
  # tests run under) at configure time, listing only the folders that exist then: on a first
  # build devel/lib/python3 did not, so the rostests could not import the package's messages
  # (rostopic echo /people). Configuring again once they exist fixes the cache.
  if ! grep -q "dist-packages" "${SIL_BUILD}/catkin_generated/setup_cached.sh" 2>/dev/null; then
    cmake "${SIL_BUILD}" >>"${logs}/configure.log" 2>&1 ||
      { tail -40 "${logs}/configure.log"; echo "configure failed" >&2; return 1; }
  fi
}
