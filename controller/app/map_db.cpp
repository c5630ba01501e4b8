#include "controller/app/map_db.hpp"

#include <ctime>
#include <filesystem>
#include <stdexcept>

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
