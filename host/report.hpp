// Reports for experiment-like commands: an aligned table on stdout and, on request, the same
// figures as JSON (toml++'s JSON formatter writes it), plus progress on a terminal.
#pragma once

#include <cstdint>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "controller/base/units.hpp"

namespace magellan::host {

using controller::base::kInchesPerMetre;

class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string render() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

std::string fixed(double v, int decimals);

// Order statistics of a sample (nearest-rank percentiles); all zero for an empty sample.
struct Summary {
  double mean = 0.0;
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
};
Summary summarize(std::vector<double> values);
toml::table summary_json(const Summary& s);

// Writes a table as pretty JSON to path; throws std::runtime_error naming the file on failure.
void write_json(const std::string& path, const toml::table& figures);
// Writes text (a CSV, say) to path, checking every write and the close; throws
// std::runtime_error naming the file and the reason ("No space left on device").
void write_text(const std::string& path, const std::string& text);

// A one-line progress display on stderr, shown only when stderr is a terminal.
class Progress {
 public:
  Progress(std::string label, std::uint64_t total);
  ~Progress();
  void update(std::uint64_t done);

 private:
  std::string label_;
  std::uint64_t total_;
  bool tty_;
  int last_percent_ = -1;
};

}  // namespace magellan::host
