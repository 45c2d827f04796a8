#include "stand_in_line/behavior/coffee_task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "scenario_world.h"

namespace stand_in_line::behavior {
namespace {

using scenario::Distance;
using scenario::World;
using stand_in_line::Pose2;

// The cup holder seen by the tilted camera: textured empty holder, and with a white cup in it.
cv::Mat Holder(bool cup) {
  cv::Mat image(120, 160, CV_8UC1);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) image.at<uint8_t>(r, c) = 60 + (r + 2 * c) % 40;
  }
  if (cup) cv::circle(image, {80, 60}, 30, cv::Scalar(230), cv::FILLED);
  return image;
}

// The coffee errand in the scripted world: one person at the counter, who is served and leaves
// after a while; navigation drives the robot straight to its goals; speech takes one cycle; the
// attendant puts a cup in the holder 6 s after the order. `broken` names the state in which the
// world stops cooperating (navigation never arrives, speech never ends, no cup, robot stuck).
struct Errand {
  CoffeeTaskOptions options;
  World world;
  CoffeeTask task;
  std::string broken;
  bool navigation_fails = false;
  std::string navigation_failure;  // navigation's reason when it fails
  const Pose2 user{5.0, 5.0, 0.0};
  std::vector<CoffeeTaskOutput> out;
  std::vector<std::string> said;
  std::vector<std::string> states;
  double order_spoken = -1;

  static CoffeeTask Make(const CoffeeTaskOptions& options) {
    return {options,
            StandInLine(StandInLineOptions{}, scenario::DefaultModel(), scenario::OneLine())};
  }
  // Frames after the reference come from here when set (frame index from 0).
  std::function<cv::Mat(bool cup, int index)> camera;

  explicit Errand(const CoffeeTaskOptions& o = {}) : options(o), task(Make(o)) {
    world.robot = user;
    world.AddCounter({0, 0}, 0.0);
    world.Add({0, 0, M_PI});
  }

  void Run(double max_time) {
    bool spoke = false;
    int frames = 0;
    bool in_line = false;
    while (world.t < max_time) {
      const std::string state = ToString(task.state());
      const bool works = state != broken;
      CoffeeTaskInput in;
      in.sensing = world.Sense();
      if (out.empty()) in.order = Order{user, "coffee"};
      in.speech_done = works && spoke;
      if (!out.empty() && out.back().goal) {
        const Pose2& g = *out.back().goal;
        in.navigation_arrived = works && Distance(world.robot, g) < 0.05 &&
                                std::abs(WrapAngle(g.yaw - world.robot.yaw)) < 0.05;
      }
      in.navigation_failed = navigation_fails && state.rfind("navigate", 0) == 0;
      if (in.navigation_failed) in.navigation_failure = navigation_failure;
      if (std::abs(world.pan_tilt.tilt - options.cup_tilt_rad) < 1e-9) {
        const bool cup = works && order_spoken >= 0 && world.t > order_spoken + 6;
        const bool referenced =
            !out.empty() && out.back().reason.find("reference image") != std::string::npos;
        in.camera = camera && referenced ? camera(cup, frames++) : Holder(cup);
      }
      out.push_back(task.Step(in));
      const auto& o = out.back();
      if (states.empty() || states.back() != o.state_name) states.push_back(o.state_name);
      spoke = o.speech.has_value();
      if (o.speech) said.push_back(*o.speech);
      if (o.speech && o.state == CoffeeState::kPlaceOrder) order_spoken = world.t;
      if (!in_line && o.line && o.line->state == LineState::kInLine) {
        in_line = true;
        world.people[0].leave = world.t + 20;  // the person ahead is served
      }
      world.obey_goals = works;
      world.Act(o.goal, o.velocity, o.pan_tilt);
      if (o.done || o.failed) break;
    }
  }
  std::string Trace() const {
    std::string s;
    for (const auto& st : states) s += st + " ";
    return s + "| " + out.back().reason;
  }
};

TEST(CoffeeTask, HappyPathFollowsTable2) {
  Errand e;
  e.Run(2000);
  ASSERT_TRUE(e.out.back().done) << e.Trace();
  const std::vector<std::string> expected = {
      "navigate_to_counter", "stand_in_line", "place_order", "wait_for_cup", "thank",
      "navigate_back",       "announce",      "done"};
  EXPECT_EQ(e.states, expected) << e.Trace();
  const CoffeeTaskOptions o;
  const std::vector<std::string> said = {o.order_text, o.thank_text, o.announce_text};
  EXPECT_EQ(e.said, said);
  // Back where the order was given.
  EXPECT_LT(Distance(e.world.robot, e.user), 0.05);
  // Ordered at the counter, after the person ahead had left.
  for (const auto& out : e.out) {
    if (out.state == CoffeeState::kWaitForCup && out.pan_tilt) {
      EXPECT_DOUBLE_EQ(out.pan_tilt->tilt, o.cup_tilt_rad);
    }
  }
  EXPECT_GT(e.order_spoken, 0);
  EXPECT_NE(e.out.back().reason.find("announced"), std::string::npos);
}

TEST(CoffeeTask, EachStateLooksThroughOneCamera) {
  // The stereo pair only in line, the holder only while waiting for the cup, else nothing.
  for (int k = 0; k <= static_cast<int>(CoffeeState::kFailed); ++k) {
    const auto state = static_cast<CoffeeState>(k);
    const CoffeeCamera expected = state == CoffeeState::kStandInLine  ? CoffeeCamera::kStereo
                                  : state == CoffeeState::kWaitForCup ? CoffeeCamera::kCupHolder
                                                                      : CoffeeCamera::kNone;
    EXPECT_EQ(CameraFor(state), expected) << ToString(state);
  }
}

TEST(CoffeeTask, WaitsForTheCupUntilTheImageChanges) {
  Errand e;
  e.Run(2000);
  ASSERT_TRUE(e.out.back().done) << e.Trace();
  double thanked = -1;
  for (size_t i = 0; i < e.out.size(); ++i) {
    if (e.out[i].state == CoffeeState::kThank) {
      thanked = e.world.dt * static_cast<double>(i);
      break;
    }
  }
  // Not before the cup came (6 s after the order) plus three changed frames.
  ASSERT_GT(thanked, 0);
  EXPECT_GT(thanked, e.order_spoken + 6);
}

struct Broken {
  std::string state;
  std::string reason_prefix;
};

class CoffeeTimeout : public ::testing::TestWithParam<Broken> {};

TEST_P(CoffeeTimeout, FailsWithTheStateNamed) {
  CoffeeTaskOptions o;
  o.timeouts.stand_in_line_s = 60;  // shorter than the stand-in-line approach time-out (120 s)
  Errand e(o);
  e.broken = GetParam().state;
  e.Run(4000);
  ASSERT_TRUE(e.out.back().failed) << e.Trace();
  EXPECT_EQ(e.out.back().reason.rfind(GetParam().reason_prefix, 0), 0U) << e.Trace();
  EXPECT_EQ(e.states.back(), "failed");
  EXPECT_EQ(e.states[e.states.size() - 2], GetParam().state) << e.Trace();
}

INSTANTIATE_TEST_SUITE_P(
    EachState, CoffeeTimeout,
    ::testing::Values(Broken{"navigate_to_counter", "navigate_to_counter: time-out after 600 s"},
                      Broken{"stand_in_line", "stand_in_line: time-out after 60 s"},
                      Broken{"place_order", "place_order: time-out after 30 s"},
                      Broken{"wait_for_cup", "wait_for_cup: time-out after 240 s"},
                      Broken{"thank", "thank: time-out after 30 s"},
                      Broken{"navigate_back", "navigate_back: time-out after 600 s"},
                      Broken{"announce", "announce: time-out after 30 s"}),
    [](const auto& info) { return info.param.state; });

TEST(CoffeeTask, StandInLineFailurePropagatesWithItsReason) {
  // The robot is stuck after arriving at the view point; the default stand_in_line_s (1800 s)
  // outlasts the behaviour's own move time-out (60 s).
  Errand e;
  e.broken = "stand_in_line";
  e.Run(4000);
  ASSERT_TRUE(e.out.back().failed) << e.Trace();
  EXPECT_EQ(e.out.back().reason.rfind("stand_in_line failed: move_down_line: time-out", 0), 0U)
      << e.Trace();
}

TEST(CoffeeTask, NavigationFailureFails) {
  Errand e;
  e.navigation_fails = true;
  e.Run(100);
  ASSERT_TRUE(e.out.back().failed) << e.Trace();
  EXPECT_EQ(e.out.back().reason, "navigate_to_counter: navigation failed");
  // Navigation's reason, when it gives one, ends the errand's.
  Errand why;
  why.navigation_fails = true;
  why.navigation_failure = "blocked for 60 s without a path";
  why.Run(100);
  ASSERT_TRUE(why.out.back().failed) << why.Trace();
  EXPECT_EQ(why.out.back().reason,
            "navigate_to_counter: navigation failed: blocked for 60 s without a path");
}

TEST(CoffeeTask, ABadCameraFrameFailsWithTheReason) {
  Errand e;
  e.camera = [](bool, int) { return cv::Mat(60, 80, CV_8UC1, cv::Scalar(90)); };  // wrong size
  e.Run(2000);
  ASSERT_TRUE(e.out.back().failed) << e.Trace();
  EXPECT_EQ(e.out.back().reason.rfind("wait_for_cup: cup detector: frame is 80x60", 0), 0U)
      << e.Trace();
}

TEST(CoffeeTask, IgnoresASecondOrderAndCameraFramesBeforeTheCup) {
  CoffeeTask task = Errand::Make(CoffeeTaskOptions{});
  CoffeeTaskInput in;
  in.order = Order{{1, 2, 0}, "coffee"};
  EXPECT_EQ(task.Step(in).state, CoffeeState::kNavigateToCounter);
  in.order = Order{{9, 9, 0}, "tea"};
  in.camera = Holder(true);
  in.sensing.time = 0.4;
  const auto out = task.Step(in);
  EXPECT_EQ(out.state, CoffeeState::kNavigateToCounter);
  ASSERT_TRUE(out.goal);
  const Pose2 view = task.line().ApproachPose();
  EXPECT_DOUBLE_EQ(out.goal->x, view.x);
  EXPECT_DOUBLE_EQ(out.goal->y, view.y);
  // Without an order it waits as long as it takes.
  CoffeeTask idle = Errand::Make(CoffeeTaskOptions{});
  CoffeeTaskInput nothing;
  nothing.sensing.time = 1e6;
  idle.Step(CoffeeTaskInput{});
  EXPECT_EQ(idle.Step(nothing).state, CoffeeState::kWaitForOrder);
}

TEST(CoffeeTaskOptions, LoadsTheShippedConfig) {
  auto r = OptionReader::FromFile(SIL_SOURCE_DIR "/config/behavior.yaml");
  auto sil = r.Child("stand_in_line");
  auto coffee = r.Child("coffee_task");
  const auto so = StandInLineOptions::Load(sil);
  const auto co = CoffeeTaskOptions::Load(coffee);
  auto model = r.Child("line_model");
  const auto mo = social::LineOptions::Load(model);
  r.Finish();
  EXPECT_DOUBLE_EQ(mo.max_bend_rad, social::LineOptions{}.max_bend_rad);
  // The shipped file states the defaults.
  EXPECT_DOUBLE_EQ(so.look_distance_m, StandInLineOptions{}.look_distance_m);
  EXPECT_DOUBLE_EQ(so.max_speed_mps, 0.2);
  EXPECT_EQ(co.cup_detector.pixel_threshold, CupDetectorOptions{}.pixel_threshold);
  EXPECT_DOUBLE_EQ(co.timeouts.wait_for_cup_s, CoffeeTimeouts{}.wait_for_cup_s);
  auto bad = OptionReader::FromString("cup_detector: {changed_fraction: 2}\n", "c.yaml");
  try {
    CoffeeTaskOptions::Load(bad);
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("changed_fraction"), std::string::npos) << e.what();
  }
}

// The Table 2 step of each state (the coffee_task node's feedback).
TEST(CoffeeTask, TableStepFollowsTable2) {
  EXPECT_EQ(TableStep(CoffeeState::kWaitForOrder, std::nullopt), 1);
  EXPECT_EQ(TableStep(CoffeeState::kNavigateToCounter, std::nullopt), 2);
  // 3 recognize the people in line, 4 join it, 5 move up in it.
  EXPECT_EQ(TableStep(CoffeeState::kStandInLine, LineState::kApproach), 3);
  EXPECT_EQ(TableStep(CoffeeState::kStandInLine, LineState::kLook), 3);
  EXPECT_EQ(TableStep(CoffeeState::kStandInLine, LineState::kMoveDownLine), 3);
  EXPECT_EQ(TableStep(CoffeeState::kStandInLine, LineState::kEnterLine), 4);
  EXPECT_EQ(TableStep(CoffeeState::kStandInLine, LineState::kTakeHead), 4);
  EXPECT_EQ(TableStep(CoffeeState::kStandInLine, LineState::kInLine), 5);
  EXPECT_EQ(TableStep(CoffeeState::kStandInLine, LineState::kAskInLine), 5);
  EXPECT_EQ(TableStep(CoffeeState::kPlaceOrder, std::nullopt), 6);
  EXPECT_EQ(TableStep(CoffeeState::kWaitForCup, std::nullopt), 7);
  EXPECT_EQ(TableStep(CoffeeState::kNavigateBack, std::nullopt), 8);
  EXPECT_EQ(TableStep(CoffeeState::kAnnounce, std::nullopt), 8);
  EXPECT_EQ(TableStep(CoffeeState::kFailed, std::nullopt), 0);
}

}  // namespace
}  // namespace stand_in_line::behavior
