// Helpers shared by the storage tests: file bytes and grids with deterministic contents
// (and the scratch folder of tests/support/temp_dir.hpp).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "controller/base/units.hpp"
#include "hal/rng.hpp"
#include "storage/records.hpp"
#include "tests/support/temp_dir.hpp"

namespace magellan::storage::test {

using magellan::test::TempDir;

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Cells with runs of the prior, free and occupied evidence and noise, all from the seed.
inline std::vector<std::int16_t> sample_cells(int width, int height, std::uint64_t seed) {
  hal::Rng rng(seed);
  std::vector<std::int16_t> cells(static_cast<std::size_t>(width) * height);
  std::int16_t last = 0;
  for (auto& c : cells) {
    switch (rng.below(5)) {
      case 0: c = 0; break;
      case 1: c = static_cast<std::int16_t>(1 + rng.below(2000)); break;
      case 2: c = static_cast<std::int16_t>(-1 - static_cast<int>(rng.below(2000))); break;
      default: c = last; break;
    }
    last = c;
  }
  return cells;
}

inline GridRecord sample_grid(const std::string& kind, int width, int height, std::uint64_t seed) {
  GridRecord g;
  g.kind = kind;
  g.width = width;
  g.height = height;
  g.resolution_m = controller::base::kPaperCell_m;
  hal::Rng rng(seed ^ 0xA5A5u);
  g.origin = {rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-3.0, 3.0)};
  g.prior = 0.5;
  g.cells = sample_cells(width, height, seed);
  return g;
}

}  // namespace magellan::storage::test
