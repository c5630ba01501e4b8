// Helpers shared by the storage tests: a scratch folder, file bytes, and grids with
// deterministic contents.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hal/rng.hpp"
#include "storage/records.hpp"

namespace magellan::storage::test {

// A fresh folder under the system's temporary directory, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "magellan_storage_XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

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
  g.resolution_m = 15.24 / 128.0;
  hal::Rng rng(seed ^ 0xA5A5u);
  g.origin = {rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-3.0, 3.0)};
  g.prior = 0.5;
  g.cells = sample_cells(width, height, seed);
  return g;
}

}  // namespace magellan::storage::test
