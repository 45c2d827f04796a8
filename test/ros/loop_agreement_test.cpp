// The robot is written once: the behaviour node (ros/errand_node.h) decides as the headless
// trial's robot loop does. A trial of a shipped scenario records every cycle's behaviour input
// and decision (robot::RobotLoop::on_decision); the same inputs, with the people carried through
// the ROS transport (stand_in_line_msgs/PersonArray and back), are replayed into an errand built
// the way the node builds it (its goal message read by ErrandAction<...>::Read, the configuration
// loaded from the package root), and every decision must be the same.

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "stand_in_line/robot/errand.h"
#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/ros/errand_node.h"
#include "stand_in_line/sim/scenario.h"
#include "stand_in_line/sim/trial.h"

namespace stand_in_line_ros {
namespace {

using stand_in_line::Pose2;
using stand_in_line::robot::ErrandDecision;
using stand_in_line::robot::ErrandInput;

const std::string kSource = SIL_SOURCE_DIR;

struct Cycle {
  ErrandInput in;
  ErrandDecision decision;
};

std::vector<Cycle> RecordTrial(const std::string& scenario_file, std::uint64_t seed) {
  const stand_in_line::sim::TrialConfig config = stand_in_line::sim::TrialConfig::Load(kSource);
  const stand_in_line::sim::Scenario scenario =
      stand_in_line::sim::Scenario::Load(kSource + "/data/scenarios/" + scenario_file);
  stand_in_line::sim::Trial trial(scenario, config, seed);
  std::vector<Cycle> cycles;
  trial.loop().on_decision = [&cycles](const ErrandInput& in, const ErrandDecision& d) {
    cycles.push_back({in, d});
  };
  trial.Run();
  return cycles;
}

// The people as the node receives them: a PersonArray in the map frame, read back.
ErrandInput OverRos(ErrandInput in) {
  std_msgs::Header header;
  header.frame_id = "map";
  header.stamp = ros::Time(in.sensing.detection_time);
  const stand_in_line_msgs::PersonArray msg = ToRos(in.sensing.people, header, {});
  in.sensing.people = stand_in_line::robot::PeopleInMap(FromRos(msg), Pose2{}, 1e9);
  return in;
}

void ExpectSame(const ErrandDecision& a, const ErrandDecision& b, size_t cycle) {
  SCOPED_TRACE("cycle " + std::to_string(cycle) + " (" + a.state + ")");
  ASSERT_EQ(a.state, b.state);
  EXPECT_EQ(a.why, b.why);
  EXPECT_EQ(a.in_line, b.in_line);
  EXPECT_EQ(a.place, b.place);
  EXPECT_EQ(a.done, b.done);
  EXPECT_EQ(a.failed, b.failed);
  EXPECT_EQ(a.leg, b.leg);
  EXPECT_EQ(a.speech, b.speech);
  ASSERT_EQ(a.goal.has_value(), b.goal.has_value());
  if (a.goal) {
    EXPECT_EQ(a.goal->x, b.goal->x);
    EXPECT_EQ(a.goal->y, b.goal->y);
    EXPECT_EQ(a.goal->yaw, b.goal->yaw);
  }
  ASSERT_EQ(a.velocity.has_value(), b.velocity.has_value());
  if (a.velocity) {
    EXPECT_EQ(a.velocity->v, b.velocity->v);
    EXPECT_EQ(a.velocity->w, b.velocity->w);
  }
  ASSERT_EQ(a.pan_tilt.has_value(), b.pan_tilt.has_value());
  if (a.pan_tilt) {
    EXPECT_EQ(a.pan_tilt->pan, b.pan_tilt->pan);
    EXPECT_EQ(a.pan_tilt->tilt, b.pan_tilt->tilt);
  }
}

template <typename Action>
void Replay(const std::vector<Cycle>& cycles, const typename ErrandAction<Action>::Goal& goal,
            const Pose2& start, const stand_in_line::robot::Site* site,
            const stand_in_line::navigation::OccupancyMap* map) {
  ASSERT_GT(cycles.size(), 100u);
  const ErrandGoal read = ErrandAction<Action>::Read(goal, Pose2{}, start, site);
  const stand_in_line::robot::RobotConfig config = stand_in_line::robot::RobotConfig::Load(kSource);
  // The node routes its short goals on the site's map, as the trial's loop does on the scenario's.
  stand_in_line::robot::Errand errand(ErrandAction<Action>::kKind, config, read.task, map);
  int detections = 0;
  for (size_t i = 0; i < cycles.size(); ++i) {
    ErrandInput in = OverRos(cycles[i].in);
    if (i == 0 && read.order) {
      // The node's order, from its goal message, is the trial's (to the quaternion's rounding;
      // the replay keeps the trial's so that the decisions can be compared exactly).
      ASSERT_TRUE(in.order.has_value());
      EXPECT_NEAR(in.order->user.x, read.order->user.x, 1e-12);
      EXPECT_NEAR(in.order->user.y, read.order->user.y, 1e-12);
      EXPECT_NEAR(in.order->user.yaw, read.order->user.yaw, 1e-12);
      EXPECT_EQ(in.order->item, read.order->item);
    }
    detections += in.sensing.fresh_detection && !in.sensing.people.empty() ? 1 : 0;
    ExpectSame(cycles[i].decision, errand.Step(in), i);
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GT(detections, 5);  // people were seen and carried over ROS
  EXPECT_TRUE(cycles.back().decision.done);
}

TEST(LoopAgreement, TheStandInLineNodeDecidesAsTheTrial) {
  const stand_in_line::sim::Scenario scenario =
      stand_in_line::sim::Scenario::Load(kSource + "/data/scenarios/straight_3.yaml");
  const std::vector<Cycle> cycles = RecordTrial("straight_3.yaml", 1);
  Replay<stand_in_line_msgs::StandInLineAction>(
      cycles, LineGoalOf(scenario.Site(), scenario.Lines().front()), scenario.robot_start, nullptr,
      &scenario.map);
}

TEST(LoopAgreement, TheCoffeeTaskNodeDecidesAsTheTrial) {
  const stand_in_line::sim::Scenario scenario =
      stand_in_line::sim::Scenario::Load(kSource + "/data/scenarios/coffee_short.yaml");
  const std::vector<Cycle> cycles = RecordTrial("coffee_short.yaml", 1);
  stand_in_line_msgs::BuyCoffeeGoal goal;
  goal.deliver_to.header.frame_id = "map";
  goal.deliver_to.pose = ToRos(scenario.order_at);
  const stand_in_line::robot::Site site = scenario.Site();
  Replay<stand_in_line_msgs::BuyCoffeeAction>(cycles, goal, scenario.robot_start, &site, &site.map);
}

}  // namespace
}  // namespace stand_in_line_ros
