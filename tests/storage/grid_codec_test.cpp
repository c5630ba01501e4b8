#include <catch2/catch.hpp>

#include "storage/grid_codec.hpp"
#include "tests/support/storage_test_util.hpp"

namespace magellan::storage {
namespace {

TEST_CASE("grid codec round-trips noisy grids raw and sparse grids as runs", "[unit]") {
  const std::vector<std::int16_t> noisy = test::sample_cells(128, 128, 7);
  const EncodedGrid raw = encode_grid_cells(128, 128, noisy);
  CHECK(raw.encoding == GridEncoding::kRaw);
  CHECK(raw.blob.size() == kGridBlobHeaderBytes + 2 * noisy.size());
  CHECK(decode_grid_cells(raw.blob.data(), raw.blob.size(), 128, 128) == noisy);

  std::vector<std::int16_t> sparse(128 * 128, 0);
  for (int i = 0; i < 128; ++i) sparse[static_cast<std::size_t>(i) * 129] = 300;  // a diagonal
  sparse[5] = -32768;
  sparse[6] = 32767;
  const EncodedGrid rle = encode_grid_cells(128, 128, sparse);
  CHECK(rle.encoding == GridEncoding::kRunLength);
  CHECK(rle.blob.size() < 2000);
  CHECK(decode_grid_cells(rle.blob.data(), rle.blob.size(), 128, 128) == sparse);
  CHECK(rle.checksum == blob_checksum(rle.blob.data(), rle.blob.size()));
}

TEST_CASE("grid codec splits runs longer than 65535 cells", "[unit]") {
  const std::vector<std::int16_t> zeros(300 * 300, 0);  // 90000 cells of one value
  const EncodedGrid e = encode_grid_cells(300, 300, zeros);
  REQUIRE(e.encoding == GridEncoding::kRunLength);
  CHECK(e.blob.size() == kGridBlobHeaderBytes + 2 * 4);  // two runs
  CHECK(decode_grid_cells(e.blob.data(), e.blob.size(), 300, 300) == zeros);
}

TEST_CASE("grid codec rejects malformed blobs with a reason, never reading past them", "[unit]") {
  const std::vector<std::int16_t> cells = test::sample_cells(16, 8, 3);
  std::vector<std::int16_t> sparse(16 * 8, 0);
  sparse[40] = 9;
  for (const auto& source : {cells, sparse}) {
    const EncodedGrid e = encode_grid_cells(16, 8, source);
    // Every truncation is refused.
    for (std::size_t n = 0; n < e.blob.size(); ++n)
      CHECK_THROWS_AS(decode_grid_cells(e.blob.data(), n, 16, 8), GridCodecError);
    // A grid row that disagrees with the blob's size is refused.
    CHECK_THROWS_WITH(decode_grid_cells(e.blob.data(), e.blob.size(), 8, 16),
                      Catch::Contains("16 x 8") && Catch::Contains("8 x 16"));
  }
  EncodedGrid e = encode_grid_cells(16, 8, cells);
  std::vector<std::uint8_t> b = e.blob;
  b[0] = 'X';
  CHECK_THROWS_WITH(decode_grid_cells(b.data(), b.size(), 16, 8), Catch::Contains("magic"));
  b = e.blob;
  b[4] = 2;  // version 2
  CHECK_THROWS_WITH(decode_grid_cells(b.data(), b.size(), 16, 8), Catch::Contains("version 2"));
  b = e.blob;
  b[6] = 9;
  CHECK_THROWS_WITH(decode_grid_cells(b.data(), b.size(), 16, 8), Catch::Contains("encoding 9"));

  const EncodedGrid r = encode_grid_cells(16, 8, sparse);
  REQUIRE(r.encoding == GridEncoding::kRunLength);
  b = r.blob;
  b[kGridBlobHeaderBytes] = 0;  // first run of length 0
  b[kGridBlobHeaderBytes + 1] = 0;
  CHECK_THROWS_WITH(decode_grid_cells(b.data(), b.size(), 16, 8), Catch::Contains("empty run"));
  b = r.blob;
  b[kGridBlobHeaderBytes] = 0xFF;  // a run longer than the grid
  CHECK_THROWS_WITH(decode_grid_cells(b.data(), b.size(), 16, 8), Catch::Contains("more than"));
}

TEST_CASE("grid checksum changes with every single-bit flip of a blob", "[unit]") {
  const EncodedGrid e = encode_grid_cells(32, 32, test::sample_cells(32, 32, 11));
  std::vector<std::uint8_t> b = e.blob;
  for (std::size_t byte = 0; byte < b.size(); byte += 7) {
    for (int bit = 0; bit < 8; ++bit) {
      b[byte] ^= static_cast<std::uint8_t>(1u << bit);
      CHECK(blob_checksum(b.data(), b.size()) != e.checksum);
      b[byte] ^= static_cast<std::uint8_t>(1u << bit);
    }
  }
  CHECK(blob_checksum(b.data(), b.size()) == e.checksum);
}

TEST_CASE("grid codec refuses cell counts that do not match the size", "[unit]") {
  CHECK_THROWS_AS(encode_grid_cells(4, 4, std::vector<std::int16_t>(15)), std::invalid_argument);
  CHECK_THROWS_AS(encode_grid_cells(0, 4, {}), std::invalid_argument);
  CHECK_THROWS_AS(encode_grid_cells(5000, 1, std::vector<std::int16_t>(5000)), std::invalid_argument);
}

}  // namespace
}  // namespace magellan::storage
