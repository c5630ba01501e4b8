#include "host/map_writer.hpp"

#include "host/link_log.hpp"

#include "storage/controller_map.hpp"
#include "storage/database.hpp"
#include "storage/map_store.hpp"
#include "storage/network_store.hpp"
#include "storage/run_store.hpp"

namespace magellan::host {

namespace cc = controller::core;
namespace cm = controller::map;

struct MapWriter::Impl {
  storage::Database db;
  storage::MapStore maps{db};
  storage::NetworkStore net{db};
  std::int64_t run = 0;
  explicit Impl(const std::string& path) : db(path, storage::OpenMode::kReadWrite) {}

  void write_room(const cm::Room& room) {
    maps.write_room({std::string(room.name.view()), "", storage::to_record(room.grid, "room", {})});
  }
  // A room the controller knows but the file does not yet (a place or a transform before the
  // room's first viewpoint) goes in with the grid it has.
  void ensure_room(const cm::Room& room) {
    if (!maps.read_room(std::string(room.name.view()))) write_room(room);
  }
};

MapWriter::MapWriter(const std::string& db_path, const RunInfo& run)
    : impl_(std::make_unique<Impl>(db_path)) {
  impl_->run = storage::RunStore(impl_->db).start_run(
      storage::RunRecord{0, utc_now(), run.world, run.seed, MAGELLAN_VERSION, run.options});
}

MapWriter::~MapWriter() = default;

const std::string& MapWriter::path() const { return impl_->db.path(); }

void MapWriter::on_event(const cc::Event& e, const cc::Controller& ctl) {
  const cm::WorldMap& map = ctl.map();
  Impl& w = *impl_;
  if (const auto* v = e.get<cc::ViewpointAdded>()) {
    storage::Batch batch(w.db);
    w.write_room(map.room(v->room));
    batch.commit();
  } else if (const auto* t = e.get<cc::PlaceTaught>()) {
    const cm::Place& p = map.place(t->place);
    storage::Batch batch(w.db);
    w.ensure_room(map.room(p.room));
    w.maps.write_place({std::string(p.name.view()), std::string(map.room(p.room).name.view()),
                        p.pose_in_room, storage::to_record(p.grid, "place", p.pose_in_room)});
    batch.commit();
  } else if (const auto* r = e.get<cc::RoomTransformSet>()) {
    storage::Batch batch(w.db);
    w.ensure_room(map.room(r->from));
    w.ensure_room(map.room(r->to));
    // The controller maps `from` coordinates into `to`; storage keeps the pose of `to`'s frame
    // in `from`'s, which maps the other way (storage/records.hpp).
    w.maps.write_transform({std::string(map.room(r->from).name.view()),
                            std::string(map.room(r->to).name.view()),
                            map.room_transform(r->from, r->to)->inverse()});
    batch.commit();
  } else if (const auto* l = e.get<cc::LinkAdded>()) {
    const cm::Link& link = map.link(l->link);
    w.net.upsert_link({std::string(map.place(link.from).name.view()),
                       std::string(map.place(link.to).name.view()), link.confidence,
                       link.successes, link.failures});
  } else if (const auto* c = e.get<cc::LinkConfidenceChanged>()) {
    // What navigation learned: a row of link_events under this run, as `magellan navigate`
    // writes it.
    record_confidence_change(w.db, w.run, *c, ctl);
  }
}

bool MapWriter::remove_place(const std::string& name) { return impl_->maps.remove_place(name); }

bool MapWriter::remove_link(const std::string& from, const std::string& to) {
  return impl_->net.remove_link(from, to);
}

}  // namespace magellan::host
