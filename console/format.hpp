// printf-style formatting into a std::string, for labels and log lines.
#pragma once

#include <cstdio>
#include <string>

namespace magellan::console {

template <typename... Args>
std::string format(const char* fmt, Args... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

}  // namespace magellan::console
