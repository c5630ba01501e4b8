// The MAGELLAN controller: a deterministic, fixed-memory state machine advanced by tick() once
// per control period. Commands enter through a fixed-capacity inbox, events leave through a
// fixed-capacity outbox (controller/core/messages.hpp is the contract); the host drains the
// outbox after each tick.
//
// Life cycle: construct (validates the options and reserves every byte the controller will
// use), optionally load a stored map (load(), before the first tick), then tick. After the
// first tick the map changes only through commands.
//
// What it does so far: odometry, go-to-pose, sweeps (paper 3.1) and, for a laser fixed to the
// base, stretches of travel instead; teaching room viewpoints, places, room transforms and
// links, place recognition as a job sliced across ticks (paper 2.3), and continuous
// localization with short-term grids while the robot is idle or driving (paper 2.4).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>

#include "controller/base/fixed_queue.hpp"
#include "controller/core/frame_guard.hpp"
#include "controller/core/messages.hpp"
#include "controller/core/options.hpp"
#include "controller/core/sensor_health.hpp"
#include "controller/grid/sensor_fuser.hpp"
#include "controller/grid/sonar_gate.hpp"
#include "controller/grid/stretch_fuser.hpp"
#include "controller/localization/localizer.hpp"
#include "controller/map/world_map.hpp"
#include "controller/motion/goto_pose.hpp"
#include "controller/motion/odometry.hpp"
#include "controller/motion/sweep.hpp"
#include "controller/navigation/place_network.hpp"
#include "controller/navigation/reactive_driver.hpp"
#include "controller/recognition/recognizer.hpp"
#include "controller/recognition/similarity_job.hpp"
#include "hal/frames.hpp"
#include "hal/robot_config.hpp"

namespace magellan::controller::core {

enum class Activity : std::uint8_t {
  kIdle,         // waiting for a command (or driving: see Snapshot::motion)
  kSweeping,     // turret sweep in progress
  kRecognizing,  // recognition job in progress
  kStretch,      // fusing the scans of a stretch of travel (the base may be driving)
};

enum class SweepPurpose : std::uint8_t { kRoomViewpoint, kPlace, kRecognition };

// Read-only view of the controller's state for hosts, reports and the console.
struct Snapshot {
  std::uint64_t ticks = 0;
  std::uint64_t timestamp_us = 0;
  motion::OdometryState odometry;
  RoomId active_room;                // room whose frame the pose is in (invalid: none yet)
  Activity activity = Activity::kIdle;
  motion::MotionMode motion = motion::MotionMode::kIdle;
  hal::Pose2 goal;
  int sweep_sets_taken = 0;          // progress of the current sweep (scans of a stretch)
  int sweep_sets_total = 0;          // ... out of this many
  int sweep_ticks = 0;               // ticks the last (or current) sweep took
  int sweep_sonar_readings = 0;      // sonar readings the last sweep held for the laser gate
  int sweep_sonar_dropped = 0;       // ... of which the laser contradicted
  double sweep_still_agreement = 1.0;  // lowest share of beams agreeing with the first set's
                                       // at the bearings the turret came back to (StillCheck)
  std::int64_t job_work = 0;         // work units the current/last job has spent
  int job_ticks = 0;                 // ticks the current/last job has taken
  recognition::RecognitionResult last_recognition;
  std::uint64_t commands_rejected = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t bumps = 0;
  // Continuous localization (paper 2.4).
  std::uint64_t registrations_accepted = 0;
  std::uint64_t registrations_rejected = 0;
  int short_term_grids_live = 0;
  double translation_scale = 1.0;  // the encoders' translation scale learned so far
  // Look-alike places: comparisons of place grids still to make (recognition asks for a
  // larger lead between alike places once they are made).
  bool similarity_pending = false;
  // Navigation (paper 2.5).
  NavPhase nav_phase = NavPhase::kIdle;
  PlaceId nav_goal;
  PlaceId nav_current;             // where the robot was last recognized
  base::LinkId nav_link;           // the link being traversed
  navigation::DriveReport drive;   // the reactive driver's last decision
  // Failsafes on the input (docs/faults.md).
  std::uint64_t frames_rejected = 0;      // frames not used (FrameRejected)
  std::uint64_t frames_with_dropped_readings = 0;
  std::uint64_t frames_missed = 0;        // used frames that came after a gap (FramesMissed)
  bool input_stale = false;               // no usable frame for guard.stale_after_s: stopped
  std::uint16_t sonar_excluded = 0;       // bit i: sonar i judged faulty and left out
  std::uint16_t ir_excluded = 0;
  int laser_rays_excluded = 0;
  bool laser_silent = false;
  std::uint32_t bumpers_excluded = 0;     // bumper segments judged stuck, left out of motion
  bool turret_stalled = false;            // commanded to turn, it does not
};

class Controller {
 public:
  // Validates the options (std::invalid_argument) and reserves all memory.
  Controller(const hal::RobotConfig& robot, const ControllerOptions& options);
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // The load step: `fill` writes a stored map into the empty map (storage::load_map does).
  // Only before the first tick (std::logic_error after it); place grids are prepared for
  // matching when fill returns.
  void load(const std::function<void(map::WorldMap&)>& fill);

  // Queues a command for the next tick; false when the inbox is full.
  bool submit(const Command& command);
  // Takes the oldest event; false when there is none.
  bool poll(Event& out);

  // One control period. Never throws, never allocates.
  hal::CommandFrame tick(const hal::SensorFrame& frame);

  const Snapshot& snapshot() const { return snap_; }
  const ControllerOptions& options() const { return opt_; }
  const hal::RobotConfig& robot() const { return robot_; }
  // The taught map, read-only: it changes through commands (and load()) only.
  const map::WorldMap& map() const { return map_; }
  // The grid the last place or recognition sweep built (valid after its event).
  const grid::EvidenceGrid& recognition_grid() const { return scratch_grid_; }
  const recognition::Recognizer& recognizer() const { return recognizer_; }
  const localization::Localizer& localizer() const { return localizer_; }
  // The commands the next tick will take, oldest first (a replay recorder logs them).
  const base::FixedQueue<Command>& inbox() const { return inbox_; }
  // Hash of everything that determines future behaviour: pose and odometry, the executive
  // (activity, sweep, job progress, pending results), the map, the localizer and the queues.
  std::uint64_t state_hash() const;

 private:
  // One handler per command (messages.hpp); each either acts or rejects.
  void on(const Command& c, const GoToPose& m, hal::CommandFrame& out);
  void on(const Command& c, const Stop& m, hal::CommandFrame& out);
  void on(const Command& c, const SetPose& m, hal::CommandFrame& out);
  void on(const Command& c, const SetRoom& m, hal::CommandFrame& out);
  void on(const Command& c, const AddRoomViewpoint& m, hal::CommandFrame& out);
  void on(const Command& c, const TeachPlace& m, hal::CommandFrame& out);
  void on(const Command& c, const Recognize& m, hal::CommandFrame& out);
  void on(const Command& c, const SetRoomTransform& m, hal::CommandFrame& out);
  void on(const Command& c, const AddLink& m, hal::CommandFrame& out);
  void on(const Command& c, const NavigateTo& m, hal::CommandFrame& out);
  void on(const Command& c, const CancelNavigation& m, hal::CommandFrame& out);
  void on(const Command& c, const RecognizeNow& m, hal::CommandFrame& out);

  // The navigation executive (controller_navigation.cpp).
  bool navigating() const { return nav_.phase != NavPhase::kIdle; }
  void step_navigation(const hal::SensorFrame& frame, hal::CommandFrame& out, motion::Velocities* v);
  void nav_phase(NavPhase p);
  void nav_recognize(bool with_prior);
  void nav_recognition_done(hal::CommandFrame& out);
  // Where a recognition answer (the robot at the sweep's start, in its room) puts the robot
  // now: the base has not moved since the sweep began.
  hal::Pose2 answer_now(const hal::Pose2& answer_in_room) const {
    return answer_in_room * (sweep_frame_.inverse() * odometry_.state().pose);
  }
  // Whether an answer sought with the pose prior puts the robot where odometry does.
  bool nav_agrees_with_odometry(const recognition::RecognitionResult& r) const;
  // Whether continuous localization registered the pose moments ago (trust_travel_m), and
  // going on from the nearest place by it.
  bool nav_pose_trusted() const;
  void nav_by_odometry();
  void nav_start_result(const recognition::RecognitionResult& r, hal::CommandFrame& out);
  void nav_confirm_result(const recognition::RecognitionResult& r, hal::CommandFrame& out);
  void nav_relocalize_result(const recognition::RecognitionResult& r, hal::CommandFrame& out);
  using Candidates = std::array<recognition::Candidate, recognition::kMaxCandidates>;
  using Origins = std::array<PlaceId, recognition::kMaxCandidates>;
  // The candidates of r consistent with one of the kept ones (NavState::candidates) moved by
  // `motion`, the robot's travel since in its own frame: within reach_m and 0.3 rad of where it
  // predicts the robot, compared in the kept one's room (other rooms through the rooms'
  // transforms when across_rooms, else not at all). Their count; with `origins`, each one's
  // start place (NavState::origins of the kept ones it agrees with; invalid when they differ).
  int nav_consistent(const recognition::Candidate* candidates, int count, const hal::Pose2& motion, double reach_m,
                     bool across_rooms, Candidates& out, Origins* origins = nullptr) const;
  bool nav_resolve(const recognition::RecognitionResult& r, recognition::Candidate* found) const;
  // The arrival candidates consistent with a start candidate moved by the travel since.
  int nav_resolve_hypothesis(const recognition::Candidate* candidates, int count, Candidates& consistent,
                             Origins* origins = nullptr) const;
  // The start place a recognized arrival settles: that of the one start candidate (or several
  // of one start place) its pose is consistent with; invalid otherwise.
  PlaceId nav_settled_start(const recognition::RecognitionResult& r) const;
  void nav_keep_candidates(const recognition::Candidate* candidates, int count, const Origins* origins = nullptr);
  void nav_hypothesis_from(const recognition::Candidate* candidates, int count, int best, const Origins* origins = nullptr);
  // The answer as where the robot is (Localized, with the start place it settles if any).
  void nav_adopt(PlaceId place, RoomId room, const hal::Pose2& pose_in_room, hal::CommandFrame& out, bool global,
                 bool resolved, PlaceId settles_start = PlaceId{});
  void nav_plan();
  void nav_start_link();
  // Recognized at the goal: drive to its centre and confirm there (NavPhase::kApproaching).
  void nav_approach();
  void nav_start_leg(NavPhase phase, hal::Vec2 to, double limit_s);
  // A leg's time limit: the link limit's base plus per metre from here to `to`.
  double nav_leg_limit_s(hal::Vec2 to) const;
  void nav_drive(const hal::SensorFrame& frame, hal::CommandFrame& out, motion::Velocities* v);
  void nav_leg_done(bool arrived, LinkFailure why, hal::CommandFrame& out);
  void nav_switch_room(hal::CommandFrame& out);
  void nav_link_failed(LinkFailure why, bool penalize);
  void nav_short_move(NavPhase after);
  void nav_lost(LostReason why);
  void nav_learn(int count);
  void nav_finish(NavOutcome outcome);
  std::optional<hal::Vec2> place_in_active(PlaceId p) const;
  bool sweeping_or_driving() const;
  bool busy_for(const Stretch& s) const;  // whether a sweep or stretch cannot start now

  void start_sweep(SweepPurpose purpose, RoomId target, const Command& c);
  void step_sweep(const hal::SensorFrame& frame, motion::Velocities* v);
  // Whether the sweep's laser sets fused no ray at all (a robot with a laser).
  bool no_laser_in_sweep() const;
  // A stretch instead of a sweep (Stretch); rejects it when the stretch fuser refuses it.
  void start_stretch(SweepPurpose purpose, RoomId target, const Command& c, const Stretch& s);
  void step_stretch(const hal::SensorFrame& frame);
  // The robot in the frame of the grid the current sweep fuses into.
  grid::TurretPose sweep_pose(const motion::OdometryState& o) const;
  void finish_sweep();
  void fail_sweep(SweepFailure why);  // the sweep ends without a grid; SweepFailed says why
  void step_recognition(const hal::SensorFrame& frame, hal::CommandFrame& out);
  void step_motion(const hal::SensorFrame& frame, motion::Velocities* v);
  // Compares place grids (look-alike places) with the work this tick has left.
  void step_similarity();
  // Redefines the encoders to `pose` (its heading on the encoders' resolution) and returns
  // the pose defined. A definition from outside localization (source given) resets the
  // short-term grids and is reported; a correction (no source) is not.
  hal::Pose2 define_pose(const hal::Pose2& pose, hal::CommandFrame& out);
  void report_definition(const hal::Pose2& pose, std::uint32_t id, PoseSource source);
  void step_localization(const hal::SensorFrame& frame, hal::CommandFrame& out);
  void learn_translation_scale(const hal::Pose2& before, const hal::Pose2& after);
  // A tick whose frame is not used (FrameGuard): commands are taken, the velocities of the last
  // tick held until the input is stale, then zero.
  hal::CommandFrame hold(FrameVerdict verdict, hal::CommandFrame& out);
  // The events of a frame that is used after the guard's and the sensor health's checks.
  void report_input();
  static void health_event(void* self, Severity severity, const EventBody& body);
  void reject(const Command& c, RejectReason why);
  void reject(const Command& c, map::Refusal why);
  void emit(std::uint32_t command_id, Severity severity, const EventBody& body);

  hal::RobotConfig robot_;
  ControllerOptions opt_;
  base::FixedQueue<Command> inbox_;
  base::FixedQueue<Event> outbox_;
  motion::Odometry odometry_;
  motion::GoToPose motion_;
  motion::Sweep sweep_;
  motion::StillCheck still_;    // whether the base stays put through a sweep
  grid::SensorFuser fuser_;
  grid::SonarGate sonar_gate_;  // a sweep's sonar readings, held until its laser sets are in
  grid::StretchFuser stretch_;  // a stretch's scans, held until its centre is in
  map::WorldMap map_;
  grid::EvidenceGrid scratch_grid_;  // place being taught, or the recognition grid
  recognition::Recognizer recognizer_;
  recognition::SimilarityJob similarity_;
  localization::Localizer localizer_;
  struct {
    double distance = 0.0;  // odometry distance at the last accepted correction
    hal::Vec2 position;     // and the corrected position then
  } last_correction_;

  std::uint32_t goal_command_id_ = 0;
  SweepPurpose sweep_purpose_ = SweepPurpose::kRecognition;
  Command sweep_command_;           // the command the sweep serves
  RoomId sweep_target_;             // room for viewpoints
  hal::Pose2 sweep_frame_;          // grid frame of a place / recognition sweep (odometry)
  int sweep_laser_rays_ = 0;        // laser rays the current sweep fused
  bool pending_apply_ = false;      // a recognition result to adopt as the pose
  hal::Pose2 applied_pose_;
  bool recognition_finished_ = false;  // a recognition ended since the executive last looked
  navigation::PlaceNetwork network_;
  navigation::ReactiveDriver driver_;
  NavState nav_;
  std::array<navigation::LinkChange, 16> changes_{};
  FrameGuard guard_;
  SensorHealth health_;
  hal::SensorFrame frame_;           // the frame in use, without the readings the guard dropped
  motion::Velocities held_;          // the last tick's velocities, held while frames are not used
  FrameVerdict last_verdict_ = FrameVerdict::kUse;
  std::uint64_t stale_age_us_ = 0;   // age of the input in the last tick that did not use a frame
  Snapshot snap_;
};

}  // namespace magellan::controller::core
