// The operator's actions on a Session (console/operator.hpp).
#include <stdexcept>

#include "console/format.hpp"
#include "console/session.hpp"
#include "host/sim/teaching.hpp"

namespace magellan::console {

namespace cc = controller::core;
namespace command = controller::core::command;

bool Session::refuse_when(bool cond, const std::string& why) {
  if (cond) note(cc::Severity::kWarning, why);
  return cond;
}

std::uint32_t Session::submit(const cc::Command& c) {
  if (refuse_when(!sim_, std::string(to_string(c.type())) + " not sent: inspecting a database, there is no robot"))
    return 0;
  const cc::Command issued = book_.issue(c);
  if (!ctl_->submit(issued)) {
    book_.drop_pending("the controller's inbox is full", false);
    note(cc::Severity::kError, std::string(to_string(c.type())) + " not sent: the controller's inbox is full");
    return 0;
  }
  if (const auto* p = c.get<cc::SetPose>(); p && !p->room.empty()) told_room_ = p->room.view();
  return issued.id;
}

bool Session::tell_pose_in(const std::string& room) {
  const hal::sim::World& w = sim_->world();
  const hal::sim::Room* target = w.find_room(room);
  if (refuse_when(!target, "world " + w.name + " has no room '" + room + "'")) return false;
  const bool known = ctl_->map().find_room(room).valid();
  submit(command::set_pose(host::sim::to_room_frame(w, room, sim_->truth().pose), room));
  if (known) return true;
  // The transforms between the new room's frame and those the map has, as measured: commands
  // of one tick run in order, so the room exists when they do.
  for (const auto r : controller::map::rooms(ctl_->map())) {
    const hal::sim::Room* other = w.find_room(ctl_->map().room(r).name.view());
    if (other) submit(command::set_room_transform(other->name, room, target->frame.inverse() * other->frame));
  }
  return true;
}

bool Session::ready_for(const std::string& room, bool tell_pose) {
  if (tell_pose) return tell_pose_in(room);
  if (room == active_room()) return true;
  // The sweep's pose is the estimate in the active room's frame: move it into the room's.
  const auto r = ctl_->map().find_room(room);
  const auto a = ctl_->snapshot().active_room;
  if (refuse_when(!r.valid() || !a.valid() || !ctl_->map().room_transform(a, r),
                  "the robot's pose is in room " + active_room() + "'s frame and the map has no transform to " +
                      room + ": tell the pose instead"))
    return false;
  submit(command::set_room(room));
  return true;
}

std::uint32_t Session::drive_to(const hal::Pose2& world_pose, bool heading) {
  if (refuse_when(!sim_, "no robot to drive")) return 0;
  const hal::sim::Room* r = sim_->world().find_room(active_room());
  if (refuse_when(!r, "the robot has no active room to drive in")) return 0;
  return submit(command::go_to(r->frame.inverse() * world_pose, heading));
}

std::uint32_t Session::drive_by(double forward_m, double turn_rad) {
  const hal::Pose2 pose = ctl_->snapshot().odometry.pose;
  return submit(command::go_to(pose * hal::Pose2{forward_m, 0.0, turn_rad}, true));
}

std::uint32_t Session::stop() {
  book_.drop_pending("stopped", true);
  return submit(command::stop());
}

std::uint32_t Session::add_viewpoint(const std::string& room, bool tell_pose) {
  if (refuse_when(!sim_, "no robot to sweep") || refuse_when(busy(), "the robot is busy") ||
      !ready_for(room, tell_pose))
    return 0;
  return submit(command::add_room_viewpoint(room));
}

std::uint32_t Session::teach_place(const std::string& name, const std::string& room, bool tell_pose) {
  if (refuse_when(!sim_, "no robot to sweep") || refuse_when(busy(), "the robot is busy") ||
      refuse_when(name.empty(), "a place needs a name") || !ready_for(room, tell_pose))
    return 0;
  return submit(command::teach_place(name, room));
}

std::uint32_t Session::link(const std::string& from, const std::string& to, double confidence, bool both_ways) {
  const std::uint32_t id = submit(command::add_link(from, to, confidence));
  return both_ways && id ? submit(command::add_link(to, from, confidence)) : id;
}

std::uint32_t Session::recognize(bool apply) {
  if (refuse_when(busy(), "the robot is busy")) return 0;
  return submit(command::recognize(apply));
}

std::uint32_t Session::navigate(const std::string& place) {
  if (refuse_when(place.empty(), "pick a destination first")) return 0;
  const cc::Snapshot& s = ctl_->snapshot();
  if (refuse_when(s.activity != cc::Activity::kIdle, "the robot is sweeping or recognizing: wait for it"))
    return 0;
  return submit(command::navigate_to(place));
}

std::uint32_t Session::cancel_navigation() { return submit(command::cancel_navigation()); }

std::uint32_t Session::recognize_now() { return submit(command::recognize_now()); }

bool Session::delete_place(const std::string& name) {
  if (refuse_when(!writer_, "inspecting: the database is read only") ||
      refuse_when(busy(), "the robot is busy: stop it before deleting"))
    return false;
  if (refuse_when(!writer_->remove_place(name), db_path_ + " has no place '" + name + "'")) return false;
  reload();
  note(cc::Severity::kInfo, "deleted place " + name + " and its links from " + db_path_ +
                                "; the controller reloaded the map (it has no command to forget a place)");
  return true;
}

bool Session::delete_link(const std::string& from, const std::string& to) {
  if (refuse_when(!writer_, "inspecting: the database is read only") ||
      refuse_when(busy(), "the robot is busy: stop it before deleting"))
    return false;
  if (refuse_when(!writer_->remove_link(from, to), db_path_ + " has no link " + from + " -> " + to)) return false;
  reload();
  note(cc::Severity::kInfo, "deleted link " + from + " -> " + to + " from " + db_path_ +
                                "; the controller reloaded the map (it has no command to forget a link)");
  return true;
}

void Session::kidnap(const hal::Pose2& p) {
  if (refuse_when(!sim_, "no robot to move")) return;
  host::sim::put_down(*sim_, p);
  note(cc::Severity::kInfo, format("robot moved to (%.2f, %.2f) m %.0f deg without telling it", p.x, p.y,
                                   hal::rad_to_deg(p.theta)));
}

bool Session::set_door(const std::string& name, bool closed) {
  if (refuse_when(!sim_, "no world")) return false;
  try {
    sim_->set_door(name, closed);
  } catch (const std::invalid_argument& e) {
    note(cc::Severity::kWarning, e.what());
    return false;
  }
  note(cc::Severity::kInfo, "door " + name + (closed ? " closed" : " opened"));
  return true;
}

bool Session::apply_layout(const std::string& name) {
  if (refuse_when(!sim_, "no world")) return false;
  try {
    if (name.empty())
      sim_->reset_layout();
    else
      sim_->apply_layout(name);
  } catch (const std::invalid_argument& e) {
    note(cc::Severity::kWarning, e.what());
    return false;
  }
  note(cc::Severity::kInfo, name.empty() ? "furniture as built" : "layout " + name + " applied");
  return true;
}

void Session::set_people(bool on) {
  if (refuse_when(!sim_, "no world")) return;
  sim_->set_people_enabled(on);
  note(cc::Severity::kInfo, on ? "people walking" : "people switched off");
}

}  // namespace magellan::console
