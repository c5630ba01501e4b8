// Frame times the console measured, for `--frame-stats`: the wall time of each frame and the
// processor time the whole process (the software renderer's threads too) spent per frame,
// which tells a busy machine apart from a slow console.
#pragma once

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <vector>

namespace magellan::console {

class FrameStats {
 public:
  void add(double ms) {
    if (ms_.size() == kWarmUp) cpu_at_warm_up_ = cpu_seconds();
    ms_.push_back(ms);
  }
  // "N frames: median M ms, p95 P ms, slowest S ms; C ms of processor time a frame" (the first
  // frames, which compile shaders and upload the font, are left out).
  void print(std::FILE* out) const {
    if (ms_.size() <= kWarmUp) return;
    std::vector<double> v(ms_.begin() + kWarmUp, ms_.end());
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))]; };
    std::fprintf(out, "%zu frames: median %.2f ms, p95 %.2f ms, slowest %.2f ms; %.2f ms of processor time a frame\n",
                 v.size(), at(0.5), at(0.95), v.back(), 1e3 * (cpu_seconds() - cpu_at_warm_up_) / v.size());
  }

 private:
  static double cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  static constexpr std::size_t kWarmUp = 10;
  std::vector<double> ms_;
  double cpu_at_warm_up_ = 0.0;
};

}  // namespace magellan::console
