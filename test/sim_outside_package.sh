#!/usr/bin/env bash
# The simulated robot on a scenario that lies outside the package (as `sil scenario generate
# --out DIR` writes one): sim.launch must start on it (the sim finds the package by
# ~package_root, not above the scenario) and navigation must serve the scenario's own map.
#   test/sim_outside_package.sh SOURCE_DIR BUILD_DIR SIL
set -uo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:${PATH}
src="$1"
build="$2"
sil="$3"
work="$(mktemp -d)"
export ROS_HOME="${work}/ros_home"
export ROS_MASTER_URI="http://127.0.0.1:11392"  # a port of its own
set +u
# shellcheck disable=SC1091
source "${build}/devel/setup.bash"
set -u
# shellcheck source=../scripts/ros_env.sh
source "${src}/scripts/ros_env.sh"
launch=""
children=""
# roslaunch may drop a SIGINT that comes while it is still starting the nodes, and the master and
# nodes it starts run in sessions of their own: they are noted, and ended after it.
note_children() {
  local c
  for c in $(pgrep -P "${launch}" || true); do
    [[ " ${children} " == *" ${c} "* ]] || children+=" ${c}"
  done
}
cleanup() {
  if [[ -n "${launch}" ]]; then
    note_children
    for _ in $(seq 20); do
      kill -0 "${launch}" 2>/dev/null || break
      kill -INT -- "-${launch}" 2>/dev/null
      sleep 1
    done
    kill -KILL -- "-${launch}" 2>/dev/null
    wait "${launch}" 2>/dev/null
    for c in ${children}; do kill -KILL "${c}" 2>/dev/null; done
  fi
  pkill -f "rosmaster --core -p 11392" 2>/dev/null
  rm -rf "${work}"
}
trap cleanup EXIT
"${sil}" scenario generate --seed 41 --task coffee --out "${work}/gen" > "${work}/gen.json" || {
  echo "FAIL: sil scenario generate" >&2
  exit 1
}
setsid roslaunch stand_in_line sim.launch scenario:="${work}/gen/scenario.yaml" \
  stereo_vision:=false realtime_factor:=2 > "${work}/launch.log" 2>&1 &
launch=$!
fail() {
  echo "FAIL: $1" >&2
  tail -30 "${work}/launch.log" >&2
  exit 1
}
# rostopic gives up at once while there is no master yet: ask again until the sim's clock runs.
clock=""
for _ in $(seq 60); do
  note_children
  if timeout 10 rostopic echo -n1 /clock > "${work}/clock.txt" 2>&1; then
    clock=yes
    break
  fi
  grep -q "FATAL" "${work}/launch.log" && fail "a node stopped with a FATAL line"
  sleep 2
done
[[ -n "${clock}" ]] || fail "no /clock after 60 tries"
note_children
grep -q "FATAL" "${work}/launch.log" && fail "a node stopped with a FATAL line"
# The generated site's map: its size from the generated map.yaml's image (map_server's metadata).
timeout 60 rostopic echo -n1 /map_metadata > "${work}/meta.txt" 2>&1 || fail "no /map_metadata"
width=$(python3 - "${work}/gen/map.pgm" <<'PY'
import sys
tokens = []
with open(sys.argv[1], "rb") as f:
    for line in f:
        line = line.split(b"#")[0]
        tokens += line.split()
        if len(tokens) >= 3:
            break
print(int(tokens[1]))  # P5 WIDTH HEIGHT ...
PY
)
grep -q "width: ${width}$" "${work}/meta.txt" || fail "map_metadata is not the generated map's (width ${width}): $(cat "${work}/meta.txt")"
echo "ok: sim.launch runs a scenario from outside the package, with its own map (width ${width})"
