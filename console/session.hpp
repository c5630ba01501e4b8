// The model the console draws: a simulated world with its robot, the controller, the host's
// run loop and the database writer -- or, with no world, a database opened for inspection
// (its map loaded into a controller that never ticks, so every window reads one kind of map).
// Everything here is in host terms and knows nothing of windows; the windows read view() and
// act through the Operator interface.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "console/command_book.hpp"
#include "console/journal.hpp"
#include "console/link_history.hpp"
#include "console/operator.hpp"
#include "console/rate.hpp"
#include "console/view.hpp"
#include "controller/core/controller.hpp"
#include "hal/robot_config.hpp"
#include "hal/sim/simulator.hpp"
#include "host/map_writer.hpp"
#include "host/run_loop.hpp"

namespace magellan::console {

struct SessionOptions {
  std::string world;  // a world file or built-in name; empty: inspect the database only
  std::string db_path = "magellan.db";
  std::uint64_t seed = 1;
  bool people = true;
  std::string command_line;  // kept in the run record
};

class Session final : public Operator {
 public:
  // Loads the world and the map the database holds (creating the file when missing), or opens
  // the database read-only for inspection. Throws std::runtime_error naming the problem.
  explicit Session(const SessionOptions& options);
  ~Session() override;
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  View view() const;
  bool inspecting() const { return !sim_; }
  // One frame's ticks: as many as the rate gives for elapsed_s of wall time (one more when a
  // step was asked for), before_tick() called before each, so a script acts between ticks;
  // it returns false to end the frame's ticks there. Returns the ticks run.
  int frame(double elapsed_s, const std::function<bool()>& before_tick);
  // The frame's total time as the program measured it (for the status line).
  void frame_took(double ms) { status_.frame_ms = ms; }

  CommandState state(std::uint32_t id) const { return book_.state(id); }
  bool started(std::uint32_t id) const { return book_.started(id); }
  std::string outcome(std::uint32_t id) const { return book_.outcome(id); }
  // True while the robot sweeps, recognizes, drives or navigates.
  bool busy() const;
  std::uint64_t ticks() const { return status_.ticks; }
  const hal::sim::World* world() const { return sim_ ? &sim_->world() : nullptr; }
  // The world room the robot truly stands in (empty outside every room or without a world).
  std::string room_of_robot() const;
  void note(controller::core::Severity s, const std::string& text);

  // Operator
  std::uint32_t submit(const controller::core::Command& c) override;
  std::uint32_t drive_to(const hal::Pose2& world_pose, bool heading) override;
  std::uint32_t drive_by(double forward_m, double turn_rad) override;
  std::uint32_t stop() override;
  std::uint32_t add_viewpoint(const std::string& room, bool tell_pose) override;
  std::uint32_t teach_place(const std::string& name, const std::string& room, bool tell_pose) override;
  std::uint32_t link(const std::string& from, const std::string& to, double confidence,
                     bool both_ways) override;
  std::uint32_t recognize(bool apply) override;
  std::uint32_t navigate(const std::string& place) override;
  std::uint32_t cancel_navigation() override;
  std::uint32_t recognize_now() override;
  bool delete_place(const std::string& name) override;
  bool delete_link(const std::string& from, const std::string& to) override;
  void kidnap(const hal::Pose2& world_pose) override;
  bool set_door(const std::string& name, bool closed) override;
  bool apply_layout(const std::string& name) override;
  void set_people(bool on) override;
  void set_rate(Rate r) override { status_.rate = r; }
  void step_once() override { step_requested_ = true; }

 private:
  void open_world(const SessionOptions& o);
  void open_for_inspection(const SessionOptions& o);
  // A new controller with the stored map and, when there is a robot, the pose it had.
  void reload();
  void load_map();
  void tick();
  void on_event(const controller::core::Event& e);
  // Tells the controller the true pose in a room's frame (SetPose), with the transforms
  // from the rooms it knows when the room is new to it. False when the world lacks the room.
  bool tell_pose_in(const std::string& room);
  // Before a sweep into `room`: the pose must be in that room's frame.
  bool ready_for(const std::string& room, bool tell_pose);
  bool refuse_when(bool cond, const std::string& why);
  // The active room, or before the tick that handles it, the room of the last SetPose sent.
  std::string active_room() const;
  void measure_rates(double tick_s);

  std::string db_path_;
  hal::RobotConfig robot_;
  controller::core::ControllerOptions ctl_options_;
  std::unique_ptr<hal::sim::Simulator> sim_;
  std::unique_ptr<controller::core::Controller> ctl_;
  std::unique_ptr<host::RunLoop> loop_;
  std::unique_ptr<host::MapWriter> writer_;
  std::unique_ptr<LinkHistory> history_;
  Journal journal_;
  CommandBook book_;
  Status status_;
  Pacer pacer_;
  std::string told_room_;  // the room of the last SetPose this session submitted
  // The pose a reload handed to the new controller, for a second reload before its first tick.
  std::optional<hal::Pose2> carried_pose_;
  bool step_requested_ = false;
  bool recognizing_ = false;   // the tick in progress began with a recognition job running
  double job_seconds_ = 0.0;   // wall time of the recognition job's ticks so far
  struct {
    double wall_s = 0.0;       // wall time counted in the current second
    int ticks = 0;
    double tick_max_s = 0.0;
  } rate_window_;
};

}  // namespace magellan::console
