#pragma once

// Numbers in messages and logs: fixed-point with a given number of digits ("1.50").

#include <sstream>
#include <string>

namespace stand_in_line {

inline std::string FormatFixed(double value, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << value;
  return s.str();
}

}  // namespace stand_in_line
