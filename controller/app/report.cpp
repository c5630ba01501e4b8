#include "controller/app/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace magellan::app {

std::string Table::render() const {
  std::vector<std::size_t> w(header_.size(), 0);
  auto widen = [&](const std::vector<std::string>& r) {
    for (std::size_t i = 0; i < r.size() && i < w.size(); ++i) w[i] = std::max(w[i], r[i].size());
  };
  widen(header_);
  for (const auto& r : rows_) widen(r);
  std::ostringstream out;
  auto line = [&](const std::vector<std::string>& r) {
    for (std::size_t i = 0; i < w.size(); ++i) {
      const std::string cell = i < r.size() ? r[i] : "";
      // First column left-aligned (labels), the rest right-aligned (figures).
      if (i == 0)
        out << cell << std::string(w[i] - cell.size(), ' ');
      else
        out << "  " << std::string(w[i] - cell.size(), ' ') << cell;
    }
    out << '\n';
  };
  line(header_);
  std::size_t total = 0;
  for (auto x : w) total += x + 2;
  out << std::string(total - 2, '-') << '\n';
  for (const auto& r : rows_) line(r);
  return out.str();
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void write_json(const std::string& path, const toml::table& figures) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << toml::json_formatter{figures} << '\n';
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

Progress::Progress(std::string label, std::uint64_t total)
    : label_(std::move(label)), total_(total), tty_(isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() {
  if (tty_ && last_percent_ >= 0) std::fprintf(stderr, "\r\033[K");
}

void Progress::update(std::uint64_t done) {
  if (!tty_ || total_ == 0) return;
  const int pct = static_cast<int>(100 * std::min(done, total_) / total_);
  if (pct == last_percent_) return;
  last_percent_ = pct;
  std::fprintf(stderr, "\r%s %3d%%", label_.c_str(), pct);
  std::fflush(stderr);
}

}  // namespace magellan::app
