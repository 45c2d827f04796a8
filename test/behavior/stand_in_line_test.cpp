#include "stand_in_line/behavior/stand_in_line.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "scenario_world.h"

namespace stand_in_line::behavior {
namespace {

using scenario::AdvanceLine;
using scenario::Distance;
using scenario::LineSlots;
using scenario::OneLine;
using scenario::Simulate;
using scenario::Trace;
using scenario::World;
using stand_in_line::Pose2;

// Queue spacing the model gives for two people facing the same way (front + back radius,
// in-between case): where a well-behaved line stands.
double Spacing(const social::LineModel& model) {
  return social::InBetweenDistance(model.space(), 0.0, M_PI);
}

struct Fixture {
  social::LineModel model = scenario::DefaultModel();
  StandInLineOptions options;
  World world;
  std::vector<Pose2> slots;
  std::vector<int> ids;

  Fixture() {
    world.robot = {3.0, 3.0, 0.0};
    world.AddCounter({0, 0}, 0.0);
  }
  void Line(int n, double bend = 0) {
    slots = LineSlots({0, 0}, 0.0, n, Spacing(model), bend);
    for (const auto& s : slots) ids.push_back(world.Add(s));
  }
  StandInLine Make(StandInLineTask task = OneLine()) { return {options, model, std::move(task)}; }
};

TEST(StandInLine, EmptyPointOfServiceMovesForwardTurnsAndIsTheHead) {
  Fixture f;
  auto sil = f.Make();
  const Trace t = Simulate(&f.world, &sil, 200);
  ASSERT_TRUE(t.last().done) << t.States();
  // Viewed the line from 150 cm beside the point of service, facing the line.
  ASSERT_TRUE(t.out.front().goal);
  EXPECT_NEAR(t.out.front().goal->x, 0.0, 1e-9);
  EXPECT_NEAR(t.out.front().goal->y, 1.5, 1e-9);
  EXPECT_NEAR(t.out.front().goal->yaw, -M_PI / 2, 1e-9);
  EXPECT_TRUE(t.Visited(LineState::kTakeHead)) << t.States();
  EXPECT_FALSE(t.Visited(LineState::kMoveDownLine)) << t.States();
  // Moved forward to the point of service and turned 90 deg to face along the line to the head.
  EXPECT_NEAR(f.world.robot.x, 0.0, 0.11);
  EXPECT_NEAR(f.world.robot.y, 0.0, 0.11);
  EXPECT_NEAR(std::abs(WrapAngle(f.world.robot.yaw)), M_PI, 0.2);
}

class StraightLine : public ::testing::TestWithParam<int> {};

TEST_P(StraightLine, JoinsBehindTheLastAndMovesUpToTheCounter) {
  const int n = GetParam();
  Fixture f;
  f.Line(n);
  auto sil = f.Make();
  bool advanced = false;
  double joined_x = 0;
  double joined_y = 0;
  const Trace t =
      Simulate(&f.world, &sil, 900, [&](World* w, const StandInLineOutput* last, auto*) {
        if (!advanced && last && last->state == LineState::kInLine) {
          advanced = true;
          joined_x = w->robot.x;
          joined_y = w->robot.y;
          AdvanceLine(w, f.slots, f.ids, w->t + 10, 15);
        }
      });
  ASSERT_TRUE(advanced) << t.States();
  // Behind the last person at the in-between distance, on the line, facing the head.
  const double expected_x = (n - 1) * Spacing(f.model) + Spacing(f.model);
  EXPECT_NEAR(joined_x, expected_x, 0.1) << t.States();
  EXPECT_NEAR(joined_y, 0.0, 0.1);
  ASSERT_TRUE(t.last().done) << t.States();
  EXPECT_NE(t.last().reason.find("counter"), std::string::npos) << t.last().reason;
  // At the counter: its front is 0.45 m beyond the point of service, stop at 0.55 m.
  EXPECT_NEAR(f.world.robot.x, -0.45 + f.options.counter_stop_distance_m, 0.05);
  EXPECT_NEAR(f.world.robot.y, 0.0, 0.1);
  // While in line it never came closer to anyone than the closest personal-space distance.
  const double closest = social::ClosestDistance(f.model.space(), 0.0, M_PI);
  EXPECT_GE(t.min_person_distance, closest - 0.05);
}

INSTANTIATE_TEST_SUITE_P(OneToSix, StraightLine, ::testing::Range(1, 7));

// Runs until the robot is in line (or the run ends); returns the pose it entered the line at.
std::optional<Pose2> JoinPose(Fixture* f, StandInLine* sil, Trace* trace, double max_time = 300) {
  std::optional<Pose2> joined;
  *trace = Simulate(&f->world, sil, max_time, [&](World* w, const StandInLineOutput* last, auto*) {
    if (!joined && last && last->state == LineState::kInLine) joined = w->robot;
  });
  return joined;
}

TEST(StandInLine, TravelsFurtherBehindSomeoneFacingBackwards) {
  // §3.2: "the robot will travel further if the person is standing backwards than if he/she is
  // facing forwards". One person at the point of service, facing the counter or away from it.
  double first_view_x[2] = {0, 0};
  double joined_x[2] = {0, 0};
  for (int backwards = 0; backwards < 2; ++backwards) {
    Fixture f;
    f.world.Add({0, 0, backwards ? 0.0 : M_PI});
    auto sil = f.Make();
    Trace t;
    const auto joined = JoinPose(&f, &sil, &t);
    ASSERT_TRUE(joined) << t.States();
    const auto move = t.FirstGoal(LineState::kMoveDownLine);
    ASSERT_TRUE(move) << t.States();
    first_view_x[backwards] = move->x;
    joined_x[backwards] = joined->x;
    EXPECT_NEAR(joined->y, 0.0, 0.1);
  }
  const auto& space = social::PersonalSpace::Default();
  // Forwards: the robot's front meets their back; backwards: their front.
  EXPECT_NEAR(joined_x[0], social::InBetweenDistance(space, 0.0, M_PI), 0.1);
  EXPECT_NEAR(joined_x[1], social::InBetweenDistance(space, 0.0, 0.0), 0.1);
  EXPECT_GT(first_view_x[1], first_view_x[0] + 0.1);
  EXPECT_GT(joined_x[1], joined_x[0] + 0.1);
}

TEST(StandInLine, CurvedLineJoinsAlongTheLocalDirectionAndFollowsTheCurve) {
  Fixture f;
  const double bend = -0.3;  // 17 deg per link, away from the robot's side
  f.Line(5, bend);
  auto sil = f.Make();
  bool advanced = false;
  std::optional<Pose2> joined;
  const Trace t =
      Simulate(&f.world, &sil, 900, [&](World* w, const StandInLineOutput* last, auto*) {
        if (!advanced && last && last->state == LineState::kInLine) {
          advanced = true;
          joined = w->robot;
          AdvanceLine(w, f.slots, f.ids, w->t + 10, 15);
        }
      });
  ASSERT_TRUE(joined) << t.States();
  // Behind the last person along the vector between the last two (Figure 10).
  const Pose2& a = f.slots[3];
  const Pose2& b = f.slots[4];
  const double direction = std::atan2(b.y - a.y, b.x - a.x);
  const Pose2 expected = f.model.JoinBehind(b, direction);
  EXPECT_NEAR(joined->x, expected.x, 0.12) << t.States();
  EXPECT_NEAR(joined->y, expected.y, 0.12);
  EXPECT_NEAR(WrapAngle(joined->yaw - expected.yaw), 0.0, 0.25);
  // A straight-line assumption would have put it on the x axis, far from there.
  EXPECT_LT(joined->y, -0.5);
  // The last view was taken across the expected next position, perpendicular to the local
  // direction (Figure 10), not to the initial line direction.
  std::optional<Pose2> last_view;
  for (const auto& o : t.out) {
    if (o.state == LineState::kMoveDownLine && o.goal) last_view = o.goal;
  }
  ASSERT_TRUE(last_view);
  EXPECT_NEAR(WrapAngle(last_view->yaw - (direction - M_PI / 2)), 0.0, 0.05);
  EXPECT_NEAR(Distance(*last_view, expected), f.options.look_distance_m, 1e-6);
  ASSERT_TRUE(t.last().done) << t.States();
  // Moving up, it followed the curve: never farther than 0.3 m from the polyline of the line.
  // (It steers towards the person the laser sees ahead, so it cuts the curve's chord a little:
  // 0.27 m here, against 0.25 m when it steered by the route alone.)
  std::vector<Eigen::Vector2d> poly;
  for (const auto& s : f.slots) poly.push_back(stand_in_line::Xy(s));
  poly.push_back(stand_in_line::Xy(expected));
  double worst = 0;
  for (size_t i = 0; i < t.out.size(); ++i) {
    if (t.out[i].state != LineState::kInLine) continue;
    const Eigen::Vector2d p = stand_in_line::Xy(t.robot[i]);
    double best = 1e9;
    for (size_t k = 1; k < poly.size(); ++k) {
      const Eigen::Vector2d e = poly[k] - poly[k - 1];
      const double u = std::clamp((p - poly[k - 1]).dot(e) / e.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - poly[k - 1] - u * e).norm());
    }
    worst = std::max(worst, best);
  }
  EXPECT_LT(worst, 0.3);
}

TEST(StandInLine, IgnoresABystanderBesideTheLine) {
  Fixture f;
  f.Line(3);
  // Beside the last person, a little further down, facing across the line (not towards anyone).
  f.world.Add({2.0, -0.9, M_PI / 2});
  auto sil = f.Make();
  Trace t;
  const auto joined = JoinPose(&f, &sil, &t);
  ASSERT_TRUE(joined) << t.States();
  EXPECT_NEAR(joined->x, 3 * Spacing(f.model), 0.1) << t.States();
  EXPECT_NEAR(joined->y, 0.0, 0.1);
  EXPECT_EQ(sil.line().size(), 3U);
}

TEST(StandInLine, EntersBeforeAGapWiderThanTheFarthestDistance) {
  Fixture f;
  f.Line(2);
  // Someone further down facing the line's head, but 2 m behind the last: not in this line.
  const double gap = social::FarthestDistance(f.model.space(), 0.0, M_PI) + 1.0;
  f.world.Add({Spacing(f.model) + gap, 0.0, M_PI});
  auto sil = f.Make();
  Trace t;
  const auto joined = JoinPose(&f, &sil, &t);
  ASSERT_TRUE(joined) << t.States();
  EXPECT_NEAR(joined->x, 2 * Spacing(f.model), 0.1) << t.States();
  EXPECT_EQ(sil.line().size(), 2U);
}

TEST(StandInLine, SomeoneWhoJoinsFirstWhileTheRobotMovesInBecomesTheNewEnd) {
  Fixture f;
  f.Line(2);
  auto sil = f.Make();
  bool scripted = false;
  std::optional<Pose2> joined;
  const double spot = 2 * Spacing(f.model);
  const Trace t =
      Simulate(&f.world, &sil, 300, [&](World* w, const StandInLineOutput* last, auto*) {
        if (!scripted && last && last->state == LineState::kEnterLine) {
          scripted = true;  // someone walks into the spot the robot is heading for
          const int id = w->Add({spot + 1.5, -1.5, M_PI}, w->t);
          w->people[id].WalkTo(w->t, {spot, 0.0, M_PI}, 1.2);
        }
        if (!joined && last && last->state == LineState::kInLine) joined = w->robot;
      });
  ASSERT_TRUE(scripted) << t.States();
  ASSERT_TRUE(joined) << t.States();
  EXPECT_NE(t.States().find("someone joined first"), std::string::npos) << t.States();
  EXPECT_NEAR(joined->x, 3 * Spacing(f.model), 0.1) << t.States();
  EXPECT_NEAR(joined->y, 0.0, 0.1);
  EXPECT_EQ(sil.line().size(), 3U);
}

TEST(StandInLine, SomeoneWhoTakesTheHeadFirstMakesTheRobotQueueBehindThem) {
  Fixture f;
  auto sil = f.Make();
  bool scripted = false;
  std::optional<Pose2> joined;
  const Trace t =
      Simulate(&f.world, &sil, 300, [&](World* w, const StandInLineOutput* last, auto*) {
        if (!scripted && last && last->state == LineState::kTakeHead) {
          scripted = true;
          const int id = w->Add({1.0, -1.0, M_PI}, w->t);
          w->people[id].WalkTo(w->t, {0.0, 0.0, M_PI}, 1.2);
        }
        if (!joined && last && last->state == LineState::kInLine) joined = w->robot;
      });
  ASSERT_TRUE(joined) << t.States();
  EXPECT_NEAR(joined->x, Spacing(f.model), 0.1) << t.States();
  EXPECT_NEAR(joined->y, 0.0, 0.1);
}

TEST(StandInLine, BacksUpWhenThePersonAheadBacksIntoItsSpace) {
  Fixture f;
  f.Line(1);
  auto sil = f.Make();
  std::optional<Pose2> joined;
  double backed_at = 0;
  const double closest = social::ClosestDistance(f.model.space(), 0.0, M_PI);
  const Trace t =
      Simulate(&f.world, &sil, 200, [&](World* w, const StandInLineOutput* last, auto*) {
        if (!joined && last && last->state == LineState::kInLine) {
          joined = w->robot;
          backed_at = w->t + 5;
          // They step back to 10 cm inside the robot's closest distance.
          w->people[0].WalkTo(backed_at, {w->robot.x - (closest - 0.1), 0.0, M_PI}, 0.3);
        }
      });
  ASSERT_TRUE(joined) << t.States();
  bool reversed = false;
  for (size_t i = 0; i < t.out.size(); ++i) {
    if (t.time[i] > backed_at && t.out[i].velocity && t.out[i].velocity->v < 0) reversed = true;
  }
  EXPECT_TRUE(reversed) << t.States();
  // It backed away from the head and restored at least the closest distance.
  EXPECT_GT(f.world.robot.x, joined->x + 0.05);
  EXPECT_GT(Distance(f.world.robot, f.world.people[0].At(f.world.t)), closest);
  EXPECT_EQ(t.last().state, LineState::kInLine) << t.States();
}

TEST(StandInLine, MovesUpWhenThePersonAheadMovesUp) {
  Fixture f;
  f.Line(2);
  auto sil = f.Make();
  std::optional<Pose2> joined;
  const Trace t =
      Simulate(&f.world, &sil, 250, [&](World* w, const StandInLineOutput* last, auto*) {
        if (!joined && last && last->state == LineState::kInLine) {
          joined = w->robot;
          w->people[1].WalkTo(w->t + 2, {Spacing(f.model) - 0.4, 0.0, M_PI}, 0.3);
        }
      });
  ASSERT_TRUE(joined) << t.States();
  EXPECT_NEAR(f.world.robot.x, joined->x - 0.4, f.options.spacing_deadband_m + 0.02);
}

TEST(StandInLine, LegsAtTheCounterAreAPersonNotTheHead) {
  // The robot ends up right behind the person being served: legs within the counter stop
  // distance must not be taken for the counter.
  Fixture f;
  f.Line(1);
  f.options.counter_stop_distance_m = 0.8;  // legs of the person ahead come within this
  auto sil = f.Make();
  std::optional<double> joined_t;
  const Trace t =
      Simulate(&f.world, &sil, 400, [&](World* w, const StandInLineOutput* last, auto*) {
        if (!joined_t && last && last->state == LineState::kInLine) {
          joined_t = w->t;
          w->people[0].leave = w->t + 60;
        }
      });
  ASSERT_TRUE(joined_t) << t.States();
  ASSERT_TRUE(t.last().done) << t.States();
  EXPECT_GT(t.time.back(), *joined_t + 60);  // not done before the person left
  EXPECT_NE(t.last().reason.find("counter"), std::string::npos);
}

// "Excuse me, are you in line?": someone behind the head, 0.5 m off the line's axis, still.
struct OffAxisFixture : Fixture {
  OffAxisFixture() {
    options.still_time_s = 20;
    world.Add({0, 0, M_PI});  // being served, for a long time
    const double d = Spacing(model);
    world.Add({std::sqrt(d * d - 0.25), -0.5, M_PI - std::atan2(0.5, std::sqrt(d * d - 0.25))});
  }
};

Trace RunWithAnswer(OffAxisFixture* f, StandInLine* sil, Answer answer, double max_time,
                    std::optional<Pose2>* joined) {
  return Simulate(&f->world, sil, max_time,
                  [&](World* w, const StandInLineOutput* last, StandInLineInput* in) {
                    if (!*joined && last && last->state == LineState::kInLine) *joined = w->robot;
                    if (last && last->speech) in->answer = answer;  // answered on the next cycle
                  });
}

TEST(StandInLine, AsksAStillPersonOffTheAxisAndPassesWhenTheyAreNotInLine) {
  OffAxisFixture f;
  auto sil = f.Make();
  std::optional<Pose2> joined;
  const Trace t = RunWithAnswer(&f, &sil, Answer::kNo, 200, &joined);
  ASSERT_TRUE(joined) << t.States();
  ASSERT_EQ(t.Speech().size(), 1U) << t.States();
  EXPECT_EQ(t.Speech()[0], "Excuse me, are you in line?");
  EXPECT_TRUE(t.Visited(LineState::kPass)) << t.States();
  // It asked only after they had been still for the option's time.
  const auto* ask = t.First(LineState::kAskInLine);
  ASSERT_NE(ask, nullptr);
  // Now behind the person being served, on the line's axis.
  EXPECT_EQ(t.last().state, LineState::kInLine) << t.States();
  EXPECT_NEAR(f.world.robot.x, Spacing(f.model), 0.12) << t.States();
  EXPECT_NEAR(f.world.robot.y, 0.0, 0.12);
  EXPECT_EQ(sil.line().size(), 1U);
}

TEST(StandInLine, StaysBehindAStillPersonWhoSaysTheyAreInLine) {
  OffAxisFixture f;
  auto sil = f.Make();
  std::optional<Pose2> joined;
  const Trace t = RunWithAnswer(&f, &sil, Answer::kYes, 200, &joined);
  ASSERT_TRUE(joined) << t.States();
  EXPECT_EQ(t.Speech().size(), 1U) << t.States();  // asked once, not again
  EXPECT_FALSE(t.Visited(LineState::kPass)) << t.States();
  EXPECT_EQ(t.last().state, LineState::kInLine);
  EXPECT_LT(Distance(f.world.robot, *joined), 0.1);
}

TEST(StandInLine, DoesNotAskAStillPersonOnTheAxis) {
  Fixture f;
  f.options.still_time_s = 20;
  f.Line(2);
  auto sil = f.Make();
  const Trace t = Simulate(&f.world, &sil, 200);
  EXPECT_TRUE(t.Visited(LineState::kInLine)) << t.States();
  EXPECT_TRUE(t.Speech().empty()) << t.States();
}

TEST(StandInLine, OneLineToSeveralServersGoesToTheServerThatFrees) {
  Fixture f;
  f.world.counter.reset();  // a queue post, no counter
  f.Line(2);
  auto task = OneLine();
  task.services[0].servers = {{-1.5, -1.2, M_PI}, {-1.5, 1.2, M_PI}};
  auto sil = f.Make(task);
  bool advanced = false;
  double head_t = -1;
  const double free_after = 20;
  const Trace t = Simulate(&f.world, &sil, 600,
                           [&](World* w, const StandInLineOutput* last, StandInLineInput* in) {
                             if (!advanced && last && last->state == LineState::kInLine) {
                               advanced = true;
                               AdvanceLine(w, f.slots, f.ids, w->t + 5, 10);
                             }
                             if (head_t < 0 && last && last->state == LineState::kWaitForServer)
                               head_t = w->t;
                             in->servers_free = {false, head_t >= 0 && w->t > head_t + free_after};
                           });
  ASSERT_TRUE(t.last().done) << t.States();
  ASSERT_GE(head_t, 0) << t.States();
  ASSERT_TRUE(t.last().server);
  EXPECT_EQ(*t.last().server, 1);
  // Waited at the head until the server freed.
  const auto* go = t.First(LineState::kGoToServer);
  ASSERT_NE(go, nullptr);
  EXPECT_NEAR(f.world.robot.x, -1.5, 0.11);
  EXPECT_NEAR(f.world.robot.y, 1.2, 0.11);
  double left_head_t = 0;
  for (size_t i = 0; i < t.out.size(); ++i) {
    if (t.out[i].state == LineState::kGoToServer) {
      left_head_t = t.time[i];
      break;
    }
  }
  EXPECT_GE(left_head_t, head_t + free_after);
}

// A line feeding several servers has its head at the point of service (a "wait here" post):
// whoever walks on from there is going to a server, not ahead in line. The robot moving up
// behind them stops at the post and waits there for a free server, however long both are busy,
// instead of following them to a till.
TEST(StandInLine, MovingUpToAPostDoesNotFollowThePersonAheadToATill) {
  Fixture f;
  f.world.counter.reset();  // a queue post, no counter
  f.Line(2);
  auto task = OneLine();
  const Pose2 till_a{-1.6, -0.3, M_PI}, till_b{-1.6, 0.3, M_PI};
  task.services[0].servers = {till_a, till_b};
  auto sil = f.Make(task);
  bool scripted = false;
  double closest_till = 1e9;
  const Trace t = Simulate(
      &f.world, &sil, 400, [&](World* w, const StandInLineOutput* last, StandInLineInput* in) {
        if (!scripted && last && last->state == LineState::kInLine) {
          scripted = true;
          // The head walks to till A and is served there for good; the
          // second moves up to the post, waits, then walks to till B.
          w->people[f.ids[0]].WalkTo(w->t + 5, till_a, 0.3);
          w->people[f.ids[1]].WalkTo(w->t + 8, f.slots[0], 0.5);
          w->people[f.ids[1]].WalkTo(w->t + 25, till_b, 0.3);
        }
        closest_till = std::min(closest_till,
                                std::min(Distance(w->robot, till_a), Distance(w->robot, till_b)));
        in->servers_free = {false, false};
      });
  ASSERT_TRUE(scripted) << t.States();
  EXPECT_EQ(t.last().state, LineState::kWaitForServer) << t.States();
  EXPECT_LT(std::hypot(f.world.robot.x, f.world.robot.y), 0.35) << t.States();
  EXPECT_GT(closest_till, 1.0) << t.States();
}

// Something at the till (the counter's edge, a customer stepping away) keeps the robot `short`
// metres from the server's place: within server_reach_m it is served there once it has come no
// closer for server_settle_s; further off it keeps trying until go_to_server times out.
TEST(StandInLine, AServerPlaceBlockedCloseByIsReachedAndFarOffIsNot) {
  for (const double short_m : {0.2, 0.5}) {
    Fixture f;
    f.world.counter.reset();
    f.Line(1);
    auto task = OneLine();
    const Pose2 server{-1.5, 1.2, M_PI};
    task.services[0].servers = {server};
    auto sil = f.Make(task);
    double go_t = -1;
    const Trace t = Simulate(
        &f.world, &sil, 400, [&](World* w, const StandInLineOutput* last, StandInLineInput* in) {
          if (!last) return;
          if (last->state == LineState::kInLine) {
            AdvanceLine(w, f.slots, f.ids, w->t, 10);
          }
          in->servers_free = {last->state == LineState::kWaitForServer ||
                              last->state == LineState::kGoToServer};
          if (last->state != LineState::kGoToServer) return;
          if (go_t < 0) go_t = w->t;
          const Eigen::Vector2d to(w->robot.x - server.x, w->robot.y - server.y);
          if (to.norm() < short_m) {  // held back at short_m
            w->robot.x = server.x + to.x() / to.norm() * short_m;
            w->robot.y = server.y + to.y() / to.norm() * short_m;
          }
        });
    ASSERT_GE(go_t, 0) << t.States();
    if (short_m < f.options.server_reach_m) {
      ASSERT_TRUE(t.last().done) << t.States();
      EXPECT_NE(t.last().reason.find("short"), std::string::npos) << t.last().reason;
      EXPECT_NEAR(Distance(f.world.robot, server), short_m, 0.03);
    } else {
      EXPECT_FALSE(t.last().done) << t.States();
      EXPECT_TRUE(t.last().failed) << t.States();
      EXPECT_NE(t.last().reason.find("go_to_server: time-out"), std::string::npos)
          << t.last().reason;
    }
  }
}

TEST(StandInLine, ChoosesTheLineWithTheShortestExpectedWait) {
  for (int slow_second = 0; slow_second < 2; ++slow_second) {
    Fixture f;
    f.world.counter.reset();
    f.world.camera_range = 8;  // sees both lines from where it chooses
    f.world.robot = {6.0, 2.0, M_PI};
    const double d = Spacing(f.model);
    for (const auto& s : LineSlots({0, 0}, 0.0, 3, d)) f.world.Add(s);
    for (const auto& s : LineSlots({0, 4}, 0.0, 1, d)) f.world.Add(s);
    StandInLineTask task = OneLine({0, 0});
    task.services.push_back(OneLine({0, 4}).services[0]);
    task.services[1].side = -1;
    task.services[1].mean_service_s = slow_second ? 240 : 60;  // 3 x 60 s vs 1 x 240 s
    auto sil = f.Make(task);
    const Trace t = Simulate(&f.world, &sil, 5);
    ASSERT_EQ(t.last().state, LineState::kApproach) << t.States();
    EXPECT_EQ(t.last().service, slow_second ? 0 : 1) << t.States();
    ASSERT_TRUE(t.last().goal);
    EXPECT_NEAR(t.last().goal->y, slow_second ? 1.5 : 2.5, 1e-9);
  }
}

TEST(StandInLine, TimeOutsFailWithTheStateNamed) {
  {
    Fixture f;
    f.world.obey_goals = false;  // stuck: never reaches the view point
    auto sil = f.Make();
    const Trace t = Simulate(&f.world, &sil, 500);
    ASSERT_TRUE(t.last().failed) << t.States();
    EXPECT_EQ(t.last().reason.rfind("approach: time-out", 0), 0U) << t.last().reason;
    // approach_s plus approach_s_per_m for each metre from the start to the view pose.
    const std::optional<Pose2> view = t.FirstGoal(LineState::kApproach);
    ASSERT_TRUE(view.has_value());
    const double distance =  // the robot is stuck where it started
        std::hypot(view->x - t.robot.front().x, view->y - t.robot.front().y);
    EXPECT_GT(distance, 1.0);
    EXPECT_NEAR(t.time.back(),
                f.options.timeouts.approach_s + f.options.timeouts.approach_s_per_m * distance,
                1.0);
  }
  {
    Fixture f;
    f.world.detections = false;  // the camera never delivers
    auto sil = f.Make();
    const Trace t = Simulate(&f.world, &sil, 500);
    ASSERT_TRUE(t.last().failed) << t.States();
    EXPECT_EQ(t.last().reason.rfind("look: time-out", 0), 0U) << t.last().reason;
  }
  {
    Fixture f;
    f.options.max_looks = 2;
    f.Line(6);
    auto sil = f.Make();
    const Trace t = Simulate(&f.world, &sil, 500);
    ASSERT_TRUE(t.last().failed) << t.States();
    EXPECT_NE(t.last().reason.find("beyond 2 looks"), std::string::npos) << t.last().reason;
  }
}

TEST(StandInLineOptions, LoadsKeysRejectsUnknownOnesAndBadValues) {
  auto r = OptionReader::FromString(
      "look_distance_m: 1.2\nfront: {cone_rad: 0.3}\ntimeouts: {look_s: 7}\n", "b.yaml");
  const auto o = StandInLineOptions::Load(r);
  EXPECT_DOUBLE_EQ(o.look_distance_m, 1.2);
  EXPECT_DOUBLE_EQ(o.front.cone_rad, 0.3);
  EXPECT_DOUBLE_EQ(o.timeouts.look_s, 7);
  EXPECT_DOUBLE_EQ(o.max_speed_mps, 0.2);  // paper default kept
  auto unknown = OptionReader::FromString("timeouts: {lok_s: 7}\n", "b.yaml");
  try {
    StandInLineOptions::Load(unknown);
    FAIL() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("timeouts.lok_s"), std::string::npos) << e.what();
  }
  auto bad = OptionReader::FromString("max_speed_mps: -1\n", "b.yaml");
  try {
    StandInLineOptions::Load(bad);
    FAIL() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("max_speed_mps"), std::string::npos) << e.what();
  }
}

TEST(StandInLineTask, BadTasksThrow) {
  auto model = scenario::DefaultModel();
  EXPECT_THROW(StandInLine(StandInLineOptions{}, model, StandInLineTask{}), std::invalid_argument);
  auto task = OneLine();
  task.services[0].side = 0;
  EXPECT_THROW(StandInLine(StandInLineOptions{}, model, task), std::invalid_argument);
  task = OneLine({std::nan(""), 0});
  EXPECT_THROW(StandInLine(StandInLineOptions{}, model, task), std::invalid_argument);
}

}  // namespace
}  // namespace stand_in_line::behavior
