#include "console/rate.hpp"

#include <algorithm>
#include <cmath>

namespace magellan::console {

const char* to_string(Rate r) {
  switch (r) {
    case Rate::kPaused: return "paused";
    case Rate::kRealTime: return "1x";
    case Rate::kTenTimes: return "10x";
    case Rate::kMax: return "max";
  }
  return "?";
}

std::optional<Rate> rate_named(std::string_view name) {
  for (Rate r : {Rate::kPaused, Rate::kRealTime, Rate::kTenTimes, Rate::kMax})
    if (name == to_string(r)) return r;
  return std::nullopt;
}

int Pacer::ticks_for(Rate r, double elapsed_s, double period_s) {
  if (r == Rate::kPaused) {
    debt_ = 0.0;
    return 0;
  }
  if (r == Rate::kMax) {
    debt_ = 0.0;
    return kMaxRateTicks;  // the session stops at the time budget first
  }
  const double speed = r == Rate::kTenTimes ? 10.0 : 1.0;
  debt_ = std::min(debt_ + speed * elapsed_s / period_s, static_cast<double>(kMaxCatchUpTicks));
  const double whole = std::floor(debt_);
  debt_ -= whole;
  return static_cast<int>(whole);
}

}  // namespace magellan::console
