#include "host/map_database.hpp"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "storage/checker.hpp"
#include "storage/controller_map.hpp"
#include "storage/database.hpp"
#include "storage/map_store.hpp"
#include "storage/network_store.hpp"
#include "storage/run_store.hpp"
#include "storage/similarity_store.hpp"

namespace magellan::host {

using controller::core::Event;
using controller::core::EventType;
using controller::core::PlaceTaught;
using controller::core::ViewpointAdded;

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {
// A file a killed writer left before its first commit holds no map, like a missing one.
storage::DatabaseOptions reading() {
  storage::DatabaseOptions o;
  o.accept_blank = true;
  return o;
}
void start_run(storage::Database& db, const RunInfo& run) {
  storage::RunStore(db).start_run(
      storage::RunRecord{0, utc_now(), run.world, run.seed, MAGELLAN_VERSION, run.options});
}
storage::RoomRecord room_record(const controller::map::Room& room) {
  return storage::RoomRecord{std::string(room.name.view()), "", storage::to_record(room.grid, "room", {})};
}
}  // namespace

bool has_taught_map(const std::string& db_path) {
  if (db_path.empty() || !std::filesystem::exists(db_path)) return false;
  storage::Database db(db_path, storage::OpenMode::kReadOnly, reading());
  return !db.blank() && storage::MapStore(db).has_map();
}

StoredMap stored_map(const std::string& db_path) {
  if (db_path.empty() || !std::filesystem::exists(db_path)) return StoredMap::kNone;
  storage::Database db(db_path, storage::OpenMode::kReadOnly, reading());
  if (db.blank()) return StoredMap::kNone;
  storage::ReadTransaction read(db);
  storage::MapStore maps(db);
  if (maps.teaching_unfinished()) return StoredMap::kUnfinished;
  return maps.has_map() ? StoredMap::kWhole : StoredMap::kNone;
}

bool load_taught_map(const std::string& db_path, const MapExpectation& expected,
                     controller::core::Controller& ctl, std::int64_t* generation) {
  if (db_path.empty() || !std::filesystem::exists(db_path)) return false;
  storage::Database db(db_path, storage::OpenMode::kReadOnly, reading());
  if (db.blank()) return false;
  // One snapshot for the checks, the map, its links and its generation: a writer committing
  // meanwhile is either wholly in what is loaded or not at all.
  storage::ReadTransaction read(db);
  storage::MapStore maps(db);
  if (!maps.has_map()) return false;
  storage::require_sound_map(db);  // what `db check` would call damaged is never used
  const storage::MapRecord m = maps.read_all();
  for (const std::string& name : expected.places) {
    const bool found = std::any_of(m.places.begin(), m.places.end(),
                                   [&](const storage::PlaceRecord& p) { return p.name == name; });
    if (!found)
      throw std::runtime_error(db_path + ": holds a map without place '" + name + "' of world '" +
                               expected.world + "' (taught from another world?); pass --db with "
                               "another file, or teach again with --replace");
  }
  const std::vector<storage::LinkRecord> links = storage::NetworkStore(db).read_links();
  const std::vector<storage::PlaceSimilarity> similarity = storage::SimilarityStore(db).read_all();
  if (generation) *generation = maps.generation();
  try {
    ctl.load([&](controller::map::WorldMap& map) {
      storage::load_map(m, links, map);
      storage::load_similarity(similarity, map);
    });
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(db_path + ": " + e.what());
  }
  return true;
}

struct TeachingWriter::Impl {
  storage::Database db;
  storage::MapStore maps{db};
  bool replace;
  RunInfo run;
  std::int64_t generation = 0;  // the map's generation after this writer's last write
  Impl(const std::string& path, bool replace, RunInfo run)
      : db(path, storage::OpenMode::kReadWrite), replace(replace), run(std::move(run)) {}

  // Nobody else may have changed the map since this writer's last write: two teaches into one
  // file would otherwise interleave their grids silently.
  void check_unchanged() {
    const std::int64_t now = maps.generation();
    if (now != generation)
      throw std::runtime_error(db.path() + ": the map was changed by another program while this "
                               "teach was writing it (generation " + std::to_string(generation) +
                               " became " + std::to_string(now) + "); teaching stopped");
  }
};

TeachingWriter::TeachingWriter(const std::string& db_path, bool replace, const RunInfo& run)
    : impl_(std::make_unique<Impl>(db_path, replace, run)) {
  storage::Batch batch(impl_->db);
  // A map whose teaching never finished is no map: teaching starts it over without --replace.
  const bool unfinished = impl_->maps.teaching_unfinished();
  if (impl_->maps.has_map() && !unfinished && !replace)
    throw std::runtime_error(db_path + ": already holds a taught map; pass --replace to overwrite it");
  if (!replace) {
    // A first map is stored as it is taught, marked unfinished until finish().
    start_run(impl_->db, run);
    if (unfinished) impl_->maps.replace_all(storage::MapRecord{});
    impl_->maps.set_teaching_unfinished(true);
  }
  // With --replace nothing is written before finish(): the old map stays whole until the new
  // one takes its place in one transaction.
  impl_->generation = impl_->maps.generation();
  batch.commit();
}

TeachingWriter::~TeachingWriter() = default;

void TeachingWriter::on_event(const Event& e, const controller::core::Controller& ctl) {
  if (impl_->replace) return;
  const controller::map::WorldMap& map = ctl.map();
  if (const auto* v = e.get<ViewpointAdded>()) {
    storage::Batch batch(impl_->db);
    impl_->check_unchanged();
    impl_->maps.write_room(room_record(map.room(v->room)));
    impl_->generation = impl_->maps.generation();
    batch.commit();
  } else if (const auto* s = e.get<controller::core::PlaceSimilarityUpdated>()) {
    storage::Batch batch(impl_->db);
    storage::SimilarityStore(impl_->db).write(storage::similarity_of(map, s->place));
    batch.commit();
  } else if (const auto* t = e.get<PlaceTaught>()) {
    const controller::map::Place& p = map.place(t->place);
    const controller::map::Room& room = map.room(p.room);
    storage::Batch batch(impl_->db);
    impl_->check_unchanged();
    if (!impl_->maps.read_room(std::string(room.name.view())))  // a room with no viewpoint yet
      impl_->maps.write_room(room_record(room));
    impl_->maps.write_place(storage::PlaceRecord{std::string(p.name.view()),
                                                 std::string(room.name.view()), p.pose_in_room,
                                                 storage::to_record(p.grid, "place", p.pose_in_room)});
    impl_->generation = impl_->maps.generation();
    batch.commit();
  }
}

void TeachingWriter::finish(const controller::core::Controller& ctl) {
  storage::Batch batch(impl_->db);
  const storage::MapRecord m = storage::to_record(ctl.map());
  if (impl_->replace) {
    start_run(impl_->db, impl_->run);
    impl_->maps.replace_all(m);
  } else {
    impl_->check_unchanged();
    for (const auto& r : m.rooms) impl_->maps.write_room(r);
    for (const auto& p : m.places) impl_->maps.write_place(p);
    for (const auto& t : m.transforms) impl_->maps.write_transform(t);
  }
  storage::NetworkStore net(impl_->db);
  for (const storage::LinkRecord& l : storage::links_of(ctl.map())) net.upsert_link(l);
  storage::SimilarityStore similarity(impl_->db);
  for (const controller::map::PlaceId p : controller::map::places(ctl.map()))
    similarity.write(storage::similarity_of(ctl.map(), p));
  impl_->maps.set_teaching_unfinished(false);
  batch.commit();
}

void save_room_grids(const std::string& db_path, const RunInfo& run,
                     const controller::core::Controller& ctl, std::int64_t loaded_generation) {
  storage::Database db(db_path, storage::OpenMode::kReadWrite);
  storage::MapStore maps(db);
  // Under the write lock: what is compared is what is overwritten.
  storage::Batch batch(db);
  if (!maps.has_map()) throw std::runtime_error(db_path + ": holds no taught map to update");
  const std::int64_t now = maps.generation();
  if (now != loaded_generation)
    throw std::runtime_error(
        db_path + ": the stored map changed after it was loaded (generation " +
        std::to_string(loaded_generation) + " became " + std::to_string(now) +
        ": taught again, imported or adapted by another run); the adapted room grids were not "
        "written, so the newer map stays as it is");
  start_run(db, run);
  const std::vector<std::string> stored = maps.room_names();
  const controller::map::WorldMap& map = ctl.map();
  for (const controller::map::RoomId i : controller::map::rooms(map)) {
    const std::string name(map.room(i).name.view());
    if (std::find(stored.begin(), stored.end(), name) == stored.end())
      throw std::runtime_error(db_path + ": has no room '" + name + "'");
    maps.write_room(room_record(map.room(i)));
  }
  batch.commit();
}

void save_taught_map(const std::string& db_path, bool replace, const RunInfo& run,
                     const controller::core::Controller& ctl) {
  storage::Database db(db_path, storage::OpenMode::kReadWrite);
  storage::MapStore maps(db);
  storage::Batch batch(db);
  if (maps.has_map() && !maps.teaching_unfinished() && !replace)
    throw std::runtime_error(db_path + ": already holds a taught map; pass --replace to overwrite it");
  start_run(db, run);
  maps.replace_all(storage::to_record(ctl.map()));
  storage::NetworkStore net(db);
  for (const storage::LinkRecord& l : storage::links_of(ctl.map())) net.upsert_link(l);
  storage::SimilarityStore similarity(db);
  for (const controller::map::PlaceId p : controller::map::places(ctl.map()))
    similarity.write(storage::similarity_of(ctl.map(), p));
  maps.set_teaching_unfinished(false);
  batch.commit();
}

}  // namespace magellan::host
