// Running a parsed script against a session (console/script.hpp).
#include "console/script.hpp"
#include "console/session.hpp"

namespace magellan::console {

namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};

}  // namespace

ScriptRunner::ScriptRunner(Script script, Ui ui) : script_(std::move(script)), ui_(std::move(ui)) {}

void ScriptRunner::fail(const std::string& why) {
  const ScriptLine& l = script_.lines[next_ - 1];
  error_ = script_.source + ":" + std::to_string(l.line) + ": " + why;
  waiting_ = false;
  next_ = script_.lines.size();
}

void ScriptRunner::pump(Session& s) {
  while (!failed()) {
    if (waiting_) {
      if (!finished(s)) return;
      waiting_ = false;
      continue;
    }
    if (next_ >= script_.lines.size()) return;
    const ScriptLine& l = script_.lines[next_++];
    s.note(controller::core::Severity::kInfo, "script line " + std::to_string(l.line) + ": " + l.text);
    waiting_ = start(l, s);
    give_up_tick_ = s.ticks() + kMaxWaitTicks;
  }
}

bool ScriptRunner::finished(Session& s) {
  if (wait_id_ == 0) return s.ticks() >= wait_until_tick_;
  if (wait_started_only_ && s.started(wait_id_) && s.state(wait_id_) != CommandState::kFailed) return true;
  switch (s.state(wait_id_)) {
    case CommandState::kDone: return true;
    case CommandState::kPending:
      if (s.ticks() < give_up_tick_) return false;
      fail("no answer from the controller after " + std::to_string(kMaxWaitTicks) + " ticks");
      return true;
    default:
      fail(s.outcome(wait_id_).empty() ? "refused" : s.outcome(wait_id_));
      return true;
  }
}

bool ScriptRunner::start(const ScriptLine& l, Session& s) {
  using namespace script;
  wait_id_ = 0;
  wait_started_only_ = false;
  // An action on the robot waits for its command; 0 means the session refused it (and noted
  // why in the journal).
  const auto command = [&](std::uint32_t id) {
    if (id == 0) fail("refused: " + (s.view().journal.entries().empty() ? std::string("?")
                                                                       : s.view().journal.entries().back().text));
    wait_id_ = id;
    return id != 0;
  };
  const auto done = [&](bool ok, const char* what) {
    if (!ok) fail(std::string(what) + " failed: " + s.view().journal.entries().back().text);
    return false;
  };
  return std::visit(
      Overloaded{
          [&](const Show& a) { ui_.show(a.window, a.open); return false; },
          [&](const SetRate& a) { s.set_rate(a.rate); return false; },
          [&](const Wait& a) {
            wait_until_tick_ = s.ticks() + a.ticks;
            return true;
          },
          [&](const Drive& a) { return command(s.drive_to(a.pose, a.heading)); },
          [&](const Teach& a) { return command(s.teach_place(a.name, a.room, true)); },
          [&](const Viewpoint& a) { return command(s.add_viewpoint(a.room, true)); },
          [&](const Link& a) { return command(s.link(a.from, a.to, a.confidence, a.both_ways)); },
          [&](const DeletePlace& a) { return done(s.delete_place(a.name), "delete place"); },
          [&](const DeleteLink& a) { return done(s.delete_link(a.from, a.to), "delete link"); },
          [&](const Recognize& a) { return command(s.recognize(a.apply)); },
          [&](const Kidnap& a) { s.kidnap(a.pose); return false; },
          [&](const Door& a) { return done(s.set_door(a.name, a.closed), "door"); },
          [&](const Layout& a) { return done(s.apply_layout(a.name), "layout"); },
          [&](const People& a) { s.set_people(a.on); return false; },
          [&](const Select& a) { ui_.select_place(a.place); return false; },
          [&](const Navigate& a) {
            wait_started_only_ = !a.wait;
            const bool waits = command(s.navigate(a.place));
            navigation_id_ = wait_id_;
            return waits;
          },
          [&](const WaitArrival&) {
            if (navigation_id_ == 0) {
              fail("no navigation to wait for: `navigate PLACE nowait` first");
              return false;
            }
            return command(navigation_id_);
          },
          [&](const Cancel&) { return command(s.cancel_navigation()); },
          [&](const Quit&) { ui_.quit(); return false; },
      },
      l.action);
}

}  // namespace magellan::console
