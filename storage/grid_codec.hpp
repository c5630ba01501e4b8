// The byte encoding of an evidence grid's cells in the grids table, versioned so old blobs stay
// readable, and the checksum that lets `magellan db check` find a damaged one.
//
// Blob layout, version 1 (all integers little-endian):
//   0  "MGRD"        magic
//   4  u16 version   kGridBlobVersion
//   6  u8  encoding  GridEncoding
//   7  u8  0         reserved
//   8  u32 width     cells
//  12  u32 height    cells
//  16  payload       kRaw: width * height i16 cells, row-major (cy * width + cx)
//                    kRunLength: (u16 count >= 1, i16 value) runs covering every cell in order
// Mostly unknown grids (cells at the prior) compress well as runs; noisy ones stay raw, the
// encoder keeps whichever is smaller.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace magellan::storage {

inline constexpr std::uint16_t kGridBlobVersion = 1;
inline constexpr std::size_t kGridBlobHeaderBytes = 16;

enum class GridEncoding : std::uint8_t { kRaw = 1, kRunLength = 2 };
const char* to_string(GridEncoding encoding);  // "raw" / "rle", as in the grids table

// A blob that does not decode: the message says what is wrong with it.
class GridCodecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EncodedGrid {
  GridEncoding encoding = GridEncoding::kRaw;
  std::vector<std::uint8_t> blob;  // header + payload
  std::uint64_t checksum = 0;      // blob_checksum(blob)
};

// Encodes width * height cells (cells.size() must match; throws std::invalid_argument).
EncodedGrid encode_grid_cells(int width, int height, const std::vector<std::int16_t>& cells);

// The header fields of a blob, read without decoding the payload.
struct GridBlobHeader {
  std::uint16_t version = 0;
  GridEncoding encoding = GridEncoding::kRaw;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};
GridBlobHeader read_grid_blob_header(const std::uint8_t* data, std::size_t size);

// Decodes a blob that must hold width x height cells. Throws GridCodecError on a bad magic,
// an unknown version or encoding, a size that disagrees, or a payload of the wrong length.
std::vector<std::int16_t> decode_grid_cells(const std::uint8_t* data, std::size_t size, int width,
                                            int height);

// FNV-1a 64 over the whole blob.
std::uint64_t blob_checksum(const std::uint8_t* data, std::size_t size);

}  // namespace magellan::storage
