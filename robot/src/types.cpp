#include "catchsim/robot/types.hpp"

#include <cstdio>

namespace catchsim {

std::string format_value(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace catchsim
