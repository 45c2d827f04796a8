// Fuzzes the options loaders (OptionReader and every component's Options::Load, then the
// component's own validation) on one YAML text: each loader reads the whole document and each
// of its top-level sections, as config/*.yaml are laid out.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "stand_in_line/behavior/coffee_task.h"
#include "stand_in_line/behavior/stand_in_line.h"
#include "stand_in_line/control/pan_tilt.h"
#include "stand_in_line/navigation/navigator.h"
#include "stand_in_line/perception/people_detector.h"
#include "stand_in_line/robot/robot_config.h"
#include "stand_in_line/sim/base_motion.h"
#include "stand_in_line/sim/crowd.h"
#include "stand_in_line/sim/simulation.h"
#include "stand_in_line/sim/trial.h"
#include "stand_in_line/social/line_model.h"
#include "stand_in_line/social/personal_space.h"

namespace sil = stand_in_line;

namespace {

using Loader = std::function<void(sil::OptionReader&)>;

const std::vector<Loader>& Loaders() {
  static const std::vector<Loader> loaders = {
      [](sil::OptionReader& r) {
        const auto o = sil::perception::PerceptionOptions::Load(r);
        const sil::perception::PeopleDetector detector(o);
      },
      [](sil::OptionReader& r) { sil::navigation::NavigationOptions::Load(r); },
      [](sil::OptionReader& r) { sil::behavior::StandInLineOptions::Load(r); },
      [](sil::OptionReader& r) { sil::behavior::CoffeeTaskOptions::Load(r); },
      [](sil::OptionReader& r) {
        const auto o = sil::social::LineOptions::Load(r);
        const sil::social::LineModel model(sil::social::PersonalSpace::Default(), o);
      },
      [](sil::OptionReader& r) {
        const auto space = sil::social::PersonalSpace::Load(r);
        const sil::social::LineModel model(space, {});
      },
      [](sil::OptionReader& r) { sil::sim::SimulationOptions::Load(r); },
      [](sil::OptionReader& r) { sil::sim::CrowdOptions::Load(r); },
      [](sil::OptionReader& r) { sil::sim::BaseMotionOptions::Load(r); },
      [](sil::OptionReader& r) { sil::robot::RobotLoopOptions::Load(r); },
      [](sil::OptionReader& r) { sil::control::PanTiltOptions::Load(r); },
  };
  return loaders;
}

void Try(const Loader& load, const std::function<sil::OptionReader()>& make) {
  try {
    sil::OptionReader reader = make();
    load(reader);
    reader.Finish();
  } catch (const std::exception&) {
    // Refused with a message: the expected outcome for most inputs.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = sil::fuzz::Text(data, size);
  std::vector<std::string> sections;
  try {
    const YAML::Node root = YAML::Load(text);
    if (root.IsMap()) {
      for (const auto& item : root) sections.push_back(item.first.as<std::string>());
    }
  } catch (const std::exception&) {
  }
  for (const Loader& load : Loaders()) {
    Try(load, [&] { return sil::OptionReader::FromString(text, "fuzz.yaml"); });
    for (const std::string& key : sections) {
      Try(load, [&] { return sil::OptionReader::FromString(text, "fuzz.yaml").Child(key); });
    }
  }
  return 0;
}
