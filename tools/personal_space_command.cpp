// sil personal-space: fit the personal-space radii to trials (paper §2) and show the table.

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "args.h"
#include "commands.h"
#include "stand_in_line/social/personal_space.h"
#include "stand_in_line/social/plot.h"

namespace stand_in_line::tools {
namespace {

constexpr const char* kHelp =
    R"(usage: sil personal-space show [--space FILE] [--plot OUT.png]
       sil personal-space fit --trials T.csv [--out FILE] [--plot OUT.png]

show  prints the personal-space table (radii [m] towards 0, 45, ..., 315 deg from the front,
      counter-clockwise) of FILE (default: the built-in values, the same as
      data/personal_space.yaml); --plot draws both cases as a polar picture (paper Figure 3).
fit   estimates the table from trials as the paper does (§2): both people are assumed to have the
      same space, so each trial says radius(subject -> other) + radius(other -> subject) = distance
      for its case; the eight radii of each case are solved by linear least squares on the
      interpolation basis. Prints the table, the RMS and every trial's residual [m];
      --out writes the table as YAML (loadable with --space), --plot draws it.
      T.csv: header "subject_facing_deg,other_facing_deg,case,distance_m", then one trial a row;
      facings [deg] in a frame whose +x points from the subject to the other person (0 = subject
      faces the other; other_facing 180 = the other faces the subject, 0 = shows their back),
      case closest|farthest, distance between body centres [m]. '#' lines are comments.
)";

void PrintTable(const social::PersonalSpace& space, std::ostream& out) {
  out << "direction_deg  closest_m  farthest_m\n" << std::fixed << std::setprecision(4);
  for (int k = 0; k < social::kSpaceDirections; ++k) {
    out << std::setw(13) << k * 45 << std::setw(11) << space.closest[k] << std::setw(12)
        << space.farthest[k] << "\n";
  }
  out.unsetf(std::ios::floatfield);
}

void WritePlot(const social::PersonalSpace& space, const std::string& path) {
  bool written = false;
  try {
    written = cv::imwrite(path, social::DrawPersonalSpace(space));
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written) throw std::runtime_error("cannot write plot '" + path + "'");
}

}  // namespace

int RunPersonalSpace(const Args& args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    (args.empty() ? err : out) << kHelp;
    return args.empty() ? 2 : 0;
  }
  const std::string action = args[0];
  const Args rest(args.begin() + 1, args.end());
  if (action == "show") {
    const ArgParser p(rest, {"--space", "--plot"}, {"--help", "-h"});
    if (p.Flag("--help") || p.Flag("-h")) {
      out << kHelp;
      return 0;
    }
    const auto space = p.Has("--space") ? social::PersonalSpace::Load(p.Require("--space"))
                                        : social::PersonalSpace::Default();
    PrintTable(space, out);
    if (const auto path = p.Get("--plot")) WritePlot(space, *path);
    return 0;
  }
  if (action == "fit") {
    const ArgParser p(rest, {"--trials", "--out", "--plot"}, {"--help", "-h"});
    if (p.Flag("--help") || p.Flag("-h")) {
      out << kHelp;
      return 0;
    }
    const std::string trials_path = p.Require("--trials");
    const auto trials = social::ReadTrialsCsv(trials_path);
    const social::SpaceFit fit = social::FitPersonalSpace(trials);
    PrintTable(fit.space, out);
    out << "rms_closest_m " << fit.rms_closest << " (" << fit.trials_closest << " trials)\n"
        << "rms_farthest_m " << fit.rms_farthest << " (" << fit.trials_farthest << " trials)\n"
        << "residuals (measured - model) [m]:\n"
        << "trial subject_facing_deg other_facing_deg case distance_m residual_m\n";
    for (size_t i = 0; i < trials.size(); ++i) {
      const auto& t = trials[i];
      out << i << " " << t.subject_facing * 180.0 / M_PI << " " << t.other_facing * 180.0 / M_PI
          << " " << social::ToString(t.space_case) << " " << t.distance << " " << fit.residuals[i]
          << "\n";
    }
    if (const auto path = p.Get("--out")) {
      std::ofstream file(*path);
      std::ostringstream comment;
      comment << "Personal space fitted by `sil personal-space fit` from " << trials_path << "\n"
              << "(" << trials.size() << " trials; rms closest " << fit.rms_closest
              << " m, farthest " << fit.rms_farthest << " m).";
      if (!(file << fit.space.ToYaml(comment.str()))) {
        throw std::runtime_error("cannot write '" + *path + "'");
      }
    }
    if (const auto path = p.Get("--plot")) WritePlot(fit.space, *path);
    return 0;
  }
  throw std::invalid_argument("unknown action '" + action + "' (expected show or fit)");
}

}  // namespace stand_in_line::tools
