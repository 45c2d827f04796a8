// The simulated world of a scenario: the initial line settles at personal-space
// spacing, arrivals join the end, the line moves up on service, the person behind the robot keeps
// their distance from it, the attendant serves a coffee into the holder, people answer "are you
// in line?", the rendered stereo shows the line where it stands, and a seed fixes everything.
//
// All scenarios are on the shipped foyer map (data/maps/README.md): the kiosk's served customer
// stands at (34.9, 4.5) facing the counter (+x); the line extends west (-x).

#include "stand_in_line/sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stand_in_line/behavior/cup_detector.h"
#include "stand_in_line/perception/people_detector.h"
#include "stand_in_line/sim/scenario.h"
#include "stand_in_line/sim/trial.h"
#include "stand_in_line/social/personal_space.h"

namespace stand_in_line::sim {
namespace {

const std::string kSource = SIL_SOURCE_DIR;
constexpr double kServiceX = 34.9, kServiceY = 4.5;

const TrialConfig& Config() {
  static const TrialConfig config = TrialConfig::Load(kSource);
  return config;
}

struct Spec {
  int people_in_line = 3;
  std::string service_time = "[1000, 1000]";  // [s] nobody is served unless asked for
  std::string robot_start = "[30.0, 5.6, 0.0]";
  std::string extra;  // more top-level keys (arrivals, bystanders, ...)
};

Spec Line(int people, const std::string& service_time = "[1000, 1000]") {
  Spec s;
  s.people_in_line = people;
  s.service_time = service_time;
  return s;
}

std::string Yaml(const Spec& s) {
  std::ostringstream y;
  y << "map: data/maps/foyer.yaml\n"
    << "service_points:\n"
    << "  - name: kiosk\n"
    << "    pose: [" << kServiceX << ", " << kServiceY << ", 0.0]\n"
    << "    line_direction: 3.14159265\n"
    << "    people_in_line: " << s.people_in_line << "\n"
    << "    service_time_s: " << s.service_time << "\n"
    << "robot: {start: " << s.robot_start << "}\n"
    << s.extra << "time_limit_s: 300\n";
  return y.str();
}

Scenario Parse(const Spec& s) { return Scenario::FromString(Yaml(s), "test.yaml", kSource); }

std::unique_ptr<Simulation> Make(const Scenario& scenario, std::uint64_t seed = 1,
                                 SimulationOptions options = Config().simulation) {
  const TrialConfig& c = Config();
  return std::make_unique<Simulation>(scenario, *c.model, options, c.crowd, c.base, c.robot.space,
                                      seed);
}

void Advance(Simulation* sim, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / sim->ControlPeriod()));
  for (int i = 0; i < steps; ++i) sim->Step();
}

double Dist(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// `behind` stands at a distance to `ahead` between the closest and the farthest personal-space
// distance for their two poses (the paper's model of queueing).
void ExpectPersonalSpaceGap(const Pose2& behind, const Pose2& ahead, const std::string& who) {
  const social::PersonalSpace& space = Config().robot.space;
  const double gap = Dist(behind, ahead);
  EXPECT_GE(gap, social::ClosestDistance(space, behind, ahead) - 0.02) << who;
  EXPECT_LE(gap, social::FarthestDistance(space, behind, ahead) + 0.02) << who;
}

// Each person in line stands behind the one ahead (further along the line) at personal-space
// spacing, close to their spot.
void ExpectSettledLine(const Simulation& sim) {
  const Crowd& crowd = sim.crowd(0);
  const std::vector<int> order = crowd.LineOrder();
  for (size_t k = 1; k < order.size(); ++k) {
    const Pose2 me = crowd.Pose(order[k]), ahead = crowd.Pose(order[k - 1]);
    const std::string who = "place " + std::to_string(k) + " at t = " + std::to_string(sim.Time());
    EXPECT_GT(crowd.ArcLength({me.x, me.y}), crowd.ArcLength({ahead.x, ahead.y}) + 0.3) << who;
    EXPECT_NEAR(me.y, kServiceY, 0.02) << who;  // on the straight line
    EXPECT_LT(Dist(me, crowd.Spot(order[k])), 0.05) << who;
    ExpectPersonalSpaceGap(me, ahead, who);
  }
}

TEST(Simulation, InitialLineSettlesAtPersonalSpaceSpacing) {
  const Scenario scenario = Parse(Line(4));
  const auto sim = Make(scenario);
  EXPECT_DOUBLE_EQ(sim->Time(), 0.0);
  ASSERT_EQ(sim->NumLines(), 1);
  const Crowd& crowd = sim->crowd(0);
  const std::vector<int> order = crowd.LineOrder();
  ASSERT_EQ(order.size(), 4u);
  // The head stands at the service pose, being served.
  const Pose2 head = crowd.Pose(order[0]);
  EXPECT_NEAR(head.x, kServiceX, 0.05);
  EXPECT_NEAR(head.y, kServiceY, 0.05);
  EXPECT_TRUE(crowd.IsBeingServed(order[0]));
  ExpectSettledLine(*sim);

  // The ground truth agrees with the crowd, person by person.
  ASSERT_EQ(sim->People().size(), 4u);
  for (int m = 0; m < 4; ++m) {
    const SimPerson& p = sim->People().at(sim->WorldIndex(0, m));
    EXPECT_EQ(p.line, 0);
    EXPECT_EQ(p.member, m);
    EXPECT_EQ(p.role, SimPerson::Role::kInLine);
    EXPECT_DOUBLE_EQ(p.spec.x, crowd.Pose(m).x);
    EXPECT_DOUBLE_EQ(p.spec.y, crowd.Pose(m).y);
    EXPECT_GE(p.spec.height_m, scenario.people.height_min_m);
    EXPECT_LE(p.spec.height_m, scenario.people.height_max_m);
  }
}

// Regression (found by this test): the warm-up used to serve the head, who then left warmup_s
// early, or before time 0 with a short service; the crowd's attendant is now off during the
// warm-up (Crowd::SetServing) and the head's service starts at time 0.
TEST(Simulation, WarmUpDoesNotServeAnybody) {
  {
    const auto sim = Make(Parse(Line(3, "[2, 2]")));
    EXPECT_EQ(sim->crowd(0).LineOrder().size(), 3u);
    EXPECT_EQ(std::count_if(sim->People().begin(), sim->People().end(),
                            [](const SimPerson& p) { return p.role == SimPerson::Role::kInLine; }),
              3);
  }
  // An 8 s service from time 0 ends at 8 s, not 8 s after the warm-up began.
  const auto sim = Make(Parse(Line(2, "[8, 8]")));
  const int head = sim->crowd(0).LineOrder().front();
  while (sim->crowd(0).LineOrder().front() == head && sim->Time() < 10.0) sim->Step();
  EXPECT_GE(sim->Time(), 8.0 - 1e-6);
}

// An arrival appears 5 m beyond the end: where the robot stands, they appear closer to the end,
// clear of it, and never inside it (generated coffee seed 9: a newcomer appeared overlapping the
// robot crossing the line's axis, a collision the robot could not have avoided).
TEST(Simulation, ArrivalsDoNotAppearOnTheRobot) {
  Spec spec = Line(2);
  spec.robot_start = "[28.4, 4.5, 0.0]";  // the end (34.9 - 2 x 0.75) less 5 m
  spec.extra = "arrivals: {times_s: [2.0]}\n";
  const auto sim = Make(Parse(spec));
  Advance(sim.get(), 2.1);
  ASSERT_EQ(sim->Arrivals(), 1);
  const Crowd& crowd = sim->crowd(0);
  const int first = crowd.LineOrder().back();
  const Pose2 appeared = crowd.Pose(first);
  EXPECT_GE(Dist(appeared, sim->TruePose()), Config().model->BaseRadius() + 0.5);
  EXPECT_GT(appeared.x, sim->TruePose().x);           // closer to the end, not beyond the robot
  EXPECT_GT(Dist(appeared, crowd.Spot(first)), 2.0);  // still beyond the end
  EXPECT_GT(sim->PersonClearance(), 0.3);
}

// Where they come in by a fixed door (`from`) and the robot stands in it, they wait until it
// has gone, and then come in.
TEST(Simulation, ArrivalsByADoorTheRobotStandsInWait) {
  Spec spec = Line(2);
  spec.robot_start = "[28.4, 4.5, 0.0]";
  spec.extra = "arrivals: {times_s: [2.0, 2.5], from: [28.4, 4.5]}\n";
  const auto sim = Make(Parse(spec));
  Advance(sim.get(), 4.0);
  EXPECT_EQ(sim->Arrivals(), 0);
  EXPECT_EQ(sim->crowd(0).LineOrder().size(), 2u);
  for (int i = 0; i < 80 && sim->Arrivals() == 0; ++i) {  // backs away at 0.2 m/s
    sim->Command(-0.2, 0.0);
    sim->Step();
  }
  EXPECT_EQ(sim->Arrivals(), 1);  // the first; the second waits until the first has moved on
  EXPECT_GE(Dist(sim->TruePose(), Pose2{28.4, 4.5, 0.0}), Config().model->BaseRadius() + 0.5);
  sim->Command(0.0, 0.0);
  Advance(sim.get(), 10.0);
  EXPECT_EQ(sim->Arrivals(), 2);
  EXPECT_EQ(sim->crowd(0).LineOrder().size(), 4u);
}

TEST(Simulation, ArrivalsJoinTheEndOfTheLine) {
  Spec spec = Line(2);
  spec.extra = "arrivals: {times_s: [2.0, 4.0]}\n";
  const auto sim = Make(Parse(spec));
  const Crowd& crowd = sim->crowd(0);
  const std::vector<int> initial = crowd.LineOrder();
  ASSERT_EQ(initial.size(), 2u);
  Advance(sim.get(), 1.9);
  EXPECT_EQ(sim->Arrivals(), 0);
  EXPECT_EQ(crowd.LineOrder().size(), 2u);
  Advance(sim.get(), 0.2);  // t = 2.1
  EXPECT_EQ(sim->Arrivals(), 1);
  std::vector<int> order = crowd.LineOrder();
  ASSERT_EQ(order.size(), 3u);
  EXPECT_EQ(order[0], initial[0]);
  EXPECT_EQ(order[1], initial[1]);
  const int first = order[2];  // the newcomer is last
  EXPECT_EQ(first, 2);
  // They appear beyond the line's end, not in it.
  const Pose2 appeared = crowd.Pose(first);
  EXPECT_GT(Dist(appeared, crowd.Spot(first)), 2.0);
  EXPECT_EQ(sim->People().at(sim->WorldIndex(0, first)).role, SimPerson::Role::kInLine);

  Advance(sim.get(), 2.0);  // t = 4.1: the second comes, behind the first
  order = crowd.LineOrder();
  ASSERT_EQ(order.size(), 4u);
  EXPECT_EQ(sim->Arrivals(), 2);
  EXPECT_EQ(order[2], first);
  EXPECT_EQ(order[3], 3);

  Advance(sim.get(), 16.0);  // they walk in and stand behind the last person
  EXPECT_EQ(crowd.LineOrder(), order);
  ExpectSettledLine(*sim);
  const Pose2 last = crowd.Pose(order[1]), a = crowd.Pose(order[2]);
  EXPECT_LT(a.x, last.x - 0.3);  // west of the one who was last
}

TEST(Simulation, LineMovesUpOnService) {
  const auto sim = Make(Parse(Line(3, "[6, 6]")));
  const Crowd& crowd = sim->crowd(0);
  const std::vector<int> before = crowd.LineOrder();
  ASSERT_GE(before.size(), 2u);
  const double second_s = crowd.ArcLength({crowd.Pose(before[1]).x, crowd.Pose(before[1]).y});
  const double last_s = crowd.ArcLength({crowd.Pose(before.back()).x, crowd.Pose(before.back()).y});
  EXPECT_GT(second_s, 0.5);

  // Served within 6 s (minus what the warm-up served), the head leaves ...
  double t_left = -1;
  for (int i = 0; i < 80 && t_left < 0; ++i) {
    sim->Step();
    if (crowd.LineOrder().front() != before[0]) t_left = sim->Time();
  }
  ASSERT_GT(t_left, 0.0) << "the head was never served";
  EXPECT_LE(t_left, 6.0 + 1e-6);
  const std::vector<int> after = crowd.LineOrder();
  ASSERT_EQ(after.size(), before.size() - 1);
  EXPECT_TRUE(std::equal(after.begin(), after.end(), before.begin() + 1));

  // ... and everyone walks up one place: the second to the service pose, the rest behind.
  Advance(sim.get(), 3.0);
  const Pose2 head = crowd.Pose(after[0]);
  EXPECT_NEAR(head.x, kServiceX, 0.05);
  EXPECT_NEAR(head.y, kServiceY, 0.05);
  EXPECT_TRUE(crowd.IsBeingServed(after[0]));
  const Pose2 tail = crowd.Pose(after.back());
  EXPECT_LT(crowd.ArcLength({tail.x, tail.y}), last_s - 0.4);
  ExpectSettledLine(*sim);
  // The served person walked off sideways, out of the line.
  const Pose2 gone = crowd.Pose(before[0]);
  EXPECT_GT(std::abs(gone.y - kServiceY), 1.0);
}

TEST(Simulation, PersonBehindTheRobotKeepsTheirDistanceFromIt) {
  // One person at the counter; the robot stands behind them on the line's axis; an arrival
  // joins behind the robot.
  Spec spec = Line(1);
  spec.robot_start = "[33.7, 4.5, 0.0]";
  spec.extra = "arrivals: {times_s: [1.0]}\n";
  const auto sim = Make(Parse(spec));
  sim->SetRobotInLine(0, 1);
  EXPECT_EQ(sim->RobotLine(), std::optional<int>(0));
  EXPECT_EQ(sim->RobotPlace(), 1);
  Advance(sim.get(), 19.0);
  const Crowd& crowd = sim->crowd(0);
  const std::vector<int> order = crowd.LineOrder();
  ASSERT_EQ(order.size(), 2u);
  const Pose2 was = crowd.Pose(order[1]);
  Advance(sim.get(), 1.0);
  const Pose2 r = sim->TruePose();
  const Pose2 robot{r.x, r.y, r.yaw};
  const Pose2 head = crowd.Pose(order[0]), behind = crowd.Pose(order[1]);
  // Behind the robot (further along the line), at personal-space spacing from the robot's pose,
  // and standing still there (not pressing on towards the spot behind the head, where the robot
  // stands). Walkers keep 0.15 m from the base, so they may stop short of their spot.
  EXPECT_GT(crowd.ArcLength({behind.x, behind.y}), crowd.ArcLength({r.x, r.y}) + 0.3);
  ExpectPersonalSpaceGap(behind, robot, "the person behind the robot");
  EXPECT_LT(Dist(behind, was), 0.01);
  EXPECT_NEAR(behind.y, kServiceY, 0.05);
  EXPECT_GT(Dist(behind, head), Dist(robot, head) + 0.5);
  // (The gap to the body's nearest surface: drawn bodies differ, e.g. folded forearms reach
  // 0.1 m ahead of the chest.)
  EXPECT_GT(sim->PersonClearance(), 0.15);
  EXPECT_EQ(sim->RobotPlace(), 1);

  // Out of the line again, the person closes up behind the head.
  sim->SetRobotInLine(std::nullopt, 0);
  EXPECT_FALSE(sim->RobotLine().has_value());
  EXPECT_EQ(sim->RobotPlace(), 0);
}

TEST(Simulation, AttendantPutsTheOrderedCoffeeInTheHolder) {
  Spec spec = Line(0);
  spec.robot_start = "[34.9, 4.5, 0.0]";  // the robot is the served customer
  SimulationOptions options = Config().simulation;
  options.cup_delay_min_s = options.cup_delay_max_s = 4.0;
  const auto sim = Make(Parse(spec), 1, options);

  // Not in line: nobody takes the order, and the refusal says why.
  ASSERT_TRUE(sim->OrderRefusal());
  EXPECT_EQ(*sim->OrderRefusal(), "the robot is in no line");
  EXPECT_TRUE(Simulation::OrdersCoffee("One COFFEE, please."));
  EXPECT_FALSE(Simulation::OrdersCoffee("Is this the line?"));
  sim->Say("One coffee, please.");
  EXPECT_FALSE(sim->OrderTaken());
  Advance(sim.get(), 2.0);

  sim->SetRobotInLine(0, 0);
  sim->CommandPanTilt(0.0, 0.82);  // URDF convention: + = down; the coffee task's cup tilt
  Advance(sim.get(), 1.0);
  EXPECT_NEAR(sim->Tilt(), 0.82, 1e-9);
  behavior::CupDetector detector{behavior::CupDetectorOptions{}};
  const cv::Mat empty = sim->RenderHolderView();
  ASSERT_FALSE(empty.empty());
  detector.SetReference(empty);
  EXPECT_LT(detector.ChangedFraction(sim->RenderHolderView()), 0.01);

  EXPECT_FALSE(sim->OrderRefusal()) << *sim->OrderRefusal();
  const double said = sim->Time();
  sim->Say("Could I have a coffee please?");  // 6 words: 2.4 s of speech
  EXPECT_TRUE(sim->OrderTaken());
  EXPECT_EQ(sim->OrderRefusal().value_or(""), "already taken");
  EXPECT_TRUE(sim->Speaking());
  // The cup comes after the speech and the attendant's delay, not before.
  Advance(sim.get(), 6.0);
  EXPECT_FALSE(sim->CupInHolder()) << "t = " << sim->Time();
  EXPECT_FALSE(sim->Speaking());
  EXPECT_LT(detector.ChangedFraction(sim->RenderHolderView()), 0.01);
  while (!sim->CupInHolder() && sim->Time() < said + 10.0) sim->Step();
  ASSERT_TRUE(sim->CupInHolder());
  EXPECT_NEAR(sim->Time() - said, 6 / options.speech_words_per_s + 4.0, 0.15);

  const cv::Mat with_cup = sim->RenderHolderView();
  ASSERT_EQ(with_cup.size(), empty.size());
  EXPECT_GT(detector.ChangedFraction(with_cup), detector.options().changed_fraction);
  bool seen = false;
  for (int i = 0; i < detector.options().consecutive_frames; ++i) seen = detector.Update(with_cup);
  EXPECT_TRUE(seen);
}

// One line of `people` that waits at a post at (33.4, 3.5) and feeds the kiosk's two tills
// (data/scenarios/feeds.yaml).
Scenario FedLine(int people, const std::string& robot_start, const std::string& extra = "") {
  std::ostringstream y;
  y << "map: data/maps/foyer.yaml\n"
    << "service_points:\n"
    << "  - {name: queue, pose: [33.4, 3.5, 0.0], line_direction: 3.14159265,\n"
    << "     people_in_line: " << people << ", service_time_s: [1000, 1000],\n"
    << "     feeds: [kiosk, kiosk2]}\n"
    << "  - {name: kiosk, pose: [34.9, 4.5, 0.0]}\n"
    << "  - {name: kiosk2, pose: [34.9, 2.5, 0.0]}\n"
    << "robot: {start: " << robot_start << "}\n"
    << extra << "time_limit_s: 300\n";
  return Scenario::FromString(y.str(), "test.yaml", kSource);
}

TEST(Simulation, ALineFeedsItsServersWhichGetNoPeopleOfTheirOwn) {
  const auto sim = Make(FedLine(3, "[30.0, 5.6, 0.0]", "arrivals: {times_s: [1.0, 2.0]}\n"));
  EXPECT_TRUE(sim->IsLine(0));
  EXPECT_FALSE(sim->IsLine(1));
  EXPECT_FALSE(sim->IsLine(2));
  // After the warm-up the line of three waits at the post: nobody went to a till yet.
  EXPECT_EQ(sim->crowd(0).LineOrder().size(), 3u);
  EXPECT_EQ(sim->ServersFree(0), (std::vector<bool>{true, true}));
  EXPECT_TRUE(sim->ServersFree(1).empty());
  Advance(sim.get(), 10.0);
  // The first two are served at the two tills, the third waits at the post, and the arrivals
  // joined this line, not the tills.
  EXPECT_EQ(sim->Arrivals(), 2);
  EXPECT_EQ(sim->crowd(1).NumPeople(), 0);
  EXPECT_EQ(sim->crowd(2).NumPeople(), 0);
  const Crowd& crowd = sim->crowd(0);
  EXPECT_EQ(crowd.LineOrder().size(), 3u);
  EXPECT_EQ(sim->ServersFree(0), (std::vector<bool>{false, false}));
  const int head = crowd.LineOrder().front();
  EXPECT_LT(Dist(crowd.Pose(head), sim->scenario().service_points[0].pose), 0.05);
  for (int server = 0; server < 2; ++server) {
    const Pose2 till = sim->scenario().service_points[1 + server].pose;
    bool served = false;
    for (int m = 0; m < crowd.NumPeople(); ++m) {
      served = served || (crowd.ServerOf(m) == server && crowd.IsBeingServed(m) &&
                          Dist(crowd.Pose(m), till) < 0.05);
    }
    EXPECT_TRUE(served) << "server " << server;
  }
}

TEST(Simulation, ServedPeopleLeaveOverFreeFloorInEveryShippedScenario) {
  // Every exit of every line of every shipped scenario: each map cell within 0.2 m of the way
  // out is free floor (feeds.yaml's second till used to send people 3 m south through the
  // foyer's wall).
  const auto clear = [](const navigation::OccupancyMap& map, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    for (double f = 0.0; f <= 1.0; f += 0.01) {
      const Eigen::Vector2d p = a + f * (b - a);
      for (double dx = -0.2; dx <= 0.2 + 1e-9; dx += 0.05) {
        for (double dy = -0.2; dy <= 0.2 + 1e-9; dy += 0.05) {
          if (std::hypot(dx, dy) > 0.2 + 1e-9) continue;
          if (map.StateAt(p + Eigen::Vector2d(dx, dy)) != navigation::CellState::kFree) {
            return false;
          }
        }
      }
    }
    return true;
  };
  int exits = 0;
  for (const std::string name :
       {"empty", "straight_1", "straight_2", "straight_3", "straight_4", "straight_5", "straight_6",
        "backwards", "bent", "bystander", "late_arrival", "harsh", "feeds", "coffee",
        "coffee_quiet", "coffee_corridor", "coffee_harsh", "coffee_short"}) {
    const Scenario scenario = Scenario::Load(kSource + "/data/scenarios/" + name + ".yaml");
    const TrialConfig& c = Config();
    const Simulation sim(scenario, *c.model, c.simulation, c.crowd, c.base, c.robot.space, 1);
    for (int line = 0; line < static_cast<int>(scenario.service_points.size()); ++line) {
      if (!sim.IsLine(line)) continue;
      const Crowd& crowd = sim.crowd(line);
      const Pose2& at = scenario.service_points[line].pose;
      if (crowd.NumServers() == 0) {
        EXPECT_TRUE(clear(scenario.map, {at.x, at.y}, crowd.HeadExit())) << name;
        ++exits;
      }
      const std::vector<int> servers = scenario.Servers(line);
      for (int k = 0; k < crowd.NumServers(); ++k) {
        const Pose2& till = scenario.service_points[servers[k]].pose;
        EXPECT_TRUE(clear(scenario.map, {till.x, till.y}, crowd.ServerExit(k)))
            << name << " server " << k;
        ++exits;
      }
    }
  }
  EXPECT_EQ(exits, 19);
}

TEST(Simulation, TheAttendantTakesTheOrderAtAServerNotAtTheWaitSpot) {
  {
    const auto sim = Make(FedLine(0, "[33.4, 3.5, 0.0]"));  // the robot at the post, the head
    sim->SetRobotInLine(0, 0);
    EXPECT_GT(sim->DistanceToService(0), 1.7);
    ASSERT_TRUE(sim->OrderRefusal());
    EXPECT_NE(sim->OrderRefusal()->find("m from the point of service (served within 0.60 m)"),
              std::string::npos)
        << *sim->OrderRefusal();
    sim->Say("Could I have a coffee please?");
    EXPECT_FALSE(sim->OrderTaken());
  }
  const auto sim = Make(FedLine(2, "[34.9, 2.5, 0.0]"));      // the robot at the second till
  EXPECT_THROW(sim->SetRobotAtServer(1), std::out_of_range);  // not in the line
  sim->SetRobotInLine(0, 0);
  sim->SetRobotAtServer(1);
  EXPECT_LT(sim->DistanceToService(0), 0.01);
  // The two in line move up; only the first till is free for them.
  Advance(sim.get(), 10.0);
  EXPECT_EQ(sim->ServersFree(0), (std::vector<bool>{false, false}));
  const Crowd& crowd = sim->crowd(0);
  ASSERT_EQ(crowd.LineOrder().size(), 1u);
  EXPECT_EQ(crowd.ServerOf(crowd.LineOrder().front()), -1);
  EXPECT_GT(sim->PersonClearance(), 0.3);  // nobody came to the robot's till
  sim->Say("Could I have a coffee please?");
  EXPECT_TRUE(sim->OrderTaken());
  EXPECT_THROW(sim->SetRobotAtServer(2), std::out_of_range);
}

TEST(Simulation, TheCupStandsOutInTheHolderViewWhateverTheSeed) {
  // The render seed sets the holder's texture; the cup must change the view well past the
  // detector's threshold for every seed (with the holder's own material for the cup, seed 12
  // changed 4.8 % of the view against the 5 % threshold and the cup was never seen).
  Spec spec = Line(0);
  spec.robot_start = "[34.9, 4.5, 0.0]";
  SimulationOptions options = Config().simulation;
  options.cup_delay_min_s = options.cup_delay_max_s = 0.0;
  const behavior::CupDetectorOptions detector_options{};
  double lowest = 1.0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const auto sim = Make(Parse(spec), seed, options);
    sim->SetRobotInLine(0, 0);
    sim->CommandPanTilt(0.0, 0.82);
    Advance(sim.get(), 1.0);
    behavior::CupDetector detector{detector_options};
    detector.SetReference(sim->RenderHolderView());
    sim->Say("A coffee please.");
    while (!sim->CupInHolder() && sim->Time() < 10.0) sim->Step();
    ASSERT_TRUE(sim->CupInHolder()) << "seed " << seed;
    const double changed = detector.ChangedFraction(sim->RenderHolderView());
    lowest = std::min(lowest, changed);
    EXPECT_GT(changed, 1.5 * detector_options.changed_fraction) << "seed " << seed;
  }
  RecordProperty("lowest_changed_fraction", std::to_string(lowest));
}

// The judge's clearance is to the robot's bodies: the 0.80 m base at the heights its own contact
// test looks (down to the bump band), the cup holder on its front and the head. Backing up to
// someone holding a cup out, the bump band touches their feet first: the judge sees no contact
// before the base does, and sees it where the base does. (Measuring at 0.3, 1.0 and 1.35 m, as it
// did, it still saw a 6 cm gap when the base had touched.)
TEST(Simulation, JudgedContactIsWhereTheBaseTouches) {
  Spec spec = Line(2);
  spec.robot_start = "[27.0, 2.0, 3.14159]";  // facing away: the cup holder trails
  spec.extra =
      "bystanders: [[28.2, 2.0, 3.14159]]\n"
      "people: {lean_forward_deg: [0, 0], lean_side_deg: [0, 0], arms: [cup], "
      "coat_fraction: 0, bags: [none]}\n";
  const auto sim = Make(Parse(spec));
  const double start = sim->PersonClearance();
  EXPECT_GT(start, 0.3);
  double before = start;
  int steps = 0;
  while (!sim->Bumped() && steps < 400) {
    before = sim->PersonClearance();
    EXPECT_GT(before, 0.0) << "contact before the base touched, at x = " << sim->TruePose().x;
    sim->Command(-0.05, 0.0);
    sim->Step();
    ++steps;
  }
  ASSERT_TRUE(sim->Bumped()) << "the base never reached the bystander";
  EXPECT_LT(before, 0.02);  // touching where the base stops
  EXPECT_LT(sim->PersonClearance(), 0.02);
}

TEST(Simulation, AskedPeopleAnswerWhetherTheyAreInLine) {
  // A bystander 1.2 m in front of the robot, well away from the line.
  Spec spec = Line(2);
  spec.robot_start = "[27.0, 2.0, 0.0]";
  spec.extra = "bystanders: [[28.2, 2.0, 3.14159]]\n";
  const auto sim = Make(Parse(spec));
  EXPECT_EQ(sim->TakeAnswer(), behavior::Answer::kNone);
  sim->Say("Excuse me, are you in line?");  // 6 words: 2.4 s, then 1.5 s to answer
  const double answer_at =
      6 / Config().simulation.speech_words_per_s + Config().simulation.answer_delay_s;
  Advance(sim.get(), answer_at - 0.3);
  EXPECT_EQ(sim->TakeAnswer(), behavior::Answer::kNone);
  Advance(sim.get(), 0.5);
  EXPECT_EQ(sim->TakeAnswer(), behavior::Answer::kNo);
  EXPECT_EQ(sim->TakeAnswer(), behavior::Answer::kNone);  // taken once

  // The last of a line of two, 1.2 m in front of the robot.
  Spec line = Line(2);
  const auto probe = Make(Parse(line));
  const Pose2 last = probe->crowd(0).Pose(probe->crowd(0).LineOrder().back());
  std::ostringstream start;
  start << "[" << last.x - 1.2 << ", " << last.y << ", 0.0]";
  line.robot_start = start.str();
  const auto sim2 = Make(Parse(line));
  sim2->Say("Excuse me, are you in line?");
  Advance(sim2.get(), answer_at + 0.2);
  EXPECT_EQ(sim2->TakeAnswer(), behavior::Answer::kYes);

  // Nobody in front within reach: no answer.
  Spec away = Line(2);
  away.robot_start = "[27.0, 2.0, 3.14159]";  // facing west, away from everyone
  const auto sim3 = Make(Parse(away));
  sim3->Say("Excuse me, are you in line?");
  Advance(sim3.get(), answer_at + 0.5);
  EXPECT_EQ(sim3->TakeAnswer(), behavior::Answer::kNone);
}

TEST(Simulation, TheSameViewRendersTheSameImagesAndAnyMotionChangesIt) {
  // What the trial's frame reuse rests on: View() equal -> identical images, and every motion
  // that changes the images (people, the robot, the head) changes View().
  Spec spec = Line(2);
  spec.robot_start = "[33.9, 6.5, -1.5708]";
  const auto sim = Make(Parse(spec));
  const std::vector<double> view = sim->View();
  const Simulation::StereoFrame before = sim->RenderStereo();
  Advance(sim.get(), 1.0);  // the head is being served (for 1000 s): nobody moves, nor the robot
  ASSERT_EQ(sim->View(), view);
  const Simulation::StereoFrame after = sim->RenderStereo();
  EXPECT_EQ(cv::norm(before.images.left, after.images.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(before.images.right, after.images.right, cv::NORM_INF), 0.0);

  sim->CommandPanTilt(0.2, 0.0);
  sim->Step();
  EXPECT_NE(sim->View(), view) << "the head turned";
  sim->CommandPanTilt(0.0, 0.0);
  Advance(sim.get(), 1.0);
  ASSERT_EQ(sim->View(), view);
  sim->Command(0.1, 0.0);
  sim->Step();
  EXPECT_NE(sim->View(), view) << "the robot moved";

  // A person walking (the served head leaves) changes it too.
  Spec served = Line(2, "[3, 3]");
  served.robot_start = spec.robot_start;
  const auto still = Make(Parse(served));
  const std::vector<double> start = still->View();
  bool moved = false;
  for (int i = 0; i < 50 && !moved; ++i) {  // 5 s: past the service time
    still->Step();
    moved = still->View() != start;
  }
  EXPECT_TRUE(moved);
  EXPECT_LT(still->crowd(0).LineOrder().size(), 2u) << "the head was served and left";
}

TEST(Simulation, RenderedStereoShowsTheLineWhereItStands) {
  // The robot views a line of three from the side, ~2 m away, facing it.
  Spec spec = Line(3);
  spec.robot_start = "[33.9, 6.5, -1.5708]";
  const auto sim = Make(Parse(spec));
  const Simulation::StereoFrame frame = sim->RenderStereo();
  ASSERT_FALSE(frame.images.left.empty());
  EXPECT_EQ(frame.images.left.cols, Config().simulation.camera_width);
  EXPECT_NEAR(frame.calibration.baseline, Config().model->StereoBaseline(), 1e-12);
  const perception::PeopleDetector detector(Config().robot.perception);
  const perception::DetectionResult det =
      detector.Detect(frame.images.left, frame.images.right, frame.calibration, frame.mount);
  const Pose2 pose = sim->TruePose();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  std::vector<Eigen::Vector2d> seen;
  for (const perception::DetectedPerson& p : det.people) {
    const double bx = p.x + frame.camera_offset.x(), by = p.y + frame.camera_offset.y();
    seen.emplace_back(pose.x + c * bx - s * by, pose.y + s * bx + c * by);
  }
  std::ostringstream report;
  for (const auto& q : seen) report << " (" << q.x() << ", " << q.y() << ")";
  int found = 0;
  for (const SimPerson& person : sim->People()) {
    ASSERT_EQ(person.role, SimPerson::Role::kInLine);
    double best = 1e9;
    for (const auto& q : seen)
      best = std::min(best, std::hypot(q.x() - person.spec.x, q.y() - person.spec.y));
    EXPECT_LT(best, 0.2) << "person at (" << person.spec.x << ", " << person.spec.y
                         << "); detected:" << report.str();
    found += best < 0.2;
  }
  EXPECT_EQ(found, 3);
  EXPECT_EQ(seen.size(), 3u) << "detected:" << report.str();
}

TEST(Simulation, SameSeedSameWorldOtherSeedAnother) {
  Spec spec = Line(3);
  spec.extra = "arrivals: {rate_per_min: 6.0, start_s: 0}\nbystanders: [[31.0, 3.0, 1.0]]\n";
  const Scenario scenario = Parse(spec);
  const auto a = Make(scenario, 5), b = Make(scenario, 5), other = Make(scenario, 6);
  for (Simulation* sim : {a.get(), b.get(), other.get()}) {
    sim->Command(0.15, 0.2);
    Advance(sim, 3.0);
  }
  EXPECT_EQ(a->SonarRanges(), b->SonarRanges());
  EXPECT_EQ(a->Laser().ranges, b->Laser().ranges);
  EXPECT_EQ(a->TruePose().x, b->TruePose().x);
  EXPECT_EQ(a->TruePose().y, b->TruePose().y);
  EXPECT_EQ(a->Odometry().x, b->Odometry().x);
  EXPECT_EQ(a->Odometry().yaw, b->Odometry().yaw);
  ASSERT_EQ(a->People().size(), b->People().size());
  for (size_t i = 0; i < a->People().size(); ++i) {
    EXPECT_EQ(a->People()[i].spec.x, b->People()[i].spec.x) << i;
    EXPECT_EQ(a->People()[i].spec.y, b->People()[i].spec.y) << i;
    EXPECT_EQ(a->People()[i].spec.height_m, b->People()[i].spec.height_m) << i;
  }
  // Another seed: other noise, other people.
  EXPECT_NE(a->SonarRanges(), other->SonarRanges());
  EXPECT_NE(a->Odometry().x, other->Odometry().x);
  EXPECT_NE(a->People()[0].spec.height_m, other->People()[0].spec.height_m);
}

}  // namespace
}  // namespace stand_in_line::sim
