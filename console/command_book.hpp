// Which commands the console submitted and how each was answered, so an action (a button, a
// script line) can wait for its outcome: each command type ends with its own event
// (GoalReached or GoalFailed for GoToPose, PlaceTaught or SweepFailed for TeachPlace,
// NavigationFinished for NavigateTo, ...), and any command can be refused (CommandRejected).
// Stop, CancelNavigation and RecognizeNow end with the tick that handled them.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "console/operator.hpp"
#include "controller/core/messages.hpp"

namespace magellan::console {

class CommandBook {
 public:
  // Gives the command an id and remembers it as pending.
  controller::core::Command issue(controller::core::Command c);
  // Marks the command an event answers, when the event ends it.
  void answer(const controller::core::Event& e);
  // A command ends with the tick that handled it when no event answers it (Stop).
  void after_tick();
  // Fails the pending commands: a reload drops them all; a Stop ends a drive, a sweep or a
  // recognition without an answer (activities_only).
  void drop_pending(const std::string& why, bool activities_only);

  CommandState state(std::uint32_t id) const;
  // True once the controller took it up: an event other than a refusal answered it, or it ended.
  bool started(std::uint32_t id) const;
  // Why it failed, or what ended it.
  std::string outcome(std::uint32_t id) const;

 private:
  struct Entry {
    controller::core::CommandType type;
    CommandState state = CommandState::kPending;
    std::string outcome;
    bool answered = false;  // an event (not a refusal) carried its id
  };
  std::uint32_t next_id_ = 1;
  std::map<std::uint32_t, Entry> entries_;  // the last kKept commands
  static constexpr std::size_t kKept = 256;
};

}  // namespace magellan::console
