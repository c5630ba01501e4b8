#include "storage/grid_table.hpp"

#include <SQLiteCpp/Statement.h>
#include <cmath>
#include <cstdio>

#include "hal/io/text_format.hpp"
#include "storage/grid_codec.hpp"
#include "storage/row_checksum.hpp"

namespace magellan::storage {

namespace {

std::string hex64(std::uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%016llX", static_cast<unsigned long long>(v));
  return buf;
}

bool finite_pose(const hal::Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

}  // namespace

std::string grid_record_problem(const GridRecord& g) {
  if (g.kind != "room" && g.kind != "place" && g.kind != "recognition" && g.kind != "short_term")
    return "grid kind '" + g.kind + "' is not one of room, place, recognition, short_term";
  if (g.width < 1 || g.height < 1 || g.width > kMaxGridSide || g.height > kMaxGridSide)
    return "grid size " + std::to_string(g.width) + " x " + std::to_string(g.height) +
           " is out of range 1.." + std::to_string(kMaxGridSide);
  if (g.cells.size() != static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height))
    return "grid has " + std::to_string(g.cells.size()) + " cells, expected " +
           std::to_string(g.width) + " x " + std::to_string(g.height);
  if (!(g.resolution_m > 0.0 && g.resolution_m <= kMaxResolution_m))
    return "grid resolution " + hal::io::short_number(g.resolution_m) + " m must be above 0 and at most " +
           hal::io::short_number(kMaxResolution_m) + " m";
  if (!(g.prior > 0.0 && g.prior < 1.0))
    return "grid prior " + std::to_string(g.prior) + " must be inside (0, 1)";
  if (!finite_pose(g.origin) || std::abs(g.origin.theta) > hal::kPi ||
      std::abs(g.origin.x) > kMaxCoordinate_m || std::abs(g.origin.y) > kMaxCoordinate_m)
    return "grid origin must be finite, within +-" + hal::io::short_number(kMaxCoordinate_m) +
           " m, with theta in [-pi, pi]";
  return {};
}

std::int64_t insert_grid(Database& db, const GridRecord& g, const std::string& owner) {
  if (const std::string p = grid_record_problem(g); !p.empty()) db.fail(owner + ": " + p);
  const EncodedGrid e = encode_grid_cells(g.width, g.height, g.cells);
  return db.guarded("cannot write the grid of " + owner, [&] {
    SQLite::Statement q(db.sql(),
                        "INSERT INTO grids (kind, width, height, resolution_m, origin_x_m, "
                        "origin_y_m, origin_theta_rad, prior, encoding, version, data, checksum, "
                        "row_checksum) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    q.bind(1, g.kind);
    q.bind(2, g.width);
    q.bind(3, g.height);
    q.bind(4, g.resolution_m);
    q.bind(5, g.origin.x);
    q.bind(6, g.origin.y);
    q.bind(7, g.origin.theta);
    q.bind(8, g.prior);
    q.bind(9, to_string(e.encoding));
    q.bind(10, static_cast<std::int64_t>(kGridBlobVersion));
    q.bindNoCopy(11, e.blob.data(), static_cast<int>(e.blob.size()));
    q.bind(12, static_cast<std::int64_t>(e.checksum));
    q.bind(13, grid_row_checksum(g.kind, g.resolution_m, g.origin, g.prior));
    q.exec();
    return db.sql().getLastInsertRowid();
  });
}

std::string grid_blob_problem(const std::string& encoding, std::int64_t version, int width,
                              int height, const std::uint8_t* data, std::size_t size,
                              std::int64_t stored_checksum) {
  const std::uint64_t computed = blob_checksum(data, size);
  if (computed != static_cast<std::uint64_t>(stored_checksum))
    return "checksum mismatch (stored " + hex64(static_cast<std::uint64_t>(stored_checksum)) +
           ", blob " + hex64(computed) + "): the grid data is damaged";
  try {
    const GridBlobHeader h = read_grid_blob_header(data, size);
    if (encoding != to_string(h.encoding) || version != h.version)
      return "blob header says encoding " + std::string(to_string(h.encoding)) + " version " +
             std::to_string(h.version) + ", the row says " + encoding + " version " +
             std::to_string(version);
    decode_grid_cells(data, size, width, height);
  } catch (const GridCodecError& e) {
    return e.what();
  }
  return {};
}

GridRecord read_grid(Database& db, std::int64_t id, const std::string& owner) {
  const std::string who = "grid " + std::to_string(id) + " (" + owner + ")";
  return db.guarded("cannot read " + who, [&] {
    SQLite::Statement q(db.sql(),
                        "SELECT kind, width, height, resolution_m, origin_x_m, origin_y_m, "
                        "origin_theta_rad, prior, encoding, version, data, checksum "
                        "FROM grids WHERE id = ?");
    q.bind(1, id);
    if (!q.executeStep()) db.fail(who + " is missing");
    GridRecord g;
    g.kind = q.getColumn(0).getString();
    g.width = q.getColumn(1).getInt();
    g.height = q.getColumn(2).getInt();
    g.resolution_m = q.getColumn(3).getDouble();
    g.origin = {q.getColumn(4).getDouble(), q.getColumn(5).getDouble(), q.getColumn(6).getDouble()};
    g.prior = q.getColumn(7).getDouble();
    const SQLite::Column blob = q.getColumn(10);
    const auto* data = static_cast<const std::uint8_t*>(blob.getBlob());
    const auto size = static_cast<std::size_t>(blob.getBytes());
    const std::string problem =
        grid_blob_problem(q.getColumn(8).getString(), q.getColumn(9).getInt64(), g.width,
                          g.height, data, size, q.getColumn(11).getInt64());
    if (!problem.empty()) db.fail(who + ": " + problem);
    g.cells = decode_grid_cells(data, size, g.width, g.height);
    return g;
  });
}

}  // namespace magellan::storage
