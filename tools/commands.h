#pragma once

// Subcommands of the `sil` CLI. Each takes its arguments (without the program and subcommand
// names), prints results on `out` and one-line errors on `err`, and returns the exit code.

#include <ostream>
#include <string>
#include <vector>

namespace stand_in_line::tools {

using Args = std::vector<std::string>;

int RunDetect(const Args& args, std::ostream& out, std::ostream& err);
int RunRender(const Args& args, std::ostream& out, std::ostream& err);
int RunPersonalSpace(const Args& args, std::ostream& out, std::ostream& err);
int RunLine(const Args& args, std::ostream& out, std::ostream& err);
int RunTrials(const Args& args, std::ostream& out, std::ostream& err);
int RunCoffeeRun(const Args& args, std::ostream& out, std::ostream& err);
int RunCalibrate(const Args& args, std::ostream& out, std::ostream& err);
int RunCameraInfo(const Args& args, std::ostream& out, std::ostream& err);
int RunRectify(const Args& args, std::ostream& out, std::ostream& err);
int RunScenario(const Args& args, std::ostream& out, std::ostream& err);

}  // namespace stand_in_line::tools
