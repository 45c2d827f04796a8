# Shared by the scripts: the repository root, a PATH with Debian's python3 first (the pyenv
# python3 has no ROS modules), and the configure step.
set -euo pipefail
SIL_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:${PATH}"
SIL_BUILD="${SIL_ROOT}/build"
export ROS_HOME="${SIL_BUILD}/ros_home"

sil_configure_and_build() {
  # $@: make targets
  cmake -S "${SIL_ROOT}" -B "${SIL_BUILD}" -DCMAKE_BUILD_TYPE=Release \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 >"${SIL_BUILD}.configure.log" 2>&1 \
    || { cat "${SIL_BUILD}.configure.log"; echo "configure failed" >&2; return 1; }
  make -C "${SIL_BUILD}" -j"$(nproc)" "$@"
}
