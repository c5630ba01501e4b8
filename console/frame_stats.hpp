// Frame times the console measured, for `--frame-stats`.
#pragma once

#include <algorithm>
#include <cstdio>
#include <vector>

namespace magellan::console {

class FrameStats {
 public:
  void add(double ms) { ms_.push_back(ms); }
  // "N frames: median M ms, p95 P ms, slowest S ms" (the first frames, which compile shaders
  // and upload the font, are left out).
  void print(std::FILE* out) const {
    std::vector<double> v(ms_.begin() + std::min<std::size_t>(ms_.size(), kWarmUp), ms_.end());
    if (v.empty()) return;
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))]; };
    std::fprintf(out, "%zu frames: median %.2f ms, p95 %.2f ms, slowest %.2f ms\n", v.size(), at(0.5), at(0.95),
                 v.back());
  }

 private:
  static constexpr std::size_t kWarmUp = 10;
  std::vector<double> ms_;
};

}  // namespace magellan::console
