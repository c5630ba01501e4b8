#include "host/replay/command_codec.hpp"

#include <string>

namespace magellan::host::replay {

using hal::replay::ByteReader;
using hal::replay::ByteWriter;
namespace core = controller::core;

namespace {

void put(ByteWriter& w, const hal::Pose2& p) {
  w.f64(p.x);
  w.f64(p.y);
  w.f64(p.theta);
}
void put(ByteWriter& w, const core::Name& n) {
  w.u8(static_cast<std::uint8_t>(n.view().size()));
  w.flag(n.truncated());
  w.bytes(n.c_str(), n.view().size());
}
void put(ByteWriter& w, const core::Stretch& s) {
  w.i32(s.scans);
  w.i32(s.centre);
}

hal::Pose2 pose(ByteReader& r) {
  hal::Pose2 p;
  p.x = r.f64("command pose x");
  p.y = r.f64("command pose y");
  p.theta = r.f64("command pose theta");
  return p;
}
core::Name name(ByteReader& r) {
  const std::uint8_t n = r.u8("command name length");
  if (n > core::Name::kMaxLength)
    r.fail("command name length", "is " + std::to_string(n) + ", beyond " + std::to_string(core::Name::kMaxLength));
  const bool truncated = r.flag("command name truncated");
  std::string s(r.take(n, "command name"));
  if (truncated) {
    if (n != core::Name::kMaxLength) r.fail("command name truncated", "is set on a name shorter than the limit");
    s += '?';  // one byte more than the limit: the controller holds the first 39 and the flag
  }
  return core::Name(s);
}
core::Stretch stretch(ByteReader& r) {
  core::Stretch s;
  s.scans = r.i32("command stretch scans");
  s.centre = r.i32("command stretch centre");
  return s;
}

core::CommandBody body(ByteReader& r, std::uint8_t type) {
  switch (static_cast<core::CommandType>(type)) {
    case core::CommandType::kGoToPose: {
      core::GoToPose m;
      m.pose = pose(r);
      m.use_heading = r.flag("use_heading");
      return m;
    }
    case core::CommandType::kStop: return core::Stop{};
    case core::CommandType::kSetPose: {
      core::SetPose m;
      m.pose = pose(r);
      m.room = name(r);
      return m;
    }
    case core::CommandType::kSetRoom: return core::SetRoom{name(r)};
    case core::CommandType::kAddRoomViewpoint: {
      core::AddRoomViewpoint m;
      m.room = name(r);
      m.stretch = stretch(r);
      return m;
    }
    case core::CommandType::kTeachPlace: {
      core::TeachPlace m;
      m.place = name(r);
      m.room = name(r);
      m.stretch = stretch(r);
      return m;
    }
    case core::CommandType::kRecognize: {
      core::Recognize m;
      m.use_heading_prior = r.flag("use_heading_prior");
      m.heading_prior_rad = r.f64("heading_prior_rad");
      m.apply = r.flag("apply");
      m.use_pose_prior = r.flag("use_pose_prior");
      m.prior_sigma_m = r.f64("prior_sigma_m");
      m.stretch = stretch(r);
      return m;
    }
    case core::CommandType::kSetRoomTransform: {
      core::SetRoomTransform m;
      m.from = name(r);
      m.to = name(r);
      m.from_to = pose(r);
      return m;
    }
    case core::CommandType::kAddLink: {
      core::AddLink m;
      m.from = name(r);
      m.to = name(r);
      m.confidence = r.f64("confidence");
      return m;
    }
    case core::CommandType::kNavigateTo: return core::NavigateTo{name(r)};
    case core::CommandType::kCancelNavigation: return core::CancelNavigation{};
    case core::CommandType::kRecognizeNow: return core::RecognizeNow{};
  }
  r.fail("command type", "is " + std::to_string(type) + ", not one of the 12 commands (0 to 11)");
}

}  // namespace

void encode(ByteWriter& w, const core::Command& c) {
  w.u32(c.id);
  w.u8(static_cast<std::uint8_t>(c.type()));
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, core::GoToPose>) {
          put(w, m.pose);
          w.flag(m.use_heading);
        } else if constexpr (std::is_same_v<T, core::SetPose>) {
          put(w, m.pose);
          put(w, m.room);
        } else if constexpr (std::is_same_v<T, core::SetRoom>) {
          put(w, m.room);
        } else if constexpr (std::is_same_v<T, core::AddRoomViewpoint>) {
          put(w, m.room);
          put(w, m.stretch);
        } else if constexpr (std::is_same_v<T, core::TeachPlace>) {
          put(w, m.place);
          put(w, m.room);
          put(w, m.stretch);
        } else if constexpr (std::is_same_v<T, core::Recognize>) {
          w.flag(m.use_heading_prior);
          w.f64(m.heading_prior_rad);
          w.flag(m.apply);
          w.flag(m.use_pose_prior);
          w.f64(m.prior_sigma_m);
          put(w, m.stretch);
        } else if constexpr (std::is_same_v<T, core::SetRoomTransform>) {
          put(w, m.from);
          put(w, m.to);
          put(w, m.from_to);
        } else if constexpr (std::is_same_v<T, core::AddLink>) {
          put(w, m.from);
          put(w, m.to);
          w.f64(m.confidence);
        } else if constexpr (std::is_same_v<T, core::NavigateTo>) {
          put(w, m.place);
        }
      },
      c.body);
}

core::Command decode_command(ByteReader& r) {
  core::Command c;
  c.id = r.u32("command id");
  const std::uint8_t type = r.u8("command type");
  c.body = body(r, type);
  return c;
}

}  // namespace magellan::host::replay
