// Navigate: send the robot to a place over the place network (NavigateTo), cancel, or tell it
// to recognize where it stands (RecognizeNow) -- commands through the inbox, like every other
// window's. Below: what the executive is doing (its phase, where it was last recognized, the
// link it drives and the reactive driver's choice), the current plan with each link's
// confidence, how the last navigation ended, and the executive's recent events.
#include <imgui.h>

#include <algorithm>

#include "console/format.hpp"
#include "console/windows/windows.hpp"

namespace magellan::console {

namespace {

namespace cm = controller::map;
namespace cc = controller::core;

std::string place_name(const cm::WorldMap& map, cm::PlaceId p) {
  return p.valid() && p.value < map.place_count() ? std::string(map.place(p).name.view()) : "-";
}

std::string link_name(const cm::WorldMap& map, cm::LinkId l) {
  if (!l.valid() || l.value >= map.link_count()) return "-";
  return place_name(map, map.link(l).from) + " -> " + place_name(map, map.link(l).to);
}

void controls(NavigateWindow& w, const View& v, Operator& op) {
  const auto& map = v.map();
  const cc::Snapshot& s = v.snapshot();
  const bool navigating = s.nav_phase != cc::NavPhase::kIdle;
  ImGui::SetNextItemWidth(170);
  if (ImGui::BeginCombo("destination", w.destination.empty() ? "(place)" : w.destination.c_str())) {
    for (const auto p : cm::places(map)) {
      const std::string name(map.place(p).name.view());
      if (ImGui::Selectable(name.c_str(), name == w.destination)) w.destination = name;
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(w.destination.empty() || map.link_count() == 0 || s.activity != cc::Activity::kIdle);
  if (ImGui::Button("Go")) w.last = op.navigate(w.destination);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!navigating);
  if (ImGui::Button("Cancel")) op.cancel_navigation();
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Recognize now")) op.recognize_now();
  if (map.link_count() == 0) ImGui::TextDisabled("No links yet: link places in Teach to navigate between them.");
}

void state(const View& v) {
  const auto& map = v.map();
  const cc::Snapshot& s = v.snapshot();
  ImGui::Text("executive: %s", to_string(s.nav_phase));
  if (s.nav_phase != cc::NavPhase::kIdle) {
    ImGui::SameLine();
    ImGui::Text("| to %s", place_name(map, s.nav_goal).c_str());
  }
  ImGui::Text("last recognized at %s", place_name(map, s.nav_current).c_str());
  if (s.nav_phase == cc::NavPhase::kTraversing) {
    ImGui::Text("driving %s", link_name(map, s.nav_link).c_str());
    const auto& d = s.drive;
    ImGui::TextDisabled("%.2f m/s, %.0f deg/s%s%s%s%s", d.decision.translation_mps,
                        hal::rad_to_deg(d.decision.steering_radps), d.decision.chosen < 0 ? ", all vetoed" : "",
                        d.centering ? ", centring in a doorway" : "", d.people ? ", people near" : "",
                        d.escaping ? ", escaping" : "");
  }
}

void plan(const View& v) {
  const auto& nav = v.journal.navigation();
  if (!nav) {
    ImGui::TextDisabled("No navigation yet.");
    return;
  }
  const auto& map = v.map();
  ImGui::Text("to %s: %s", nav->goal.c_str(), nav->running() ? "under way" : nav->outcome.c_str());
  ImGui::SameLine();
  ImGui::TextDisabled("| %d links done, %d failures, %d re-plans", nav->links_done, nav->failures, nav->replans);
  if (nav->plan.empty()) {
    ImGui::TextDisabled("no route planned yet");
    return;
  }
  ImGui::Text("route, cost %.2f:", nav->plan_cost);
  for (std::size_t i = 0; i < nav->plan.size(); ++i) {
    const cm::LinkId id = nav->plan[i];
    if (!id.valid() || id.value >= map.link_count()) continue;
    const bool now = nav->running() && id == v.snapshot().nav_link && v.snapshot().nav_phase == cc::NavPhase::kTraversing;
    const cm::Link& l = map.link(id);
    const std::string text = format("%zu. %s  confidence %.2f (%d/%d)", i + 1, link_name(map, id).c_str(),
                                    l.confidence, l.successes, l.failures);
    if (now)
      ImGui::TextColored({0.3f, 0.9f, 1.0f, 1.0f}, "%s  <- driving", text.c_str());
    else
      ImGui::TextUnformatted(text.c_str());
  }
}

void recent(const View& v) {
  const auto& log = v.journal.navigation_log();
  ImGui::BeginChild("navigation events", {0, 0}, false, ImGuiWindowFlags_HorizontalScrollbar);
  const std::size_t first = log.size() > 40 ? log.size() - 40 : 0;
  for (std::size_t i = first; i < log.size(); ++i) {
    const LogEntry& e = log[i];
    const ImVec4 colour = e.severity == cc::Severity::kInfo      ? ImVec4{0.85f, 0.85f, 0.85f, 1.0f}
                          : e.severity == cc::Severity::kWarning ? ImVec4{1.0f, 0.75f, 0.3f, 1.0f}
                                                                 : ImVec4{1.0f, 0.4f, 0.4f, 1.0f};
    ImGui::TextColored(colour, "%7.1f s  %s", e.time_s, e.text.c_str());
  }
  if (!log.empty() && ImGui::GetScrollY() >= ImGui::GetScrollMaxY() - 20) ImGui::SetScrollHereY(1.0f);
  ImGui::EndChild();
}

}  // namespace

void NavigateWindow::draw(bool* open, const View& v, Operator& op) {
  if (!ImGui::Begin("Navigate", open)) {
    ImGui::End();
    return;
  }
  controls(*this, v, op);
  if (last != 0) {
    const CommandState st = v.commands.state(last);
    ImGui::TextDisabled("last Go: %s %s",
                        st == CommandState::kPending ? "in progress" : st == CommandState::kDone ? "arrived" : "failed",
                        v.commands.outcome(last).c_str());
  }
  section("Executive");
  state(v);
  section("Plan");
  plan(v);
  section("Recent navigation events");
  recent(v);
  ImGui::End();
}

}  // namespace magellan::console
