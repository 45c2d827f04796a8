#!/usr/bin/env bash
# stand_in_line_msgs builds on its own, as a consumer takes it (the folder alone, in a catkin
# workspace): message packages only, none of the robot's libraries. Configures and builds it in a
# scratch workspace and imports its C++ header and its Python module.
#   test/msgs_standalone.sh SOURCE_DIR
set -euo pipefail
export PATH=/usr/bin:$PATH
src="$1"
ws="$(mktemp -d)"
trap 'rm -rf "${ws}"' EXIT
mkdir -p "${ws}/src"
cp -r "${src}/stand_in_line_msgs" "${ws}/src/"
cmake -S "${ws}/src/stand_in_line_msgs" -B "${ws}/build" -DCATKIN_DEVEL_PREFIX="${ws}/devel" \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 >"${ws}/cmake.log" 2>&1 ||
  { cat "${ws}/cmake.log"; exit 1; }
make -C "${ws}/build" -j2 >"${ws}/make.log" 2>&1 || { cat "${ws}/make.log"; exit 1; }
# A consumer's translation unit: the people and an action goal.
cat >"${ws}/consumer.cpp" <<'CPP'
#include <stand_in_line_msgs/BuyCoffeeAction.h>
#include <stand_in_line_msgs/PersonArray.h>
int main() {
  stand_in_line_msgs::PersonArray people;
  people.people.resize(1);
  people.people[0].pose.covariance[0] = 0.01;
  stand_in_line_msgs::BuyCoffeeGoal goal;
  return people.people.size() == 1 && goal.order.empty() ? 0 : 1;
}
CPP
g++ -std=c++17 -I"${ws}/devel/include" -I/usr/include "${ws}/consumer.cpp" -o "${ws}/consumer"
"${ws}/consumer"
PYTHONPATH="${ws}/devel/lib/python3/dist-packages:${PYTHONPATH:-}" /usr/bin/python3 -c \
  "from stand_in_line_msgs.msg import PersonArray, BuyCoffeeAction; p = PersonArray(); print('ok', type(p).__name__)"
echo "msgs_standalone: stand_in_line_msgs builds alone"
