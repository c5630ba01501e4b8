// Match: the last recognition -- the recognition grid (magenta) laid over the winning place's
// grid at the transform found, the status (recognized / ambiguous / unknown), score and
// margins, evaluations and time, the error against the simulated truth, and every place
// ranked. "Recognize now" sweeps and matches where the robot stands.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "console/format.hpp"
#include "console/windows/windows.hpp"

namespace magellan::console {

namespace {

constexpr ImU32 kRecognition = IM_COL32(255, 40, 200, 235);
namespace rec = controller::recognition;

ImVec4 status_colour(rec::RecognitionStatus s) {
  switch (s) {
    case rec::RecognitionStatus::kRecognized: return {0.35f, 0.9f, 0.45f, 1};
    case rec::RecognitionStatus::kAmbiguous: return {1.0f, 0.85f, 0.3f, 1};
    default: return {1.0f, 0.4f, 0.35f, 1};
  }
}

void controls(const View& v, Operator& op, bool& apply) {
  const auto& s = v.snapshot();
  const bool busy = s.activity != controller::core::Activity::kIdle;
  ImGui::BeginDisabled(busy || v.inspecting());
  if (ImGui::Button("Recognize now")) op.recognize(apply);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::Checkbox("adopt the answer as the pose", &apply);
  if (s.activity == controller::core::Activity::kSweeping) {
    ImGui::SameLine();
    ImGui::ProgressBar(static_cast<float>(s.sweep_sets_taken) / std::max(1, s.sweep_sets_total), {-1, 0}, "sweeping");
  } else if (s.activity == controller::core::Activity::kRecognizing) {
    ImGui::SameLine();
    ImGui::Text("matching: %d ticks so far", s.job_ticks);
  }
}

void figures(const RecognitionRecord& r, const controller::map::WorldMap& map) {
  const rec::RecognitionResult& a = r.answer.result;
  ImGui::TextColored(status_colour(a.status), "%s", to_string(a.status));
  if (a.status == rec::RecognitionStatus::kNoPlaces) return;
  ImGui::SameLine();
  ImGui::TextWrapped("%s in %s at (%.2f, %.2f) m, %.1f deg  (tick %llu)", std::string(r.answer.place_name.view()).c_str(),
              std::string(map.room(a.room).name.view()).c_str(), a.pose_in_room.x, a.pose_in_room.y,
              hal::rad_to_deg(a.pose_in_room.theta), static_cast<unsigned long long>(r.tick));
  ImGui::TextWrapped("score %d, margin %d (over the next place %d, over another heading %d), agreement %.0f %%",
                     a.score, a.margin, a.place_margin, a.pose_margin, 100.0 * a.agreement);
  ImGui::Text("%lld evaluations in %d ticks, %.1f ms", static_cast<long long>(a.evaluations), r.job_ticks,
              1e3 * r.seconds);
  if (r.truth_in_room) {
    const hal::Pose2 e = r.truth_in_room->inverse() * a.pose_in_room;
    ImGui::SameLine();
    ImGui::TextWrapped("|  off the truth by %.1f in, %.2f deg", std::hypot(e.x, e.y) / 0.0254,
                       hal::rad_to_deg(std::abs(hal::wrap_angle(e.theta))));
  }
}

void ranking(const RecognitionRecord& r, const controller::map::WorldMap& map) {
  if (!ImGui::BeginTable("ranking", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_ScrollY))
    return;
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("#", ImGuiTableColumnFlags_WidthFixed, 24);
  ImGui::TableSetupColumn("place");
  ImGui::TableSetupColumn("room");
  ImGui::TableSetupColumn("score");
  ImGui::TableHeadersRow();
  int rank = 0;
  for (const rec::PlaceScore& p : r.ranking) {
    if (!p.place.valid() || p.place.value >= map.place_count()) continue;
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::Text("%d", ++rank);
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(std::string(map.place(p.place).name.view()).c_str());
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(std::string(map.room(map.place(p.place).room).name.view()).c_str());
    ImGui::TableNextColumn();
    if (p.score >= 0)
      ImGui::Text("%d", p.score);
    else {
      ImGui::TextDisabled("pruned");
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("shown not to be among the two best places, and not scored further");
    }
  }
  ImGui::EndTable();
}

}  // namespace

void MatchWindow::draw(bool* open, const View& v, Operator& op) {
  if (!ImGui::Begin("Match", open)) {
    ImGui::End();
    return;
  }
  controls(v, op, apply);
  const auto& rec = v.journal.recognition();
  if (!rec) {
    ImGui::TextDisabled("No recognition yet.");
    ImGui::End();
    return;
  }
  figures(*rec, v.map());
  const rec::RecognitionResult& a = rec->answer.result;
  if (a.place.valid() && a.place.value < v.map().place_count()) {
    const auto& place = v.map().place(a.place);
    if (shown != rec->tick) {
      this->place.update(place.grid);
      recognition.update(rec->grid, GridStyle::kOccupied, kRecognition);
      shown = rec->tick;
    }
    grid_legend();
    ImGui::SameLine();
    swatch(kRecognition, "recognition grid, occupied");
    const double res = place.grid.resolution();
    Bounds fit;
    fit.add({-0.5 * place.grid.width() * res, -0.5 * place.grid.height() * res});
    fit.add({0.5 * place.grid.width() * res, 0.5 * place.grid.height() * res});
    const float table = std::min<float>(7.5f, 1.5f + static_cast<float>(rec->ranking.size()));
    canvas.begin("match", fit, table * ImGui::GetTextLineHeightWithSpacing());
    this->place.draw(canvas, {}, res);
    recognition.draw(canvas, a.pose_in_place, res);
    canvas.pose(a.pose_in_place, v.controller.robot().base.radius_m, kRecognition, false);
    canvas.text({-0.5 * place.grid.width() * res, 0.5 * place.grid.height() * res}, IM_COL32(230, 230, 230, 255),
                ("place grid of " + std::string(place.name.view()) + ", its frame").c_str(), {6, 4});
    canvas.scale_bar();
    canvas.end();
  }
  ranking(*rec, v.map());
  ImGui::End();
}

}  // namespace magellan::console
