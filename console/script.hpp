// Scripted operator actions (docs/console.md): one action per line, run in order; an action
// on the robot waits for the controller's answer before the next line runs. The runner acts
// between ticks (the session calls it before each), so a script's outcome depends on the
// seed and the script, not on how fast frames come.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "console/rate.hpp"
#include "console/windows/window_list.hpp"
#include "hal/geometry.hpp"

namespace magellan::console {

class Session;

namespace script {
struct Show { std::optional<WindowId> window; bool open = true; };  // no window: all of them
struct SetRate { Rate rate = Rate::kMax; };
struct Wait { std::uint64_t ticks = 0; };
struct Drive { hal::Pose2 pose; bool heading = false; };  // world frame
struct Teach { std::string name, room; };
struct Viewpoint { std::string room; };
struct Link { std::string from, to; double confidence = 0.5; bool both_ways = false; };
struct DeletePlace { std::string name; };
struct DeleteLink { std::string from, to; };
struct Recognize { bool apply = false; };
struct Kidnap { hal::Pose2 pose; };
struct Door { std::string name; bool closed = false; };
struct Layout { std::string name; };  // empty: as built
struct People { bool on = true; };
struct Select { std::string place; };
// Navigation: to PLACE, waiting for the arrival (or, with nowait, only until the executive took
// the command up); waiting for the last navigation to arrive; cancelling it.
struct Navigate { std::string place; bool wait = true; };
struct WaitArrival {};
struct Cancel {};
struct Quit {};
using Action = std::variant<Show, SetRate, Wait, Drive, Teach, Viewpoint, Link, DeletePlace, DeleteLink,
                            Recognize, Kidnap, Door, Layout, People, Select, Navigate, WaitArrival, Cancel, Quit>;
}  // namespace script

struct ScriptLine {
  int line = 0;      // 1-based, in the file
  std::string text;  // as written, for messages
  script::Action action;
};

struct Script {
  std::string source;  // file name, for messages
  std::vector<ScriptLine> lines;
};

// A script that does not parse: "FILE:LINE: what is wrong".
struct ScriptError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Script parse_script(const std::string& text, const std::string& source);
Script load_script(const std::string& path);

class ScriptRunner {
 public:
  // What a script does to the windows (the runner knows nothing of ImGui).
  struct Ui {
    std::function<void(std::optional<WindowId>, bool)> show;
    std::function<void(const std::string&)> select_place;
    std::function<void()> quit;
  };
  // A line that waits for the robot gives up after this many ticks (a sweep takes 469).
  static constexpr std::uint64_t kMaxWaitTicks = 20000;

  ScriptRunner(Script script, Ui ui);

  // Runs lines until one has to wait (or the script ends or fails). Call before every tick
  // and once per frame.
  void pump(Session& s);
  bool done() const { return next_ >= script_.lines.size() && !waiting_; }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  bool empty() const { return script_.lines.empty(); }

 private:
  // Starts a line's action; true when it has to wait.
  bool start(const ScriptLine& l, Session& s);
  // A waiting line: true once it is over (error_ set when it failed).
  bool finished(Session& s);
  void fail(const std::string& why);

  Script script_;
  Ui ui_;
  std::size_t next_ = 0;
  bool waiting_ = false;
  std::uint32_t wait_id_ = 0;          // the command the line waits for (0: ticks only)
  bool wait_started_only_ = false;     // ... only until the controller took it up
  std::uint32_t navigation_id_ = 0;    // the last `navigate` line's command
  std::uint64_t wait_until_tick_ = 0;  // `wait N`: the tick count to reach
  std::uint64_t give_up_tick_ = 0;
  std::string error_;
};

}  // namespace magellan::console
