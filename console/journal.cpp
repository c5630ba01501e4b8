#include "console/journal.hpp"

#include <utility>

#include "console/format.hpp"

namespace magellan::console {

namespace cc = controller::core;
namespace cm = controller::map;

namespace {

std::string room_name(const cm::WorldMap& map, cm::RoomId r) {
  return r.valid() && r.value < map.room_count() ? std::string(map.room(r).name.view()) : "-";
}
std::string place_name(const cm::WorldMap& map, cm::PlaceId p) {
  return p.valid() && p.value < map.place_count() ? std::string(map.place(p).name.view()) : "-";
}

std::string pose(const hal::Pose2& p) {
  return format("(%.2f, %.2f) m %.1f deg", p.x, p.y, hal::rad_to_deg(p.theta));
}

const char* source(cc::PoseSource s) {
  switch (s) {
    case cc::PoseSource::kOperator: return "the operator";
    case cc::PoseSource::kRecognition: return "recognition";
    case cc::PoseSource::kRoomChange: return "a room change";
  }
  return "?";
}

// One describing function per event type, picked by overload.
struct Describe {
  const cc::Event& e;
  const cm::WorldMap& map;
  std::string operator()(const cc::GoalReached&) const { return "goal reached at " + pose(e.pose); }
  std::string operator()(const cc::GoalFailed& m) const {
    return std::string("goal failed: ") + (m.reason == cc::GoalFailure::kBlocked ? "blocked" : "timed out");
  }
  std::string operator()(const cc::Bumped&) const { return "bumped at " + pose(e.pose); }
  std::string operator()(const cc::PoseDefined& m) const {
    return "pose set by " + std::string(source(m.source)) + ": " + pose(m.pose) + " in " + room_name(map, e.room);
  }
  std::string operator()(const cc::ViewpointAdded& m) const {
    const int n = m.room.valid() ? map.room(m.room).viewpoints : 0;
    return format("viewpoint %d of room %s swept", n, room_name(map, m.room).c_str());
  }
  std::string operator()(const cc::PlaceTaught& m) const {
    return "place " + std::string(m.name.view()) + " taught in " + room_name(map, m.room) + " at " + pose(m.pose);
  }
  std::string operator()(const cc::Recognized& m) const {
    const auto& r = m.result;
    if (r.status == controller::recognition::RecognitionStatus::kNoPlaces) return "recognition: no places taught";
    std::string text = format("recognition: %s %s, score %d, margin %d, %lld evaluations",
                              to_string(r.status), std::string(m.place_name.view()).c_str(), r.score,
                              r.margin, static_cast<long long>(r.evaluations));
    if (r.status == controller::recognition::RecognitionStatus::kAmbiguous) {
      text += std::string(" (") + to_string(r.ambiguity) + "; candidates";
      for (int i = 0; i < r.candidate_count; ++i) text += " " + place_name(map, r.candidates[i].place);
      text += ")";
    }
    if (r.resolved_by_prior) text += ", resolved by the pose prior";
    return text;
  }
  std::string operator()(const cc::RoomChanged& m) const { return "room " + room_name(map, m.room) + " active"; }
  std::string operator()(const cc::SweepFailed& m) const {
    return std::string("the sweep did not complete: ") + to_string(m.reason);
  }
  std::string operator()(const cc::FrameRejected& m) const {
    return std::string("frames not used: ") + to_string(m.reason);
  }
  std::string operator()(const cc::ReadingsDropped& m) const {
    return format("readings dropped: %d sonar, %d IR%s", m.sonar, m.ir, m.laser_scan ? ", a laser scan" : "");
  }
  std::string operator()(const cc::FramesMissed& m) const {
    return format("frames missed: %.2f s without one", static_cast<double>(m.gap_us) * 1e-6);
  }
  std::string operator()(const cc::InputStale& m) const {
    return format("input stale for %.2f s: stopped", static_cast<double>(m.age_us) * 1e-6);
  }
  std::string operator()(const cc::InputRestored& m) const {
    return format("input restored after %.2f s", static_cast<double>(m.stale_us) * 1e-6);
  }
  std::string operator()(const cc::SensorExcluded& m) const {
    return format("%s %d..%d excluded: %s", to_string(m.kind), m.first, m.first + m.count - 1, to_string(m.fault));
  }
  std::string operator()(const cc::SensorRestored& m) const {
    return format("%s %d..%d restored", to_string(m.kind), m.first, m.first + m.count - 1);
  }
  std::string operator()(const cc::CommandRejected& m) const {
    return std::string(to_string(m.command)) + " refused: " + to_string(m.reason);
  }
  std::string operator()(const cc::PoseCorrected& m) const {
    const double turn = hal::rad_to_deg(hal::wrap_angle(m.after.theta - m.before.theta));
    return format("pose corrected by %.1f in, %.2f deg (%s, score %d, margin %d)", m.correction_m / 0.0254,
                  turn, to_string(m.registration.status), m.registration.score, m.registration.margin);
  }
  std::string operator()(const cc::RegistrationRejected& m) const {
    return format("registration rejected: %s (score %d, margin %d, agreement %.2f)",
                  to_string(m.registration.status), m.registration.score, m.registration.margin,
                  m.registration.agreement);
  }
  std::string operator()(const cc::RoomTransformSet& m) const {
    return "transform " + room_name(map, m.from) + " -> " + room_name(map, m.to) + " set";
  }
  std::string operator()(const cc::PlaceSimilarityUpdated& m) const {
    const cm::Place& p = map.place(m.place);
    if (p.similar_count == 0) return "place " + place_name(map, m.place) + " compared: alike to none";
    return format("place %s compared: most alike %s (distinctness %.2f)", place_name(map, m.place).c_str(),
                  place_name(map, p.similar[0].other).c_str(), p.similar[0].distinctness());
  }
  std::string operator()(const cc::LinkAdded& m) const {
    return format("link %s -> %s, confidence %.2f", place_name(map, m.from).c_str(),
                  place_name(map, m.to).c_str(), m.confidence);
  }
};

}  // namespace

std::string describe(const cc::Event& e, const cm::WorldMap& map) {
  return std::visit(Describe{e, map}, e.body);
}

void Journal::add(LogEntry e) {
  entries_.push_back(std::move(e));
  ++total_;
  if (entries_.size() > kMaxEntries) entries_.pop_front();
}

void Journal::note(cc::Severity s, std::uint64_t tick, double time_s, std::string text) {
  add({tick, time_s, s, "console", std::move(text)});
}

void Journal::record(const cc::Event& e, const cc::Controller& ctl, std::uint64_t tick, double job_seconds,
                     std::optional<hal::Pose2> truth_in_answer_room) {
  add({tick, static_cast<double>(e.timestamp_us) * 1e-6, e.severity, to_string(e.type()),
       describe(e, ctl.map())});
  if (const auto* r = e.get<cc::Recognized>()) {
    const auto ranking = ctl.recognizer().ranking();
    recognition_.emplace(RecognitionRecord{tick, *r, {ranking.begin(), ranking.end()},
                                           ctl.recognition_grid(), job_seconds,
                                           ctl.snapshot().job_ticks, truth_in_answer_room});
  } else if (const auto* c = e.get<cc::PoseCorrected>()) {
    correction_.emplace(CorrectionRecord{tick, true, c->before, c->after, c->registration});
    registration_ = correction_;
  } else if (const auto* j = e.get<cc::RegistrationRejected>()) {
    registration_.emplace(CorrectionRecord{tick, false, e.pose, e.pose, j->registration});
  }
}

}  // namespace magellan::console
