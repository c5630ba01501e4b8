#include "controller/core/messages.hpp"

namespace magellan::controller::core {

static_assert(std::variant_size_v<CommandBody> == static_cast<std::size_t>(CommandType::kRecognizeNow) + 1,
              "CommandType lists CommandBody's alternatives in order");
static_assert(std::variant_size_v<EventBody> == static_cast<std::size_t>(EventType::kSensorRestored) + 1,
              "EventType lists EventBody's alternatives in order");
static_assert(std::is_trivially_copyable_v<Command>, "commands are plain data");
static_assert(std::is_trivially_copyable_v<Event>, "events are plain data");

const char* to_string(CommandType t) {
  switch (t) {
    case CommandType::kGoToPose: return "go to pose";
    case CommandType::kStop: return "stop";
    case CommandType::kSetPose: return "set pose";
    case CommandType::kSetRoom: return "set room";
    case CommandType::kAddRoomViewpoint: return "add room viewpoint";
    case CommandType::kTeachPlace: return "teach place";
    case CommandType::kRecognize: return "recognize";
    case CommandType::kSetRoomTransform: return "set room transform";
    case CommandType::kAddLink: return "add link";
    case CommandType::kNavigateTo: return "navigate to";
    case CommandType::kCancelNavigation: return "cancel navigation";
    case CommandType::kRecognizeNow: return "recognize now";
  }
  return "?";
}

const char* to_string(Severity s) {
  switch (s) {
    case Severity::kInfo: return "info";
    case Severity::kWarning: return "warning";
    case Severity::kError: return "error";
  }
  return "?";
}

const char* to_string(RejectReason r) {
  switch (r) {
    case RejectReason::kBusy: return "busy with a sweep, a recognition or a drive";
    case RejectReason::kNotFinite: return "pose is not finite";
    case RejectReason::kNameMissing: return "name missing";
    case RejectReason::kNameTooLong: return "name too long";
    case RejectReason::kNameTaken: return "a place of that name exists";
    case RejectReason::kUnknownRoom: return "unknown room";
    case RejectReason::kUnknownPlace: return "unknown place";
    case RejectReason::kNoTransform: return "no transform between the rooms";
    case RejectReason::kSameRoom: return "a room transform needs two different rooms";
    case RejectReason::kSamePlace: return "a link needs two different places";
    case RejectReason::kBadConfidence: return "link confidence must be in (0, 1]";
    case RejectReason::kRoomCapacity: return "room capacity (max_rooms) reached";
    case RejectReason::kPlaceCapacity: return "place capacity (max_places) reached";
    case RejectReason::kLinkCapacity: return "link capacity (max_links) reached";
    case RejectReason::kTransformCapacity: return "room transform capacity reached";
    case RejectReason::kBadStretch: return "stretch without scans, centre outside it, or beyond stretch_capacity";
    case RejectReason::kNoNetwork: return "no taught places with links to navigate over";
  }
  return "?";
}

const char* to_string(EventType t) {
  switch (t) {
    case EventType::kGoalReached: return "goal reached";
    case EventType::kGoalFailed: return "goal failed";
    case EventType::kBumped: return "bumped";
    case EventType::kPoseDefined: return "pose defined";
    case EventType::kViewpointAdded: return "viewpoint added";
    case EventType::kPlaceTaught: return "place taught";
    case EventType::kRecognized: return "recognized";
    case EventType::kRoomChanged: return "room changed";
    case EventType::kSweepFailed: return "sweep failed";
    case EventType::kCommandRejected: return "command rejected";
    case EventType::kPoseCorrected: return "pose corrected";
    case EventType::kRegistrationRejected: return "registration rejected";
    case EventType::kRoomTransformSet: return "room transform set";
    case EventType::kLinkAdded: return "link added";
    case EventType::kPlaceSimilarityUpdated: return "place similarity updated";
    case EventType::kNavigationStarted: return "navigation started";
    case EventType::kPhaseChanged: return "phase changed";
    case EventType::kLocalized: return "localized";
    case EventType::kRoutePlanned: return "route planned";
    case EventType::kLinkStarted: return "link started";
    case EventType::kLinkTraversed: return "link traversed";
    case EventType::kLinkConfidenceChanged: return "link confidence changed";
    case EventType::kLostDetected: return "lost detected";
    case EventType::kNavigationFinished: return "navigation finished";
    case EventType::kFrameRejected: return "frame rejected";
    case EventType::kReadingsDropped: return "readings dropped";
    case EventType::kFramesMissed: return "frames missed";
    case EventType::kInputStale: return "input stale";
    case EventType::kInputRestored: return "input restored";
    case EventType::kSensorExcluded: return "sensor excluded";
    case EventType::kSensorRestored: return "sensor restored";
  }
  return "?";
}

const char* to_string(NavPhase p) {
  switch (p) {
    case NavPhase::kIdle: return "idle";
    case NavPhase::kRecognizingStart: return "recognizing start";
    case NavPhase::kShortMove: return "short move";
    case NavPhase::kApproaching: return "approaching";
    case NavPhase::kTraversing: return "traversing";
    case NavPhase::kConfirming: return "confirming";
    case NavPhase::kReturning: return "returning";
    case NavPhase::kRelocalizing: return "relocalizing";
  }
  return "?";
}

const char* to_string(LinkFailure f) {
  switch (f) {
    case LinkFailure::kTimedOut: return "timed out";
    case LinkFailure::kNoProgress: return "no progress";
    case LinkFailure::kWrongPlace: return "wrong place";
    case LinkFailure::kNotConfirmed: return "not confirmed";
    case LinkFailure::kLost: return "lost";
  }
  return "?";
}

const char* to_string(LostReason r) {
  switch (r) {
    case LostReason::kRegistrations: return "registrations rejected";
    case LostReason::kDisagreement: return "arrival disagreed";
    case LostReason::kOperator: return "operator";
  }
  return "?";
}

const char* to_string(NavOutcome o) {
  switch (o) {
    case NavOutcome::kArrived: return "arrived";
    case NavOutcome::kCancelled: return "cancelled";
    case NavOutcome::kNoRoute: return "no route";
    case NavOutcome::kAmbiguous: return "ambiguous";
    case NavOutcome::kNotRecognized: return "not recognized";
    case NavOutcome::kGaveUp: return "gave up";
  }
  return "?";
}

const char* to_string(SweepFailure f) {
  switch (f) {
    case SweepFailure::kTimedOut: return "timed out";
    case SweepFailure::kTurretStalled: return "turret stalled";
    case SweepFailure::kNoLaser: return "no laser scan";
    case SweepFailure::kMoved: return "base moved";
  }
  return "?";
}

const char* to_string(FrameFault f) {
  switch (f) {
    case FrameFault::kNotAdvancing: return "timestamp not advancing";
    case FrameFault::kLate: return "late";
    case FrameFault::kNotFinite: return "encoders not finite";
  }
  return "?";
}

const char* to_string(SensorKind k) {
  switch (k) {
    case SensorKind::kSonar: return "sonar";
    case SensorKind::kIr: return "ir";
    case SensorKind::kLaser: return "laser";
    case SensorKind::kBumper: return "bumper";
    case SensorKind::kTurret: return "turret";
  }
  return "?";
}

const char* to_string(SensorFault f) {
  switch (f) {
    case SensorFault::kStuck: return "stuck";
    case SensorFault::kBlank: return "blank";
    case SensorFault::kSilent: return "silent";
  }
  return "?";
}

namespace command {

Command go_to(const hal::Pose2& pose, bool use_heading, std::uint32_t id) {
  return {id, GoToPose{pose, use_heading}};
}
Command stop(std::uint32_t id) { return {id, Stop{}}; }
Command set_pose(const hal::Pose2& pose, std::string_view room, std::uint32_t id) {
  return {id, SetPose{pose, Name(room)}};
}
Command set_room(std::string_view room, std::uint32_t id) { return {id, SetRoom{Name(room)}}; }
Command add_room_viewpoint(std::string_view room, std::uint32_t id) {
  return {id, AddRoomViewpoint{Name(room), Stretch{}}};
}
Command teach_place(std::string_view place, std::string_view room, std::uint32_t id) {
  return {id, TeachPlace{Name(place), Name(room), Stretch{}}};
}
Command add_room_stretch(std::string_view room, int scans, std::uint32_t id) {
  return {id, AddRoomViewpoint{Name(room), Stretch{scans, 0}}};
}
Command teach_place_over(std::string_view place, std::string_view room, Stretch stretch,
                         std::uint32_t id) {
  return {id, TeachPlace{Name(place), Name(room), stretch}};
}
Command recognize_over(Stretch stretch, bool apply, std::uint32_t id) {
  return {id, Recognize{false, 0.0, apply, false, 0.5, stretch}};
}
Command recognize(bool apply, std::uint32_t id) {
  return {id, Recognize{false, 0.0, apply, false, 0.5, Stretch{}}};
}
Command recognize_with_pose_prior(double sigma_m, bool apply, std::uint32_t id) {
  return {id, Recognize{false, 0.0, apply, true, sigma_m, Stretch{}}};
}
Command recognize_with_heading(double heading_prior_rad, bool apply, std::uint32_t id) {
  return {id, Recognize{true, heading_prior_rad, apply, false, 0.5, Stretch{}}};
}
Command set_room_transform(std::string_view from, std::string_view to, const hal::Pose2& from_to,
                           std::uint32_t id) {
  return {id, SetRoomTransform{Name(from), Name(to), from_to}};
}
Command add_link(std::string_view from, std::string_view to, double confidence, std::uint32_t id) {
  return {id, AddLink{Name(from), Name(to), confidence}};
}

Command navigate_to(std::string_view place, std::uint32_t id) { return {id, NavigateTo{Name(place)}}; }
Command cancel_navigation(std::uint32_t id) { return {id, CancelNavigation{}}; }
Command recognize_now(std::uint32_t id) { return {id, RecognizeNow{}}; }

}  // namespace command

}  // namespace magellan::controller::core
