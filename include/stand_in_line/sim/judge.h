#pragma once

// The judge of a headless trial: it watches the simulated world's ground truth while the robot's
// software runs and says whether the robot stood in line properly. Success needs all of these:
//   - the robot is served at the head: it stands at the point of service with nobody ahead when
//     the behaviour reports done (line task) or the cup is delivered (coffee task). For a line
//     that feeds several servers (`feeds`) that is within serve_distance_m of one of its servers
//     (the wait spot is not enough), which it went to from the head of the line while nobody
//     was walking to or served at it;
//   - served after exactly the people who were in line before it entered — a person who had
//     joined (reached their place) and stands behind the robot when it enters is a line cut;
//   - never drove into a person: a contact that begins while the robot's base translates (or
//     the base driving against someone touching it) is the robot's collision and ends the
//     trial; one that begins while it stands or turns in place (a cylinder: its rim comes no
//     closer) is a person walking into it, counted (person_collisions) and logged, but not a
//     failure of the robot's;
//   - within the scenario's time limit.
// A wait behind a bystander that never moves ends in the behaviour's time-out or the time limit
// and is reported as such.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "stand_in_line/common/geometry.h"
#include "stand_in_line/sim/scenario.h"
#include "stand_in_line/sim/simulation.h"
#include "stand_in_line/social/personal_space.h"

namespace stand_in_line::sim {

struct TrialResult {
  std::uint64_t seed = 0;
  bool success = false;
  std::string reason;
  double time_s = 0;          // sim time at the end
  int collisions = 0;         // contacts with a person: robot_ + person_collisions
  int robot_collisions = 0;   // ... begun while the robot's base translated (see above)
  int person_collisions = 0;  // ... begun by a person walking into the standing robot
  int line_cuts = 0;          // people already in line the robot went ahead of
  // [m] Clearances, from the robot (its base's rim, cup holder or head) to a person's body
  // surface (Simulation::PersonClearance, capped at 1 m; <= 0 is contact), the smallest over the
  // run:
  // to anybody;
  double min_clearance_m = 1.0;
  // to people other than the robot's neighbours in line: while it stands in line (the judge saw
  // it enter and it is not at a server), the person directly ahead and the one directly behind
  // are left out; before it enters, the last person of the line it makes for, while the robot
  // is beyond them along the line (coming up behind them to join); else everybody counts;
  double min_clearance_others_m = 1.0;
  // to the person directly ahead while in line (-1: nobody was ever ahead of it in line).
  double min_clearance_ahead_m = -1;
  double spacing_error_m = 0;  // mean |gap to the one ahead - in-between distance|, in line
  int place_at_entry = -1;     // people ahead when the robot entered (-1: never entered)
  int served_before = 0;       // people served while the robot was in line
  int arrivals = 0;
  double distance_m = 0;        // travelled (true path)
  double odometry_error_m = 0;  // [m] of dead reckoning at the end
  // [m] of the robot's pose estimate (localization; position only, against the true pose each
  // control cycle): mean, 95th percentile and max over the run, and when it first came within
  // serve_distance_m of where it is served at the head of its line (-1: never).
  double localization_error_mean_m = 0;
  double localization_error_p95_m = 0;
  double localization_error_max_m = 0;
  double localization_error_at_counter_m = -1;
  int replans = 0;         // navigation re-plans
  int guard_stops = 0;     // control cycles in which base control stopped a translation
  bool delivered = false;  // coffee task: the cup came back to where it was ordered
  std::string final_state;
  std::vector<std::pair<std::string, double>> state_times;  // [s] per behaviour state

  // What happened, in order: state changes with their reasons, entering the line, people
  // served ahead, speech, the cup, the outcome. Each entry is (sim time [s], text).
  std::vector<std::pair<double, std::string>> log;

  nlohmann::ordered_json ToJson() const;
};

class Judge {
 public:
  // `result` (which it fills) and the scenario must outlive the judge.
  Judge(const Scenario& scenario, double serve_distance_m, social::PersonalSpace space,
        const Pose2& start, TrialResult* result);

  // Each cycle, before the world steps: the robot's estimate against the truth.
  void Localization(const Pose2& estimate, const Pose2& truth);

  // After the world stepped, with what the behaviour claims (`in_line`: it stands in line
  // `line`, a scenario index, or makes for it), the robot's estimate now and the velocity it
  // commanded for the step. Counts the distance, the contacts (whose), the clearances, the
  // robot's entry (then tells the simulation the robot's place in that line) and its spacing.
  // Log lines go to `log`; returns why the trial fails here (the robot's collision, a cut).
  std::optional<std::string> Observe(Simulation* sim, bool in_line, int line, const Pose2& estimate,
                                     const Velocity& command, std::vector<std::string>* log);

  // The behaviour reports done: success, and why.
  std::pair<bool, std::string> Done(const Simulation& sim, int line);

  // The trial ends: the final figures (spacing, odometry and localization means, arrivals).
  void Finish(const Simulation& sim, bool success, const std::string& reason,
              const std::string& final_state);

  bool Entered() const { return entered_; }

 private:
  const Scenario* scenario_;
  double serve_distance_m_;
  social::PersonalSpace space_;
  TrialResult* result_;
  Pose2 last_pose_;
  bool in_contact_ = false;         // a contact last cycle
  bool robot_contact_ = false;      // ... with the robot translating
  double v_before_ = 0;             // [m/s] the base's translational velocity last cycle
  std::vector<double> loc_errors_;  // [m] per cycle, for the percentile
  bool entered_ = false;
  double last_spacing_sample_ = 0;  // [s]
  double spacing_sum_ = 0;
  int spacing_samples_ = 0;
};

}  // namespace stand_in_line::sim
