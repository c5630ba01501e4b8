#include "storage/grid_codec.hpp"

#include <cstring>

#include "hal/rng.hpp"
#include "storage/records.hpp"

namespace magellan::storage {

namespace {

constexpr std::uint8_t kMagic[4] = {'M', 'G', 'R', 'D'};

void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v & 0xFF));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF));
}
std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

std::vector<std::uint8_t> header(GridEncoding enc, int width, int height) {
  std::vector<std::uint8_t> out(kMagic, kMagic + 4);
  put_u16(out, kGridBlobVersion);
  out.push_back(static_cast<std::uint8_t>(enc));
  out.push_back(0);
  put_u32(out, static_cast<std::uint32_t>(width));
  put_u32(out, static_cast<std::uint32_t>(height));
  return out;
}

// Number of runs of equal values; decides between the encodings without building both.
std::size_t count_runs(const std::vector<std::int16_t>& cells) {
  std::size_t runs = 0;
  for (std::size_t i = 0; i < cells.size();) {
    std::size_t j = i + 1;
    while (j < cells.size() && cells[j] == cells[i] && j - i < 0xFFFF) ++j;
    ++runs;
    i = j;
  }
  return runs;
}

}  // namespace

const char* to_string(GridEncoding encoding) {
  switch (encoding) {
    case GridEncoding::kRaw: return "raw";
    case GridEncoding::kRunLength: return "rle";
  }
  return "?";
}

EncodedGrid encode_grid_cells(int width, int height, const std::vector<std::int16_t>& cells) {
  if (width < 1 || height < 1 || width > kMaxGridSide || height > kMaxGridSide)
    throw std::invalid_argument("grid size " + std::to_string(width) + " x " +
                                std::to_string(height) + " is out of range 1.." +
                                std::to_string(kMaxGridSide));
  if (cells.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("grid has " + std::to_string(cells.size()) + " cells, expected " +
                                std::to_string(width) + " x " + std::to_string(height));
  EncodedGrid e;
  const std::size_t runs = count_runs(cells);
  e.encoding = runs * 4 < cells.size() * 2 ? GridEncoding::kRunLength : GridEncoding::kRaw;
  e.blob = header(e.encoding, width, height);
  if (e.encoding == GridEncoding::kRaw) {
    e.blob.reserve(kGridBlobHeaderBytes + 2 * cells.size());
    for (const std::int16_t c : cells) put_u16(e.blob, static_cast<std::uint16_t>(c));
  } else {
    e.blob.reserve(kGridBlobHeaderBytes + 4 * runs);
    for (std::size_t i = 0; i < cells.size();) {
      std::size_t j = i + 1;
      while (j < cells.size() && cells[j] == cells[i] && j - i < 0xFFFF) ++j;
      put_u16(e.blob, static_cast<std::uint16_t>(j - i));
      put_u16(e.blob, static_cast<std::uint16_t>(cells[i]));
      i = j;
    }
  }
  e.checksum = blob_checksum(e.blob.data(), e.blob.size());
  return e;
}

GridBlobHeader read_grid_blob_header(const std::uint8_t* data, std::size_t size) {
  if (size < kGridBlobHeaderBytes)
    throw GridCodecError("grid blob is " + std::to_string(size) + " bytes, shorter than its " +
                         std::to_string(kGridBlobHeaderBytes) + "-byte header");
  if (std::memcmp(data, kMagic, 4) != 0) throw GridCodecError("grid blob has a bad magic number");
  GridBlobHeader h;
  h.version = get_u16(data + 4);
  if (h.version != kGridBlobVersion)
    throw GridCodecError("grid blob version " + std::to_string(h.version) +
                         " is not understood (this program reads version " +
                         std::to_string(kGridBlobVersion) + ")");
  const std::uint8_t enc = data[6];
  if (enc != static_cast<std::uint8_t>(GridEncoding::kRaw) &&
      enc != static_cast<std::uint8_t>(GridEncoding::kRunLength))
    throw GridCodecError("grid blob has unknown encoding " + std::to_string(enc));
  h.encoding = static_cast<GridEncoding>(enc);
  h.width = get_u32(data + 8);
  h.height = get_u32(data + 12);
  return h;
}

std::vector<std::int16_t> decode_grid_cells(const std::uint8_t* data, std::size_t size, int width,
                                            int height) {
  const GridBlobHeader h = read_grid_blob_header(data, size);
  if (width < 1 || height < 1 || width > kMaxGridSide || height > kMaxGridSide)
    throw GridCodecError("grid size " + std::to_string(width) + " x " + std::to_string(height) +
                         " is out of range");
  if (h.width != static_cast<std::uint32_t>(width) || h.height != static_cast<std::uint32_t>(height))
    throw GridCodecError("grid blob holds " + std::to_string(h.width) + " x " +
                         std::to_string(h.height) + " cells, the grid row says " +
                         std::to_string(width) + " x " + std::to_string(height));
  const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::uint8_t* p = data + kGridBlobHeaderBytes;
  const std::size_t payload = size - kGridBlobHeaderBytes;
  std::vector<std::int16_t> cells;
  if (h.encoding == GridEncoding::kRaw) {
    if (payload != 2 * count)
      throw GridCodecError("raw grid payload is " + std::to_string(payload) + " bytes, expected " +
                           std::to_string(2 * count));
    cells.resize(count);
    for (std::size_t i = 0; i < count; ++i) cells[i] = static_cast<std::int16_t>(get_u16(p + 2 * i));
    return cells;
  }
  if (payload % 4 != 0)
    throw GridCodecError("run-length grid payload of " + std::to_string(payload) +
                         " bytes is not a whole number of runs");
  cells.reserve(count);
  for (std::size_t off = 0; off < payload; off += 4) {
    const std::uint16_t n = get_u16(p + off);
    const auto v = static_cast<std::int16_t>(get_u16(p + off + 2));
    if (n == 0) throw GridCodecError("run-length grid payload has an empty run");
    if (cells.size() + n > count)
      throw GridCodecError("run-length grid payload covers more than " + std::to_string(count) +
                           " cells");
    cells.insert(cells.end(), n, v);
  }
  if (cells.size() != count)
    throw GridCodecError("run-length grid payload covers " + std::to_string(cells.size()) +
                         " cells, expected " + std::to_string(count));
  return cells;
}

std::uint64_t blob_checksum(const std::uint8_t* data, std::size_t size) {
  hal::Fnv1a h;
  h.add_bytes(data, size);
  return h.value();
}

}  // namespace magellan::storage
