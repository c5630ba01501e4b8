#include "storage/row_checksum.hpp"

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>

#include <cstring>
#include <vector>

#include "storage/grid_codec.hpp"

namespace magellan::storage {

namespace {

// The bytes a row checksum is taken over: a tag naming the table, then each field in a fixed
// little-endian layout (strings with their length first, so "ab" + "c" differs from "a" + "bc").
class RowBytes {
 public:
  explicit RowBytes(const char* table) { text(table); }
  RowBytes& integer(std::int64_t v) {
    auto u = static_cast<std::uint64_t>(v);
    for (int i = 0; i < 8; ++i, u >>= 8) bytes_.push_back(static_cast<std::uint8_t>(u & 0xFF));
    return *this;
  }
  RowBytes& real(double v) {
    // SQLite stores a REAL that is a whole number as an integer on disk, so -0.0 reads back
    // as 0.0: both hash as 0.0.
    if (v == 0.0) v = 0.0;
    std::int64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    return integer(bits);
  }
  RowBytes& pose(const hal::Pose2& p) { return real(p.x).real(p.y).real(p.theta); }
  RowBytes& text(const std::string& s) {
    integer(static_cast<std::int64_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    return *this;
  }
  std::int64_t checksum() const {
    return static_cast<std::int64_t>(blob_checksum(bytes_.data(), bytes_.size()));
  }

 private:
  std::vector<std::uint8_t> bytes_;
};

hal::Pose2 pose_at(SQLite::Statement& q, int first) {
  return {q.getColumn(first).getDouble(), q.getColumn(first + 1).getDouble(),
          q.getColumn(first + 2).getDouble()};
}

// Runs select (row id first, then the fields checksum_of reads) and stores each row's checksum.
template <typename F>
void fill(SQLite::Database& db, const char* table, const std::string& select, F checksum_of) {
  SQLite::Statement q(db, select);
  SQLite::Statement set(db, std::string("UPDATE ") + table + " SET row_checksum = ? WHERE rowid = ?");
  while (q.executeStep()) {
    set.bind(1, checksum_of(q));
    set.bind(2, q.getColumn(0).getInt64());
    set.exec();
    set.reset();
  }
}

}  // namespace

std::int64_t room_row_checksum(const std::string& name, const std::string& frame, std::int64_t grid_id) {
  return RowBytes("rooms").text(name).text(frame).integer(grid_id).checksum();
}

std::int64_t place_row_checksum(const std::string& name, std::int64_t room_id, const hal::Pose2& pose,
                                std::int64_t grid_id) {
  return RowBytes("places").text(name).integer(room_id).pose(pose).integer(grid_id).checksum();
}

std::int64_t transform_row_checksum(std::int64_t from_room, std::int64_t to_room, const hal::Pose2& pose) {
  return RowBytes("room_transforms").integer(from_room).integer(to_room).pose(pose).checksum();
}

std::int64_t grid_row_checksum(const std::string& kind, double resolution_m, const hal::Pose2& origin,
                               double prior) {
  return RowBytes("grids").text(kind).real(resolution_m).pose(origin).real(prior).checksum();
}

void fill_row_checksums(SQLite::Database& db) {
  fill(db, "grids",
       "SELECT id, kind, resolution_m, origin_x_m, origin_y_m, origin_theta_rad, prior FROM grids",
       [](SQLite::Statement& q) {
         return grid_row_checksum(q.getColumn(1).getString(), q.getColumn(2).getDouble(),
                                  pose_at(q, 3), q.getColumn(6).getDouble());
       });
  fill(db, "rooms", "SELECT id, name, frame, grid_id FROM rooms", [](SQLite::Statement& q) {
    return room_row_checksum(q.getColumn(1).getString(), q.getColumn(2).getString(),
                             q.getColumn(3).getInt64());
  });
  fill(db, "places", "SELECT id, name, room_id, x_m, y_m, theta_rad, grid_id FROM places",
       [](SQLite::Statement& q) {
         return place_row_checksum(q.getColumn(1).getString(), q.getColumn(2).getInt64(),
                                   pose_at(q, 3), q.getColumn(6).getInt64());
       });
  fill(db, "room_transforms",
       "SELECT rowid, from_room, to_room, x_m, y_m, theta_rad FROM room_transforms",
       [](SQLite::Statement& q) {
         return transform_row_checksum(q.getColumn(1).getInt64(), q.getColumn(2).getInt64(),
                                       pose_at(q, 3));
       });
}

}  // namespace magellan::storage
