#include "controller/app/map_db.hpp"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "controller/app/report.hpp"
#include "storage/controller_map.hpp"
#include "storage/database.hpp"
#include "storage/map_store.hpp"
#include "storage/network_store.hpp"
#include "storage/run_store.hpp"

namespace magellan::app {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

bool has_taught_map(const std::string& db_path) {
  if (db_path.empty() || !std::filesystem::exists(db_path)) return false;
  storage::Database db(db_path, storage::OpenMode::kReadOnly);
  return storage::MapStore(db).has_map();
}

bool load_taught_map(const std::string& db_path, const sim::World& world,
                     controller::core::Controller& ctl) {
  if (db_path.empty() || !std::filesystem::exists(db_path)) return false;
  storage::Database db(db_path, storage::OpenMode::kReadOnly);
  storage::MapStore maps(db);
  if (!maps.has_map()) return false;
  const storage::MapRecord m = maps.read_all();
  for (const sim::Place& p : world.places) {
    bool found = false;
    for (const auto& sp : m.places) found = found || sp.name == p.name;
    if (!found)
      throw std::runtime_error(db_path + ": holds a map without place '" + p.name + "' of world '" +
                               world.name + "' (taught from another world?); pass --db with "
                               "another file, or teach again with --replace");
  }
  storage::NetworkStore net(db);
  try {
    storage::load_map(m, net.read_links(), ctl.map());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(db_path + ": " + e.what());
  }
  return true;
}

TeachReport load_or_teach(const std::string& db_path, sim::Simulator& sim,
                          controller::core::Controller& ctl, Host& host) {
  TeachReport r;
  if (load_taught_map(db_path, sim.world(), ctl)) {
    r.loaded = true;
    r.rooms = ctl.map().room_count();
    r.places = ctl.map().place_count();
    return r;
  }
  Progress progress("teaching " + sim.world().name, 1000);
  return teach_world(sim, ctl, host, [&](int d, int t) {
    progress.update(static_cast<std::uint64_t>(d * 1000 / t));
  });
}

struct TeachingWriter::Impl {
  storage::Database db;
  storage::MapStore maps{db};
  Impl(const std::string& path) : db(path, storage::OpenMode::kReadWrite) {}
};

TeachingWriter::TeachingWriter(const std::string& db_path, bool replace, const sim::World& world,
                               std::uint64_t seed, const std::string& options)
    : impl_(std::make_unique<Impl>(db_path)) {
  if (impl_->maps.has_map() && !replace)
    throw std::runtime_error(db_path + ": already holds a taught map; pass --replace to overwrite it");
  storage::Batch batch(impl_->db);
  storage::RunStore(impl_->db).start_run(
      storage::RunRecord{0, utc_now(), world.name, seed, MAGELLAN_VERSION, options});
  if (replace) impl_->maps.replace_all(storage::MapRecord{});
  batch.commit();
}

TeachingWriter::~TeachingWriter() = default;

void TeachingWriter::on_event(const controller::core::Event& e,
                              const controller::core::Controller& ctl) {
  using controller::core::EventType;
  const controller::core::WorldMap& map = ctl.map();
  if (e.type == EventType::kViewpointAdded && e.room >= 0) {
    const auto& room = map.room(e.room);
    storage::Batch batch(impl_->db);
    impl_->maps.write_room(storage::RoomRecord{std::string(room.name.view()), "",
                                               storage::to_record(room.grid, "room", {})});
    batch.commit();
  } else if (e.type == EventType::kPlaceTaught && e.place >= 0) {
    const auto& p = map.place(e.place);
    storage::Batch batch(impl_->db);
    const auto& room = map.room(p.room);
    if (!impl_->maps.read_room(std::string(room.name.view())))  // a room with no viewpoint yet
      impl_->maps.write_room(storage::RoomRecord{std::string(room.name.view()), "",
                                                 storage::to_record(room.grid, "room", {})});
    impl_->maps.write_place(storage::PlaceRecord{std::string(p.name.view()),
                                                 std::string(map.room(p.room).name.view()),
                                                 p.pose_in_room,
                                                 storage::to_record(p.grid, "place", p.pose_in_room)});
    batch.commit();
  }
}

void TeachingWriter::finish(const controller::core::Controller& ctl) {
  storage::Batch batch(impl_->db);
  const storage::MapRecord m = storage::to_record(ctl.map());
  for (const auto& r : m.rooms) impl_->maps.write_room(r);
  for (const auto& p : m.places) impl_->maps.write_place(p);
  for (const auto& t : m.transforms) impl_->maps.write_transform(t);
  storage::NetworkStore net(impl_->db);
  for (const storage::LinkRecord& l : storage::links_of(ctl.map())) net.upsert_link(l);
  batch.commit();
}

void save_room_grids(const std::string& db_path, const sim::World& world, std::uint64_t seed,
                     const std::string& options, const controller::core::Controller& ctl) {
  storage::Database db(db_path, storage::OpenMode::kReadWrite);
  storage::MapStore maps(db);
  if (!maps.has_map()) throw std::runtime_error(db_path + ": holds no taught map to update");
  storage::Batch batch(db);
  storage::RunStore(db).start_run(
      storage::RunRecord{0, utc_now(), world.name, seed, MAGELLAN_VERSION, options});
  const std::vector<std::string> stored = maps.room_names();
  const controller::core::WorldMap& map = ctl.map();
  for (int i = 0; i < map.room_count(); ++i) {
    const auto& room = map.room(i);
    const std::string name(room.name.view());
    if (std::find(stored.begin(), stored.end(), name) == stored.end())
      throw std::runtime_error(db_path + ": has no room '" + name + "'");
    maps.write_room(storage::RoomRecord{name, "", storage::to_record(room.grid, "room", {})});
  }
  batch.commit();
}

void save_taught_map(const std::string& db_path, bool replace, const sim::World& world,
                     std::uint64_t seed, const std::string& options,
                     const controller::core::Controller& ctl) {
  storage::Database db(db_path, storage::OpenMode::kReadWrite);
  storage::MapStore maps(db);
  if (maps.has_map() && !replace)
    throw std::runtime_error(db_path + ": already holds a taught map; pass --replace to overwrite it");
  storage::Batch batch(db);
  storage::RunStore runs(db);
  runs.start_run(storage::RunRecord{0, utc_now(), world.name, seed, MAGELLAN_VERSION, options});
  maps.replace_all(storage::to_record(ctl.map()));
  storage::NetworkStore net(db);
  for (const storage::LinkRecord& l : storage::links_of(ctl.map())) net.upsert_link(l);
  batch.commit();
}

}  // namespace magellan::app
