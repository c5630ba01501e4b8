#include "hal/sim/person_walker.hpp"

#include <algorithm>

namespace magellan::hal::sim {

PersonWalker::PersonWalker(const Person& person)
    : path_(person.path),
      speed_(std::max(0.0, person.speed_mps)),
      radius_(person.radius_m),
      pause_(std::max(0.0, person.pause_s)),
      patience_(person.patience_s),
      loop_(person.loop) {
  if (path_.size() >= 2) progress_.next = 1;
}

int PersonWalker::successor(int v, int& direction) const {
  const int n = static_cast<int>(path_.size());
  if (loop_) return (v + direction + n) % n;
  if (direction > 0 && v == n - 1) direction = -1;
  if (direction < 0 && v == 0) direction = 1;
  return v + direction;
}

PersonWalker::Progress PersonWalker::propose(double dt) const {
  Progress p = progress_;
  if (path_.size() < 2 || speed_ <= 0.0) return p;
  double t = dt;
  // Bounded: a step crosses at most every edge a few times even if edges have zero length.
  for (int guard = 0; t > 0.0 && guard < 4 * static_cast<int>(path_.size()) + 4; ++guard) {
    if (p.pause_left_s > 0.0) {
      const double use = std::min(p.pause_left_s, t);
      p.pause_left_s -= use;
      t -= use;
      continue;
    }
    const double edge = (path_[static_cast<std::size_t>(p.next)] - path_[static_cast<std::size_t>(p.at)]).norm();
    const double left = edge - p.along_m;
    const double walk = speed_ * t;
    if (walk < left) {
      p.along_m += walk;
      break;
    }
    t -= left / speed_;
    p.at = p.next;
    p.next = successor(p.at, p.direction);
    p.along_m = 0.0;
    p.pause_left_s = pause_;
  }
  return p;
}

bool PersonWalker::wait(double dt) {
  waited_s_ += dt;
  if (waited_s_ < patience_ || path_.size() < 2) return false;
  waited_s_ = 0.0;
  // Walk the current edge the other way, from where the person stands.
  Progress& p = progress_;
  const double edge = (path_[static_cast<std::size_t>(p.next)] - path_[static_cast<std::size_t>(p.at)]).norm();
  std::swap(p.at, p.next);
  p.along_m = std::max(0.0, edge - p.along_m);
  p.direction = -p.direction;
  p.pause_left_s = 0.0;
  return true;
}

Vec2 PersonWalker::position_of(const Progress& p) const {
  if (path_.empty()) return {};
  if (path_.size() == 1) return path_[0];
  const Vec2 a = path_[static_cast<std::size_t>(p.at)], b = path_[static_cast<std::size_t>(p.next)];
  const double len = (b - a).norm();
  if (len <= 0.0) return a;
  return a + (b - a) * (p.along_m / len);
}

}  // namespace magellan::hal::sim
