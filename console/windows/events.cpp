// Events: every event the controller emitted and the console's own notes (script lines,
// database writes, refused actions), newest at the bottom, by severity.
#include <imgui.h>

#include "console/windows/windows.hpp"

namespace magellan::console {

namespace {

ImVec4 colour(controller::core::Severity s) {
  switch (s) {
    case controller::core::Severity::kInfo: return {0.8f, 0.85f, 0.9f, 1};
    case controller::core::Severity::kWarning: return {1.0f, 0.8f, 0.3f, 1};
    case controller::core::Severity::kError: return {1.0f, 0.4f, 0.35f, 1};
  }
  return {1, 1, 1, 1};
}

}  // namespace

void EventsWindow::draw(bool* open, const View& v) {
  if (!ImGui::Begin("Events", open)) {
    ImGui::End();
    return;
  }
  ImGui::Checkbox("info", &info);
  ImGui::SameLine();
  ImGui::Checkbox("warnings", &warnings);
  ImGui::SameLine();
  ImGui::Checkbox("errors", &errors);
  ImGui::SameLine();
  ImGui::Checkbox("follow", &follow);
  ImGui::SameLine();
  ImGui::TextDisabled("%llu in all", static_cast<unsigned long long>(v.journal.total()));
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_Resizable |
                                ImGuiTableFlags_SizingFixedFit;
  if (ImGui::BeginTable("events", 3, flags)) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("time s");
    ImGui::TableSetupColumn("what");
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableHeadersRow();
    using S = controller::core::Severity;
    const auto& entries = v.journal.entries();
    shown.clear();
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const S s = entries[i].severity;
      if ((s == S::kInfo && info) || (s == S::kWarning && warnings) || (s == S::kError && errors)) shown.push_back(i);
    }
    // Only the rows in view are laid out: the log holds thousands.
    ImGuiListClipper clipper;
    clipper.Begin(static_cast<int>(shown.size()));
    while (clipper.Step())
      for (int row = clipper.DisplayStart; row < clipper.DisplayEnd; ++row) {
        const LogEntry& e = entries[shown[static_cast<std::size_t>(row)]];
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::Text("%.1f", e.time_s);
        ImGui::TableNextColumn();
        ImGui::TextColored(colour(e.severity), "%s", e.what.c_str());
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(e.text.c_str());
      }
    if (follow && v.journal.total() != seen) ImGui::SetScrollHereY(1.0f);
    seen = v.journal.total();
    ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace magellan::console
