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

std::string link_name(const cm::WorldMap& map, cm::LinkId l) {
  if (!l.valid() || l.value >= map.link_count()) return "-";
  return place_name(map, map.link(l).from) + " -> " + place_name(map, map.link(l).to);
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
      for (int i = 0; i < r.candidate_count; ++i) text.append(" ").append(place_name(map, r.candidates[i].place));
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
  // Navigation.
  std::string operator()(const cc::NavigationStarted& m) const {
    return "navigation to " + place_name(map, m.goal) + " started";
  }
  std::string operator()(const cc::PhaseChanged& m) const { return std::string("executive: ") + to_string(m.phase); }
  std::string operator()(const cc::Localized& m) const {
    std::string text = "localized at " + place_name(map, m.place) + (m.global ? " (global)" : " (with the pose prior)");
    if (m.resolved) text += ", resolved by a short move";
    if (m.hypothesis) text += ", a hypothesis among look-alikes";
    if (m.start.valid()) text += ", so the start was " + place_name(map, m.start);
    if (m.by_odometry) text = "nearest place " + place_name(map, m.place) + " by the registered pose";
    return text;
  }
  std::string operator()(const cc::RoutePlanned& m) const {
    std::string text = "route from " + place_name(map, m.from) + " to " + place_name(map, m.goal) + ":";
    for (int i = 0; i < m.route.count; ++i) text.append(" ").append(link_name(map, m.route.links[i]));
    text += format(", cost %.2f", m.route.cost);
    if (m.replans > 0) text += format(" (re-plan %d)", m.replans);
    return text;
  }
  std::string operator()(const cc::LinkStarted& m) const {
    return format("traversing %s (confidence %.2f, time limit %.0f s)", link_name(map, m.link).c_str(),
                  m.confidence, m.time_limit_s);
  }
  std::string operator()(const cc::LinkTraversed& m) const {
    if (m.success)
      return format("arrived over %s: %.1f m in %.0f s", link_name(map, m.link).c_str(), m.distance_m, m.seconds);
    return format("%s failed: %s after %.1f m, %.0f s", link_name(map, m.link).c_str(), to_string(m.failure),
                  m.distance_m, m.seconds);
  }
  std::string operator()(const cc::LinkConfidenceChanged& m) const {
    return format("link %s -> %s learned: confidence %.3f -> %.3f (%s)", place_name(map, m.from).c_str(),
                  place_name(map, m.to).c_str(), m.before, m.after, controller::navigation::to_string(m.reason));
  }
  std::string operator()(const cc::LostDetected& m) const {
    return std::string("lost (") + to_string(m.reason) + "): recognizing again";
  }
  std::string operator()(const cc::NavigationFinished& m) const {
    return format("navigation to %s: %s, %d links, %d failures, %d re-plans", place_name(map, m.goal).c_str(),
                  to_string(m.outcome), m.links, m.failures, m.replans);
  }
};

bool about_navigation(const cc::Event& e) {
  switch (e.type()) {
    case cc::EventType::kNavigationStarted:
    case cc::EventType::kPhaseChanged:
    case cc::EventType::kLocalized:
    case cc::EventType::kRoutePlanned:
    case cc::EventType::kLinkStarted:
    case cc::EventType::kLinkTraversed:
    case cc::EventType::kLinkConfidenceChanged:
    case cc::EventType::kLostDetected:
    case cc::EventType::kNavigationFinished: return true;
    default: return false;
  }
}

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

void Journal::forget_map_results() {
  recognition_.reset();
  navigation_.reset();
  navigation_log_.clear();
}

void Journal::record_navigation(const cc::Event& e, const cc::Controller& ctl, std::uint64_t tick) {
  navigation_log_.push_back(entries_.back());
  if (navigation_log_.size() > kMaxNavigationEntries) navigation_log_.pop_front();
  const auto& map = ctl.map();
  if (const auto* s = e.get<cc::NavigationStarted>()) {
    navigation_.emplace();
    navigation_->goal = place_name(map, s->goal);
    navigation_->started_tick = tick;
    return;
  }
  if (!navigation_) return;
  NavigationRecord& n = *navigation_;
  if (const auto* r = e.get<cc::RoutePlanned>()) {
    n.plan.assign(r->route.links, r->route.links + r->route.count);
    n.plan_cost = r->route.cost;
    n.replans = r->replans;
  } else if (const auto* t = e.get<cc::LinkTraversed>()) {
    (t->success ? n.links_done : n.failures) += 1;
  } else if (const auto* f = e.get<cc::NavigationFinished>()) {
    n.outcome = to_string(f->outcome);
    n.arrived = f->outcome == cc::NavOutcome::kArrived;
    n.finished_tick = tick;
  }
}

void Journal::record(const cc::Event& e, const cc::Controller& ctl, std::uint64_t tick, double job_seconds,
                     std::optional<hal::Pose2> truth_in_answer_room) {
  add({tick, static_cast<double>(e.timestamp_us) * 1e-6, e.severity, to_string(e.type()),
       describe(e, ctl.map())});
  if (about_navigation(e)) record_navigation(e, ctl, tick);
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
