// The controller's public contract: what enters it (commands, through the inbox) and what
// leaves it (events, through the outbox). Hosts, the console and replay speak only these.
//
// Every message is plain, fixed-size data (names inline, no pointers, no allocation), so it
// moves through the fixed queues in a tick, can be recorded byte for byte, and means the
// same to every reader. A command is a small struct of its own wrapped with its id; each
// event is a struct of its own with a severity, wrapped with when it happened and where the
// robot believed it was. The builders in `command::` are the usual way to make commands.
//
// Order of operations in a tick: the inbox is drained first, each command handled in turn
// (a refused one answers with CommandRejected carrying its id), then the running activity
// steps; every event of the tick is in the outbox when tick() returns.
#pragma once

#include <cstdint>
#include <variant>

#include "controller/base/fixed_string.hpp"
#include "controller/base/ids.hpp"
#include "controller/localization/registration.hpp"
#include "controller/navigation/place_network.hpp"
#include "controller/recognition/recognizer.hpp"
#include "hal/geometry.hpp"

namespace magellan::controller::core {

using base::Name;
using base::PlaceId;
using base::RoomId;

// ---------------------------------------------------------------------------------------
// Commands
// ---------------------------------------------------------------------------------------

// Drive to `pose` (room frame); turn to pose.theta on arrival when use_heading.
struct GoToPose {
  hal::Pose2 pose;
  bool use_heading = false;
};
// Stop driving and drop a sweep in progress.
struct Stop {};
// The pose is now `pose`, in room `room`'s frame (an operator's word). An empty room keeps the
// active one; a room not known yet is added.
struct SetPose {
  hal::Pose2 pose;
  Name room;
};
// Make `room` active; the pose is transformed into its frame (a room change).
struct SetRoom {
  Name room;
};
// Instead of a turret sweep where the robot stands (paper 3.1), the grid takes the next
// `scans` laser scans while the robot travels: a laser fixed to the base sees a place over a
// stretch of its way. A place or recognition grid is centred on the robot at scan `centre`
// (0-based), axes along its heading; a room grid takes the scans in the room frame. The base
// may be driving (the grid is fused at the odometry pose of each scan). scans = 0: a sweep.
struct Stretch {
  std::int32_t scans = 0;
  std::int32_t centre = 0;
};
// Sweep here (or fuse a stretch) into room `room`'s grid (paper 3.1); the room is added when
// new.
struct AddRoomViewpoint {
  Name room;
  Stretch stretch;
};
// Sweep here (or fuse a stretch) into a new place grid `place` of room `room` (paper 3.1).
struct TeachPlace {
  Name place;
  Name room;
  Stretch stretch;
};
// Sweep here (or fuse a stretch) and recognize the place (paper 2.3). With use_heading_prior
// the heading is known: the recognition grid is expected turned by heading_prior_rad from the
// place grids (the paper's matcher starts there, the fast one searches only near it). With
// apply, a recognized answer becomes the pose and its room the active room.
struct Recognize {
  bool use_heading_prior = false;
  double heading_prior_rad = 0.0;
  bool apply = false;
  // The pose the robot believes it has (odometry in the active room) is a prior: an
  // ambiguous answer among look-alike places resolves to the one candidate within 3 sigma of
  // it (paper 2.3's robot always had this context).
  bool use_pose_prior = false;
  double prior_sigma_m = 0.5;
  Stretch stretch;
};
// The rigid transform taking coordinates in room `from`'s frame to room `to`'s frame, as
// measured at teaching time (both rooms known).
struct SetRoomTransform {
  Name from;
  Name to;
  hal::Pose2 from_to;
};
// A directed link of the place network from place `from` to place `to` (both taught), with
// its confidence in (0, 1]; an existing link takes the new confidence.
struct AddLink {
  Name from;
  Name to;
  double confidence = 0.5;
};

// Navigate to place `place` over the place network (paper 2.5): recognize the start place
// globally, plan, traverse link by link confirming each arrival by recognition, learn the
// links' confidences, re-plan after a failure. Answered by NavigationFinished.
struct NavigateTo {
  Name place;
};
// Stop navigating (the robot halts; NavigationFinished reports kCancelled).
struct CancelNavigation {};
// Stop, recognize globally and go on from the answer (an operator who knows the robot is lost;
// idle, the answer becomes the pose).
struct RecognizeNow {};

using CommandBody = std::variant<GoToPose, Stop, SetPose, SetRoom, AddRoomViewpoint, TeachPlace,
                                 Recognize, SetRoomTransform, AddLink, NavigateTo, CancelNavigation,
                                 RecognizeNow>;

// The kinds of command, in the order of CommandBody's alternatives.
enum class CommandType : std::uint8_t {
  kGoToPose, kStop, kSetPose, kSetRoom, kAddRoomViewpoint, kTeachPlace, kRecognize,
  kSetRoomTransform, kAddLink, kNavigateTo, kCancelNavigation, kRecognizeNow,
};
const char* to_string(CommandType t);

struct Command {
  std::uint32_t id = 0;  // echoed in every event this command causes (0: none)
  CommandBody body;

  CommandType type() const { return static_cast<CommandType>(body.index()); }
  template <typename T>
  const T* get() const { return std::get_if<T>(&body); }
};

namespace command {
Command go_to(const hal::Pose2& pose, bool use_heading = false, std::uint32_t id = 0);
Command stop(std::uint32_t id = 0);
Command set_pose(const hal::Pose2& pose, std::string_view room = {}, std::uint32_t id = 0);
Command set_room(std::string_view room, std::uint32_t id = 0);
Command add_room_viewpoint(std::string_view room, std::uint32_t id = 0);
Command teach_place(std::string_view place, std::string_view room, std::uint32_t id = 0);
// The same over a stretch of travel (Stretch): for a laser fixed to the base.
Command add_room_stretch(std::string_view room, int scans, std::uint32_t id = 0);
Command teach_place_over(std::string_view place, std::string_view room, Stretch stretch,
                         std::uint32_t id = 0);
Command recognize_over(Stretch stretch, bool apply = false, std::uint32_t id = 0);
// Recognition over 360 deg (no prior).
Command recognize(bool apply = false, std::uint32_t id = 0);
// Recognition over 360 deg with the pose the robot believes it has as a prior.
Command recognize_with_pose_prior(double sigma_m, bool apply = false, std::uint32_t id = 0);
// Recognition with the heading known (paper 2.3, footnote 3).
Command recognize_with_heading(double heading_prior_rad, bool apply = false, std::uint32_t id = 0);
Command set_room_transform(std::string_view from, std::string_view to, const hal::Pose2& from_to,
                           std::uint32_t id = 0);
Command add_link(std::string_view from, std::string_view to, double confidence, std::uint32_t id = 0);
Command navigate_to(std::string_view place, std::uint32_t id = 0);
Command cancel_navigation(std::uint32_t id = 0);
Command recognize_now(std::uint32_t id = 0);
}  // namespace command

// ---------------------------------------------------------------------------------------
// Events
// ---------------------------------------------------------------------------------------

enum class Severity : std::uint8_t {
  kInfo = 0,     // progress and results
  kWarning = 1,  // something did not work out; the controller carries on
  kError = 2,    // a command could not be carried out
};
const char* to_string(Severity s);

// Why a command was refused.
enum class RejectReason : std::uint8_t {
  kBusy,              // a sweep, a recognition or a drive is in progress
  kNotFinite,         // a pose that is not finite
  kNameMissing,       // a required name is empty
  kNameTooLong,       // a name longer than Name::kMaxLength
  kNameTaken,         // a place of that name exists
  kUnknownRoom,
  kUnknownPlace,
  kNoTransform,       // no transform between the active room and the one asked for
  kSameRoom,          // a transform from a room to itself
  kSamePlace,         // a link from a place to itself
  kBadConfidence,     // a link confidence outside (0, 1]
  kRoomCapacity,      // more rooms than the controller reserved (max_rooms)
  kPlaceCapacity,     // more places than max_places
  kLinkCapacity,      // more links than max_links
  kTransformCapacity, // more room transforms than the rooms allow
  kBadStretch,        // no scans, a centre outside them, or more held than stretch_capacity
  kNoNetwork,         // navigation needs taught places with links
};
const char* to_string(RejectReason r);

// A GoToPose finished within tolerance.
struct GoalReached {};
enum class GoalFailure : std::uint8_t { kTimedOut, kBlocked };
// A GoToPose gave up: out of time, or out of bumps.
struct GoalFailed {
  GoalFailure reason = GoalFailure::kTimedOut;
};
// A bumper was pressed; the robot backs off.
struct Bumped {};
// Who redefined the encoders.
enum class PoseSource : std::uint8_t { kOperator, kRecognition, kRoomChange };
// The encoders were redefined to `pose` (room frame) from outside localization.
struct PoseDefined {
  hal::Pose2 pose;
  PoseSource source = PoseSource::kOperator;
};
// A sweep was fused into room `room`'s grid.
struct ViewpointAdded {
  RoomId room;
};
// Place `place` has its grid and its pose in room `room`'s frame.
struct PlaceTaught {
  PlaceId place;
  RoomId room;
  hal::Pose2 pose;
  Name name;
};
// A recognition finished. `result` is the recognizer's answer; `pose` the robot's pose now
// in the answered place's room frame; `place_name` that place's name (empty for none).
struct Recognized {
  recognition::RecognitionResult result;
  hal::Pose2 pose;
  Name place_name;
};
// Room `room` is now active.
struct RoomChanged {
  RoomId room;
};
// Why a sweep was given up.
enum class SweepFailure : std::uint8_t {
  kTimedOut,       // not done in SweepOptions::max_ticks
  kTurretStalled,  // the turret, commanded to turn, did not move (SweepOptions::stall_ticks)
  kNoLaser,        // every laser set came without a usable scan (the laser silent or faulty)
  kMoved,          // the base moved during the sweep (motion::StillCheck): pushed or carried
};
const char* to_string(SweepFailure f);
// The turret did not complete a sweep.
struct SweepFailed {
  SweepFailure reason = SweepFailure::kTimedOut;
};
// A command was refused; nothing of it was carried out.
struct CommandRejected {
  CommandType command = CommandType::kStop;
  RejectReason reason = RejectReason::kBusy;
};
// Continuous localization redefined the encoders: `before` and `after` are the pose by
// odometry and the corrected pose, `correction_m` the translation at the robot.
struct PoseCorrected {
  hal::Pose2 before;
  hal::Pose2 after;
  double correction_m = 0.0;
  localization::RegistrationResult registration;
};
// A mature short-term grid gave no correction (registration.status says why).
struct RegistrationRejected {
  localization::RegistrationResult registration;
};
// Place `place`'s comparisons with every other place are complete (map::Place::similar):
// its most alike places and how alike.
struct PlaceSimilarityUpdated {
  PlaceId place;
};
// The map gained (or changed) the transform between two rooms.
struct RoomTransformSet {
  RoomId from;
  RoomId to;
};
// The map gained (or changed) a link.
struct LinkAdded {
  base::LinkId link;
  PlaceId from;
  PlaceId to;
  double confidence = 0.0;
};

// ---- Navigation (paper 2.5): the executive's steps, in order.

// What the executive is doing.
enum class NavPhase : std::uint8_t {
  kIdle,
  kRecognizingStart,  // sweep and global recognition where the robot stands
  kShortMove,         // a short move to tell look-alike places apart
  kTraversing,        // driving a link with the reactive behaviours
  kConfirming,        // halted at odometric arrival: recognizing the place
  kReturning,         // after a failed link: back to the nearer of its places
  kRelocalizing,      // recognizing again after a failure or when lost
  kApproaching,       // recognized at the goal away from a link's arrival: to its centre, to
                      // confirm there
};
const char* to_string(NavPhase p);

// Navigation to `goal` began.
struct NavigationStarted {
  PlaceId goal;
};
// The executive's phase changed.
struct PhaseChanged {
  NavPhase phase = NavPhase::kIdle;
};
// Where the executive knows the robot to be: recognized at `place` (global: without a pose
// prior; resolved: an ambiguity settled by a short move).
struct Localized {
  PlaceId place;
  bool global = true;
  bool resolved = false;
  // A hypothesis among look-alike places (the best candidate), to be settled by recognizing
  // the first arrival globally (see NavState::hypothesis); nothing is learned until then.
  bool hypothesis = false;
  // Not recognized: the nearest place to a pose that continuous localization registered
  // moments ago, which a re-localization's sweep away from any place contradicted
  // (ExecutiveOptions::trust_travel_m).
  bool by_odometry = false;
  // The start place of the navigation this settles, when the start was not recognized at once:
  // after a short move, or a hypothesis' arrival consistent with one start candidate (invalid:
  // none settled here).
  PlaceId start;
};
// A route from `from` to the goal: route.links in order, with its cost.
struct RoutePlanned {
  PlaceId from;
  PlaceId goal;
  navigation::Route route;
  int replans = 0;  // re-plans so far in this navigation
};
// Traversal of `link` began; time_limit_s is its time-out (from its length).
struct LinkStarted {
  base::LinkId link;
  double confidence = 0.0;
  double time_limit_s = 0.0;
};
// Why a traversal failed.
enum class LinkFailure : std::uint8_t {
  kTimedOut,      // the link's time limit passed
  kNoProgress,    // no progress towards the place for a while (blocked)
  kWrongPlace,    // arrival recognition found another place
  kNotConfirmed,  // arrival recognition found no place
  kLost,          // localization kept rejecting registrations on the way
};
const char* to_string(LinkFailure f);
// The arrival at `link`'s place was confirmed by recognition (or the traversal failed).
struct LinkTraversed {
  base::LinkId link;
  bool success = true;
  LinkFailure failure = LinkFailure::kTimedOut;
  double distance_m = 0.0;  // odometry distance driven on it
  double seconds = 0.0;
};
// The network learned: `link`'s confidence moved from before to after.
struct LinkConfidenceChanged {
  base::LinkId link;
  PlaceId from;
  PlaceId to;
  double before = 0.0;
  double after = 0.0;
  navigation::ChangeReason reason = navigation::ChangeReason::kSuccess;
};
enum class LostReason : std::uint8_t {
  kRegistrations,   // localization rejected registrations lost_rejections times in a row
  kDisagreement,    // an arrival's recognition disagreed with the expected place
  kOperator,        // RecognizeNow
};
const char* to_string(LostReason r);
// The executive believes the robot lost: it stops and recognizes globally.
struct LostDetected {
  LostReason reason = LostReason::kRegistrations;
};
enum class NavOutcome : std::uint8_t {
  kArrived, kCancelled, kNoRoute, kAmbiguous, kNotRecognized, kGaveUp,
};
const char* to_string(NavOutcome o);
struct NavigationFinished {
  PlaceId goal;
  NavOutcome outcome = NavOutcome::kArrived;
  int links = 0;      // links traversed with success
  int failures = 0;   // traversals that failed
  int replans = 0;
};

// Failsafes on the input (controller/core/frame_guard.hpp, sensor_health.hpp; docs/faults.md).
// Why a whole frame was not used: its timestamp did not advance past the last frame used, it
// lags the controller's tick clock by more than FrameGuardOptions::max_lag_s, or its encoders
// are not finite numbers.
enum class FrameFault : std::uint8_t { kNotAdvancing, kLate, kNotFinite };
const char* to_string(FrameFault f);
// The first frame of a run of frames not used (one event per run, or when the reason changes).
struct FrameRejected {
  FrameFault reason = FrameFault::kNotAdvancing;
};
// A frame was used without some of its readings: not finite numbers, negative, or beyond twice
// the sensor's max range (a scan with one such ray is dropped whole).
struct ReadingsDropped {
  std::uint8_t sonar = 0;
  std::uint8_t ir = 0;
  bool laser_scan = false;
};
// The frame used came later than the ticks say it should: frames were lost on the way and the
// robot ran on its last command for gap_us.
struct FramesMissed {
  std::uint64_t gap_us = 0;
};
// No usable frame for more than FrameGuardOptions::stale_after_s: the controller commands zero
// velocity until one comes (age_us: since the last frame used).
struct InputStale {
  std::uint64_t age_us = 0;
};
// Usable frames again after InputStale; stale_us: how long there were none.
struct InputRestored {
  std::uint64_t stale_us = 0;
};
enum class SensorKind : std::uint8_t { kSonar, kIr, kLaser, kBumper, kTurret };
const char* to_string(SensorKind k);
// Why a sensor was judged faulty.
enum class SensorFault : std::uint8_t {
  kStuck,   // the same reading while the sensor turned (a bumper: pressed while driving; the
            // turret: not turning while commanded to)
  kBlank,   // no return while turned all round, when the other sensors saw surfaces
  kSilent,  // the laser delivered no scan for SensorHealthOptions::silent_ticks
};
const char* to_string(SensorFault f);
// Sensors `first` .. `first + count - 1` of a kind (laser: rays; bumper: segments) were judged
// faulty in this tick and are excluded from every grid (a bumper from motion) until they read
// sensibly again.
struct SensorExcluded {
  SensorKind kind = SensorKind::kSonar;
  SensorFault fault = SensorFault::kStuck;
  std::uint16_t first = 0;
  std::uint16_t count = 0;
};
// Sensors of a kind read sensibly again and are used again (first and count as above).
struct SensorRestored {
  SensorKind kind = SensorKind::kSonar;
  std::uint16_t first = 0;
  std::uint16_t count = 0;
};

using EventBody = std::variant<GoalReached, GoalFailed, Bumped, PoseDefined, ViewpointAdded,
                               PlaceTaught, Recognized, RoomChanged, SweepFailed, CommandRejected,
                               PoseCorrected, RegistrationRejected, RoomTransformSet, LinkAdded,
                               PlaceSimilarityUpdated, NavigationStarted, PhaseChanged, Localized,
                               RoutePlanned, LinkStarted, LinkTraversed, LinkConfidenceChanged,
                               LostDetected, NavigationFinished, FrameRejected, ReadingsDropped,
                               FramesMissed, InputStale, InputRestored, SensorExcluded,
                               SensorRestored>;

// The kinds of event, in the order of EventBody's alternatives.
enum class EventType : std::uint8_t {
  kGoalReached, kGoalFailed, kBumped, kPoseDefined, kViewpointAdded, kPlaceTaught, kRecognized,
  kRoomChanged, kSweepFailed, kCommandRejected, kPoseCorrected, kRegistrationRejected,
  kRoomTransformSet, kLinkAdded, kPlaceSimilarityUpdated, kNavigationStarted, kPhaseChanged,
  kLocalized, kRoutePlanned, kLinkStarted, kLinkTraversed, kLinkConfidenceChanged, kLostDetected,
  kNavigationFinished, kFrameRejected, kReadingsDropped, kFramesMissed, kInputStale,
  kInputRestored, kSensorExcluded, kSensorRestored,
};
const char* to_string(EventType t);

struct Event {
  std::uint64_t timestamp_us = 0;  // the sensor frame's time of the tick that emitted it
  std::uint32_t command_id = 0;    // the command it answers (0: none)
  Severity severity = Severity::kInfo;
  RoomId room;                     // the active room when it was emitted
  hal::Pose2 pose;                 // the pose estimate then (that room's frame)
  EventBody body;

  EventType type() const { return static_cast<EventType>(body.index()); }
  template <typename T>
  const T* get() const { return std::get_if<T>(&body); }
};

}  // namespace magellan::controller::core
