#include "host/replay/option_table.hpp"

#include <bit>
#include <cerrno>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace magellan::host::replay {

using hal::replay::OptionEntry;
using hal::replay::OptionType;
namespace ctl = controller;

namespace {

// Visits every field with its full path: v(path, field&).
template <class V> void fields(const std::string& p, ctl::grid::EvidenceGridOptions& o, V& v) {
  v(p + "width", o.width);
  v(p + "height", o.height);
  v(p + "resolution_m", o.resolution_m);
  v(p + "prior_log_odds", o.prior_log_odds);
  v(p + "min_log_odds", o.min_log_odds);
  v(p + "max_log_odds", o.max_log_odds);
}

template <class V> void fields(const std::string& p, ctl::grid::SensorFuserOptions& o, V& v) {
  v(p + "use_sonar", o.use_sonar);
  v(p + "use_ir", o.use_ir);
  v(p + "use_laser", o.use_laser);
  v(p + "sonar.occupied_log_odds", o.sonar.occupied_log_odds);
  v(p + "sonar.free_log_odds", o.sonar.free_log_odds);
  v(p + "sonar.arc_thickness_m", o.sonar.arc_thickness_m);
  v(p + "sonar.range_falloff", o.sonar.range_falloff);
  v(p + "sonar.no_echo_free_range_m", o.sonar.no_echo_free_range_m);
  v(p + "sonar.no_echo_free_scale", o.sonar.no_echo_free_scale);
  v(p + "ir.occupied_log_odds", o.ir.occupied_log_odds);
  v(p + "ir.free_log_odds", o.ir.free_log_odds);
  v(p + "ir.clear_on_no_echo", o.ir.clear_on_no_echo);
  v(p + "laser.occupied_log_odds", o.laser.occupied_log_odds);
  v(p + "laser.free_log_odds", o.laser.free_log_odds);
  v(p + "laser.no_return_free_range_m", o.laser.no_return_free_range_m);
}

template <class V> void fields(const std::string& p, ctl::match::HillClimbOptions& o, V& v) {
  v(p + "initial_step_m", o.initial_step_m);
  v(p + "initial_step_rad", o.initial_step_rad);
  v(p + "min_step_m", o.min_step_m);
  v(p + "min_step_rad", o.min_step_rad);
  v(p + "max_offset_m", o.max_offset_m);
  v(p + "max_rotation_rad", o.max_rotation_rad);
  v(p + "max_evaluations", o.max_evaluations);
  v(p + "distinct_offset_m", o.distinct_offset_m);
  v(p + "distinct_rotation_rad", o.distinct_rotation_rad);
  v(p + "probe_runner_up", o.probe_runner_up);
  v(p + "sideways_moves", o.sideways_moves);
}

template <class V> void fields(const std::string& p, ctl::recognition::RecognizerOptions& o, V& v) {
  v(p + "matcher", o.matcher);
  v(p + "rotations.angle_count", o.rotations.angle_count);
  ctl::match::MultiGridSearchOptions& s = o.search;
  v(p + "search.search.window_cells", s.search.window_cells);
  v(p + "search.search.distinct_rotation_rad", s.search.distinct_rotation_rad);
  v(p + "search.search.distinct_offset_cells", s.search.distinct_offset_cells);
  v(p + "search.search.refine", s.search.refine);
  fields(p + "search.search.refinement.", s.search.refinement, v);
  fields(p + "search.paper.", s.paper, v);
  v(p + "search.max_grids", s.max_grids);
  v(p + "search.candidates", s.candidates);
  v(p + "search.probe_roots", s.probe_roots);
  v(p + "search.place_margin_cap", s.place_margin_cap);
  v(p + "min_agreement", o.min_agreement);
  v(p + "min_margin", o.min_margin);
  v(p + "margin_sigmas", o.margin_sigmas);
  v(p + "alias_distinctness", o.alias_distinctness);
  v(p + "similar_distinctness", o.similar_distinctness);
  v(p + "similar_min_agreement", o.similar_min_agreement);
  v(p + "uncertainty.enabled", o.uncertainty.enabled);
  v(p + "uncertainty.noise_fraction", o.uncertainty.noise_fraction);
  v(p + "uncertainty.probe_beyond_cells", o.uncertainty.probe_beyond_cells);
  v(p + "uncertainty.max_probe_cells", o.uncertainty.max_probe_cells);
  v(p + "prior_window_rad", o.prior_window_rad);
  v(p + "profile_cells", o.profile_cells);
  v(p + "flat_fraction", o.flat_fraction);
}

template <class V> void fields(const std::string& p, ctl::motion::MotionOptions& o, V& v) {
  v(p + "cruise_speed_mps", o.cruise_speed_mps);
  v(p + "creep_speed_mps", o.creep_speed_mps);
  v(p + "slow_down_distance_m", o.slow_down_distance_m);
  v(p + "arrive_tolerance_m", o.arrive_tolerance_m);
  v(p + "heading_tolerance_rad", o.heading_tolerance_rad);
  v(p + "turn_in_place_rad", o.turn_in_place_rad);
  v(p + "steering_gain", o.steering_gain);
  v(p + "turret_gain", o.turret_gain);
  v(p + "goal_timeout_s", o.goal_timeout_s);
  v(p + "backoff_distance_m", o.backoff_distance_m);
  v(p + "backoff_speed_mps", o.backoff_speed_mps);
  v(p + "backoff_timeout_s", o.backoff_timeout_s);
  v(p + "max_bumps_per_goal", o.max_bumps_per_goal);
}

template <class V> void fields(const std::string& p, ctl::motion::SweepOptions& o, V& v) {
  v(p + "sonar_sets", o.sonar_sets);
  v(p + "sonar_step_rad", o.sonar_step_rad);
  v(p + "laser_sets", o.laser_sets);
  v(p + "laser_step_rad", o.laser_step_rad);
  v(p + "settle_tolerance_rad", o.settle_tolerance_rad);
  v(p + "turret_gain", o.turret_gain);
  v(p + "settle_ticks", o.settle_ticks);
  v(p + "max_ticks", o.max_ticks);
  v(p + "stall_ticks", o.stall_ticks);
  v(p + "stall_rate_radps", o.stall_rate_radps);
  v(p + "stall_motion_rad", o.stall_motion_rad);
  v(p + "still.enabled", o.still.enabled);
  v(p + "still.tolerance_m", o.still.tolerance_m);
  v(p + "still.tolerance_fraction", o.still.tolerance_fraction);
  v(p + "still.align_rad", o.still.align_rad);
  v(p + "still.min_beams", o.still.min_beams);
  v(p + "still.min_agreement", o.still.min_agreement);
}

template <class V> void fields(const std::string& p, ctl::localization::RegistrationOptions& o, V& v) {
  fields(p + "climb.", o.climb, v);
  fields(p + "recovery_climb.", o.recovery_climb, v);
  v(p + "centre_steps", o.centre_steps);
  v(p + "evaluation_cost", o.evaluation_cost);
  v(p + "min_occupied_cells", o.min_occupied_cells);
  v(p + "min_score", o.min_score);
  v(p + "min_agreement", o.min_agreement);
  v(p + "min_margin_fraction", o.min_margin_fraction);
  v(p + "min_occupied_agreement", o.min_occupied_agreement);
  v(p + "min_occupied_fraction", o.min_occupied_fraction);
  v(p + "accept_at_bound", o.accept_at_bound);
  v(p + "profile_cells", o.profile_cells);
  v(p + "flat_fraction", o.flat_fraction);
  v(p + "partial_corrections", o.partial_corrections);
  v(p + "turned_profile", o.turned_profile);
  v(p + "turned_step_rad", o.turned_step_rad);
}

template <class V> void fields(const std::string& p, ctl::navigation::NavigationOptions& o, V& v) {
  v(p + "network.success_gain", o.network.success_gain);
  v(p + "network.failure_factor", o.network.failure_factor);
  v(p + "network.min_confidence", o.network.min_confidence);
  v(p + "network.recovery_level", o.network.recovery_level);
  v(p + "network.recovery_time_s", o.network.recovery_time_s);
  v(p + "network.neighbour_gain", o.network.neighbour_gain);
  v(p + "network.recovery_step", o.network.recovery_step);
  v(p + "network.distance_weight_per_m", o.network.distance_weight_per_m);
  v(p + "candidates.max_speed_mps", o.candidates.max_speed_mps);
  v(p + "candidates.max_curvature_per_m", o.candidates.max_curvature_per_m);
  v(p + "candidates.spin_radps", o.candidates.spin_radps);
  v(p + "candidates.back_speed_mps", o.candidates.back_speed_mps);
  v(p + "obstacles.capacity", o.obstacles.capacity);
  v(p + "obstacles.keep_s", o.obstacles.keep_s);
  v(p + "obstacles.sonar_range_m", o.obstacles.sonar_range_m);
  v(p + "obstacles.laser_range_m", o.obstacles.laser_range_m);
  v(p + "obstacles.use_laser", o.obstacles.use_laser);
  v(p + "avoid.horizon_m", o.avoid.horizon_m);
  v(p + "avoid.step_m", o.avoid.step_m);
  v(p + "avoid.safety_m", o.avoid.safety_m);
  v(p + "avoid.comfort_m", o.avoid.comfort_m);
  v(p + "avoid.decel_mps2", o.avoid.decel_mps2);
  v(p + "avoid.reaction_s", o.avoid.reaction_s);
  v(p + "move.lookahead_m", o.move.lookahead_m);
  v(p + "move.probe_m", o.move.probe_m);
  v(p + "move.turn_on_spot_rad", o.move.turn_on_spot_rad);
  v(p + "move.near_goal_m", o.move.near_goal_m);
  v(p + "centering.narrow_m", o.centering.narrow_m);
  v(p + "centering.ahead_m", o.centering.ahead_m);
  v(p + "centering.aim_m", o.centering.aim_m);
  v(p + "people.ahead_m", o.people.ahead_m);
  v(p + "people.half_angle_rad", o.people.half_angle_rad);
  v(p + "people.stop_m", o.people.stop_m);
  v(p + "people.wait_s", o.people.wait_s);
  v(p + "people.min_points", o.people.min_points);
  v(p + "escape.stuck_s", o.escape.stuck_s);
  v(p + "escape.min_progress_m", o.escape.min_progress_m);
  v(p + "escape.escape_s", o.escape.escape_s);
  v(p + "arbiter.avoid_weight", o.arbiter.avoid_weight);
  v(p + "arbiter.move_weight", o.arbiter.move_weight);
  v(p + "arbiter.centering_weight", o.arbiter.centering_weight);
  v(p + "arbiter.people_weight", o.arbiter.people_weight);
  v(p + "arbiter.escape_weight", o.arbiter.escape_weight);
  v(p + "arbiter.slow_gap_m", o.arbiter.slow_gap_m);
  v(p + "arbiter.min_factor", o.arbiter.min_factor);
}

template <class V> void fields(const std::string& p, ctl::core::ExecutiveOptions& o, V& v) {
  v(p + "arrive_m", o.arrive_m);
  v(p + "near_m", o.near_m);
  v(p + "near_progress_m", o.near_progress_m);
  v(p + "near_stall_s", o.near_stall_s);
  v(p + "trust_travel_m", o.trust_travel_m);
  v(p + "link_time_base_s", o.link_time_base_s);
  v(p + "link_time_per_m_s", o.link_time_per_m_s);
  v(p + "no_progress_s", o.no_progress_s);
  v(p + "progress_m", o.progress_m);
  v(p + "lost_rejections", o.lost_rejections);
  v(p + "prior_sigma_m", o.prior_sigma_m);
  v(p + "short_move_m", o.short_move_m);
  v(p + "short_moves", o.short_moves);
  v(p + "relocalize_attempts", o.relocalize_attempts);
  v(p + "max_replans", o.max_replans);
  v(p + "room_switch_fraction", o.room_switch_fraction);
}

template <class V> void fields(const std::string& p, ctl::core::FrameGuardOptions& o, V& v) {
  v(p + "stale_after_s", o.stale_after_s);
  v(p + "max_lag_s", o.max_lag_s);
  v(p + "gap_after_s", o.gap_after_s);
  v(p + "range_limit_factor", o.range_limit_factor);
}

template <class V> void fields(const std::string& p, ctl::core::SensorHealthOptions& o, V& v) {
  v(p + "enabled", o.enabled);
  v(p + "stuck_readings", o.stuck_readings);
  v(p + "stuck_tolerance_m", o.stuck_tolerance_m);
  v(p + "stuck_turn_rad", o.stuck_turn_rad);
  v(p + "blank_readings", o.blank_readings);
  v(p + "blank_turn_rad", o.blank_turn_rad);
  v(p + "blank_peer_returns", o.blank_peer_returns);
  v(p + "stuck_bumper_m", o.stuck_bumper_m);
  v(p + "silent_ticks", o.silent_ticks);
  v(p + "stall_ticks", o.stall_ticks);
  v(p + "stall_rate_radps", o.stall_rate_radps);
  v(p + "stall_motion_rad", o.stall_motion_rad);
}

template <class V> void fields(const std::string& p, ctl::localization::LocalizerOptions& o, V& v) {
  v(p + "enabled", o.enabled);
  v(p + "maturity_m", o.maturity_m);
  fields(p + "registration.", o.registration, v);
  v(p + "recovery_after", o.recovery_after);
  fields(p + "fusion.", o.fusion, v);
  v(p + "min_free_evidence", o.min_free_evidence);
  v(p + "min_occupied_evidence", o.min_occupied_evidence);
  v(p + "turret_scan_radps", o.turret_scan_radps);
  v(p + "translation_gain", o.translation_gain);
  v(p + "rotation_gain", o.rotation_gain);
  v(p + "scale_gain", o.scale_gain);
  v(p + "max_scale_error", o.max_scale_error);
  v(p + "adapt_map", o.adapt_map);
  ctl::localization::MapAdaptationOptions& a = o.adaptation;
  v(p + "adaptation.weight", a.weight);
  v(p + "adaptation.max_step", a.max_step);
  v(p + "adaptation.min_evidence", a.min_evidence);
  v(p + "adaptation.max_correction_m", a.max_correction_m);
  v(p + "adaptation.max_correction_rad", a.max_correction_rad);
  v(p + "adaptation.persist_passes", a.persist_passes);
  v(p + "adaptation.vote_spacing_m", a.vote_spacing_m);
  v(p + "adaptation.extend_into_unknown", a.extend_into_unknown);
  v(p + "adaptation.edge_cells", a.edge_cells);
}

template <class V> void fields(ctl::core::ControllerOptions& o, V& v) {
  v("max_rooms", o.max_rooms);
  v("max_places", o.max_places);
  v("max_links", o.max_links);
  v("short_term_grids", o.short_term_grids);
  v("inbox_capacity", o.inbox_capacity);
  v("outbox_capacity", o.outbox_capacity);
  fields("grid.", o.grid, v);
  v("room_width", o.room_width);
  v("room_height", o.room_height);
  v("stretch_capacity", o.stretch_capacity);
  fields("fusion.", o.fusion, v);
  v("sonar_gate.enabled", o.sonar_gate.enabled);
  v("sonar_gate.tolerance_m", o.sonar_gate.tolerance_m);
  fields("sweep.", o.sweep, v);
  fields("recognition.", o.recognition, v);
  v("job_budget_per_tick", o.job_budget_per_tick);
  fields("motion.", o.motion, v);
  fields("localization.", o.localization, v);
  fields("navigation.", o.navigation, v);
  fields("executive.", o.executive, v);
  fields("guard.", o.guard, v);
  fields("health.", o.health, v);
}

template <class T> OptionType type_of() {
  if constexpr (std::is_same_v<T, bool>) return OptionType::kBoolean;
  else if constexpr (std::is_floating_point_v<T>) return OptionType::kReal;
  else return OptionType::kInteger;
}

template <class T> std::uint64_t bits_of(const T& v) {
  if constexpr (std::is_same_v<T, bool>) return v ? 1 : 0;
  else if constexpr (std::is_floating_point_v<T>) return std::bit_cast<std::uint64_t>(static_cast<double>(v));
  else if constexpr (std::is_enum_v<T>) return static_cast<std::uint64_t>(static_cast<std::int64_t>(v));
  else return static_cast<std::uint64_t>(static_cast<std::int64_t>(v));
}

template <class T> void assign(T& field, std::uint64_t bits) {
  if constexpr (std::is_same_v<T, bool>) field = bits != 0;
  else if constexpr (std::is_floating_point_v<T>) field = static_cast<T>(std::bit_cast<double>(bits));
  else if constexpr (std::is_enum_v<T>) field = static_cast<T>(static_cast<std::int64_t>(bits));
  else field = static_cast<T>(static_cast<std::int64_t>(bits));
}

struct Collect {
  std::vector<OptionEntry> out;
  template <class T> void operator()(const std::string& path, T& field) {
    out.push_back({path, type_of<T>(), bits_of(field)});
  }
};

// Sets the fields named in `entries` and erases them; what is left was not found.
struct Apply {
  std::map<std::string, OptionEntry> entries;
  template <class T> void operator()(const std::string& path, T& field) {
    const auto it = entries.find(path);
    if (it == entries.end()) return;
    if (it->second.type != type_of<T>())
      throw std::runtime_error("controller option '" + path + "' is of another type in the log");
    assign(field, it->second.value);
    entries.erase(it);
  }
};

// The value of `text` as an entry of the type `type`.
std::uint64_t parse_value(const std::string& path, OptionType type, const std::string& text) {
  if (type == OptionType::kBoolean) {
    if (text == "true" || text == "1") return 1;
    if (text == "false" || text == "0") return 0;
    throw std::runtime_error("controller option '" + path + "' takes true or false, not '" + text + "'");
  }
  char* end = nullptr;
  errno = 0;
  if (type == OptionType::kReal) {
    const double d = std::strtod(text.c_str(), &end);
    if (text.empty() || *end || errno) throw std::runtime_error("controller option '" + path + "' takes a number, not '" + text + "'");
    return std::bit_cast<std::uint64_t>(d);
  }
  const long long i = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end || errno) throw std::runtime_error("controller option '" + path + "' takes a whole number, not '" + text + "'");
  return static_cast<std::uint64_t>(static_cast<std::int64_t>(i));
}

struct Layout {
  const unsigned char* base = nullptr;
  std::vector<FieldSpan> out;
  template <class T> void operator()(const std::string&, T& field) {
    out.push_back({static_cast<std::size_t>(reinterpret_cast<const unsigned char*>(&field) - base), sizeof(T)});
  }
};

}  // namespace

std::vector<FieldSpan> option_layout() {
  ctl::core::ControllerOptions o;
  Layout l;
  l.base = reinterpret_cast<const unsigned char*>(&o);
  fields(o, l);
  return l.out;
}

std::vector<OptionEntry> option_table(const ctl::core::ControllerOptions& options) {
  ctl::core::ControllerOptions copy = options;
  Collect c;
  fields(copy, c);
  return c.out;
}

ctl::core::ControllerOptions options_from(const std::vector<OptionEntry>& table) {
  Apply a;
  for (const OptionEntry& e : table) a.entries[e.path] = e;
  ctl::core::ControllerOptions o;
  fields(o, a);
  if (!a.entries.empty())
    throw std::runtime_error("the log holds controller option '" + a.entries.begin()->first +
                             "', which this program does not know");
  return o;
}

void set_option(ctl::core::ControllerOptions& options, std::string_view assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos) throw std::runtime_error("--set takes PATH=VALUE, not '" + std::string(assignment) + "'");
  const std::string path(assignment.substr(0, eq)), text(assignment.substr(eq + 1));
  OptionType type = OptionType::kInteger;
  bool known = false;
  for (const OptionEntry& e : option_table(options))
    if (e.path == path) type = e.type, known = true;
  if (!known) throw std::runtime_error("no controller option '" + path + "'");
  Apply a;
  a.entries[path] = {path, type, parse_value(path, type, text)};
  fields(options, a);
}

}  // namespace magellan::host::replay
