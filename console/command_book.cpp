#include "console/command_book.hpp"

#include <optional>

namespace magellan::console {

namespace cc = controller::core;
using CT = cc::CommandType;
using ET = cc::EventType;

namespace {

// The event that ends a command of each type (and whether it ends it well).
std::optional<bool> ends(CT c, ET e) {
  if (e == ET::kCommandRejected) return false;
  switch (c) {
    case CT::kGoToPose:
      if (e == ET::kGoalReached) return true;
      if (e == ET::kGoalFailed) return false;
      break;
    case CT::kAddRoomViewpoint:
    case CT::kTeachPlace:
    case CT::kRecognize:
      if (e == ET::kSweepFailed) return false;
      if ((c == CT::kAddRoomViewpoint && e == ET::kViewpointAdded) ||
          (c == CT::kTeachPlace && e == ET::kPlaceTaught) || (c == CT::kRecognize && e == ET::kRecognized))
        return true;
      break;
    case CT::kSetPose: if (e == ET::kPoseDefined) return true; break;
    case CT::kSetRoom: if (e == ET::kRoomChanged) return true; break;
    case CT::kSetRoomTransform: if (e == ET::kRoomTransformSet) return true; break;
    case CT::kAddLink: if (e == ET::kLinkAdded) return true; break;
    case CT::kNavigateTo:  // NavigationFinished: answer()
    case CT::kStop:
    case CT::kCancelNavigation:
    case CT::kRecognizeNow: break;
  }
  return std::nullopt;
}

}  // namespace

cc::Command CommandBook::issue(cc::Command c) {
  c.id = next_id_++;
  entries_[c.id] = Entry{c.type(), CommandState::kPending, {}};
  while (entries_.size() > kKept) entries_.erase(entries_.begin());
  return c;
}

void CommandBook::answer(const cc::Event& e) {
  // A navigation ends with NavigationFinished, which carries the id of the command that ended
  // it (a CancelNavigation's, or a later NavigateTo's): it ends every navigation pending.
  if (const auto* f = e.get<cc::NavigationFinished>())
    for (auto& [id, entry] : entries_)
      if (entry.type == CT::kNavigateTo && entry.state == CommandState::kPending) {
        entry.state = f->outcome == cc::NavOutcome::kArrived ? CommandState::kDone : CommandState::kFailed;
        entry.outcome = std::string("NavigationFinished: ") + to_string(f->outcome);
      }
  const auto it = entries_.find(e.command_id);
  if (it == entries_.end() || it->second.state != CommandState::kPending) return;
  if (e.type() != ET::kCommandRejected) it->second.answered = true;
  const std::optional<bool> ok = ends(it->second.type, e.type());
  if (!ok) return;
  it->second.state = *ok ? CommandState::kDone : CommandState::kFailed;
  it->second.outcome = to_string(e.type());
  if (const auto* r = e.get<cc::CommandRejected>()) it->second.outcome += std::string(": ") + to_string(r->reason);
  if (const auto* g = e.get<cc::GoalFailed>())
    it->second.outcome += g->reason == cc::GoalFailure::kBlocked ? ": blocked" : ": timed out";
}

void CommandBook::after_tick() {
  for (auto& [id, entry] : entries_)
    if (entry.state == CommandState::kPending &&
        (entry.type == CT::kStop || entry.type == CT::kCancelNavigation || entry.type == CT::kRecognizeNow))
      entry.state = CommandState::kDone;
}

void CommandBook::drop_pending(const std::string& why, bool activities_only) {
  const auto activity = [](CT t) {
    return t == CT::kGoToPose || t == CT::kAddRoomViewpoint || t == CT::kTeachPlace || t == CT::kRecognize;
  };
  for (auto& [id, entry] : entries_)
    if (entry.state == CommandState::kPending && (!activities_only || activity(entry.type))) {
      entry.state = CommandState::kFailed;
      entry.outcome = why;
    }
}

bool CommandBook::started(std::uint32_t id) const {
  const auto it = entries_.find(id);
  return it != entries_.end() && (it->second.answered || it->second.state != CommandState::kPending);
}

CommandState CommandBook::state(std::uint32_t id) const {
  const auto it = entries_.find(id);
  return it == entries_.end() ? CommandState::kUnknown : it->second.state;
}

std::string CommandBook::outcome(std::uint32_t id) const {
  const auto it = entries_.find(id);
  return it == entries_.end() ? "" : it->second.outcome;
}

}  // namespace magellan::console
