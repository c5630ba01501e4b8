#include "controller/core/options.hpp"

namespace magellan::controller::core {

void check(const ControllerOptions& o, const base::OptionCheck& c) {
  c.range("max_rooms", o.max_rooms, 1, kMaxRooms);
  c.range("max_places", o.max_places, 1, kMaxPlaces);
  c.range("max_links", o.max_links, 1, kMaxLinks);
  c.nested("grid", o.grid);
  c.require(o.grid.width % 2 == 0 && o.grid.height % 2 == 0, "grid", "width and height must be even");
  c.range("room_width", o.room_width, 0, 8192);
  c.range("room_height", o.room_height, 0, 8192);
  c.require(o.room_width % 2 == 0 && o.room_height % 2 == 0, "room_width", "room width and height must be even");
  c.range("stretch_capacity", o.stretch_capacity, 0, 4096);
  c.nested("fusion", o.fusion);
  c.nested("sonar_gate", o.sonar_gate);
  c.nested("sweep", o.sweep);
  c.nested("recognition", o.recognition);
  c.range("job_budget_per_tick", o.job_budget_per_tick, std::int64_t{1}, std::int64_t{1} << 40);
  c.nested("motion", o.motion);
  c.nested("localization", o.localization);
  c.nested("navigation", o.navigation);
  c.nested("executive", o.executive);
  c.nested("guard", o.guard);
  c.nested("health", o.health);
  c.range("short_term_grids", o.short_term_grids, 1, 16);
  c.range("inbox_capacity", o.inbox_capacity, 1, 4096);
  c.range("outbox_capacity", o.outbox_capacity, 1, 65536);
}

}  // namespace magellan::controller::core
