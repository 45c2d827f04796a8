#!/usr/bin/env bash
# Runs a command on the X display :99, starting Xvfb there first unless it already runs (the
# rviz screenshot rostest: test/ros/rviz_screenshot.test uses it as rviz's launch-prefix).
# Xvfb started here is stopped when the command ends; INT and TERM are passed on to the command.
set -u
display=":99"
started=""
if [[ ! -e /tmp/.X11-unix/X99 ]]; then
  Xvfb "${display}" -screen 0 1280x900x24 -nolisten tcp >/dev/null 2>&1 &
  started=$!
  for _ in $(seq 50); do
    [[ -e /tmp/.X11-unix/X99 ]] && break
    sleep 0.1
  done
fi
export DISPLAY="${display}"
"$@" &
child=$!
# roslaunch stops a node by signalling its process (this script): pass it on.
trap 'kill -INT "${child}" 2>/dev/null' INT TERM
wait "${child}"
status=$?
wait "${child}" 2>/dev/null
[[ -n "${started}" ]] && kill "${started}" 2>/dev/null
exit "${status}"
