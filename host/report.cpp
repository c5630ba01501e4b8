#include "host/report.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace magellan::host {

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

Summary summarize(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto rank = [&](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
  };
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  s.p95 = rank(0.95);
  s.max = v.back();
  return s;
}

toml::table summary_json(const Summary& s) {
  return toml::table{{"mean", s.mean}, {"median", s.median}, {"p95", s.p95}, {"max", s.max}};
}

void write_json(const std::string& path, const toml::table& figures) {
  std::ostringstream text;
  text << toml::json_formatter{figures} << '\n';
  write_text(path, text.str());
}

void write_text(const std::string& path, const std::string& text) {
  // stdio rather than a stream: it keeps errno, so the message can say why (disk full, ...).
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int write_errno = errno;
  // The close flushes what is buffered: a full disk often shows only here.
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed)
    throw std::runtime_error(path + ": write failed: " + std::strerror(wrote ? errno : write_errno) +
                             "; the file is incomplete");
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

}  // namespace magellan::host
