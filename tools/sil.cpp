// sil: the stand_in_line command line. One binary, one subcommand per job; no ROS master needed.

#include <iostream>
#include <string>
#include <vector>

#include "commands.h"

namespace {

constexpr const char* kUsage = R"(usage: sil <command> [options]

commands:
  detect   detect people in a stereo pair (or a disparity image, or a depth camera's depth)
  calibrate    calibrate a stereo camera from chessboard views (OpenCV)
  camera-info  convert a stereo calibration to the rectified pair's ROS camera_info
  rectify  rectify a raw stereo pair with its camera_info
  render   render a stereo pair of a scene with the Bullet ray-cast renderer
  personal-space  show the personal-space table or fit it to trials (paper §2)
  line     find the line of people at a point of service and where to join it
  scenario generate sites and scenarios (sil scenario generate), check a scenario
  trials   run headless simulated trials of a scenario and judge them
  coffee-run  one simulated coffee errand (Table 2), told step by step

Run 'sil <command> --help' for a command's options.
)";

}  // namespace

int main(int argc, char** argv) {
  using stand_in_line::tools::Args;
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string command = argv[1];
  const Args args(argv + 2, argv + argc);
  if (command == "--help" || command == "-h" || command == "help") {
    std::cout << kUsage;
    return 0;
  }
  try {
    if (command == "detect") return stand_in_line::tools::RunDetect(args, std::cout, std::cerr);
    if (command == "render") return stand_in_line::tools::RunRender(args, std::cout, std::cerr);
    if (command == "personal-space") {
      return stand_in_line::tools::RunPersonalSpace(args, std::cout, std::cerr);
    }
    if (command == "line") return stand_in_line::tools::RunLine(args, std::cout, std::cerr);
    if (command == "trials") return stand_in_line::tools::RunTrials(args, std::cout, std::cerr);
    if (command == "coffee-run") {
      return stand_in_line::tools::RunCoffeeRun(args, std::cout, std::cerr);
    }
    if (command == "calibrate") {
      return stand_in_line::tools::RunCalibrate(args, std::cout, std::cerr);
    }
    if (command == "camera-info") {
      return stand_in_line::tools::RunCameraInfo(args, std::cout, std::cerr);
    }
    if (command == "scenario") {
      return stand_in_line::tools::RunScenario(args, std::cout, std::cerr);
    }
    if (command == "rectify") return stand_in_line::tools::RunRectify(args, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "sil " << command << ": " << e.what() << "\n";
    return 1;
  }
  std::cerr << "sil: unknown command '" << command << "' (see 'sil --help')\n";
  return 2;
}
