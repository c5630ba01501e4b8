#include "hal/sim/sim_config.hpp"

#include "hal/io/embedded_files.hpp"
#include "hal/io/toml_reader.hpp"

namespace magellan::hal::sim {

namespace {
void parse_odometry(const hal::io::TomlReader& r, const toml::table& t, OdometryError& o) {
  r.only_keys(t, {"translation_scale", "translation_sigma", "lateral_sigma", "rotation_drift",
                  "rotation_scale", "rotation_sigma_per_m", "rotation_sigma_per_rad"},
              "[sim.odometry]");
  o.translation_scale = r.number_in_or(t, "translation_scale", -0.5, 0.5, o.translation_scale);
  o.translation_sigma = r.number_in_or(t, "translation_sigma", 0.0, 1.0, o.translation_sigma);
  o.lateral_sigma = r.number_in_or(t, "lateral_sigma", 0.0, 1.0, o.lateral_sigma);
  o.rotation_drift = r.number_in_or(t, "rotation_drift", -1.0, 1.0, o.rotation_drift);
  o.rotation_scale = r.number_in_or(t, "rotation_scale", -0.5, 0.5, o.rotation_scale);
  o.rotation_sigma_per_m = r.number_in_or(t, "rotation_sigma_per_m", 0.0, 1.0, o.rotation_sigma_per_m);
  o.rotation_sigma_per_rad =
      r.number_in_or(t, "rotation_sigma_per_rad", 0.0, 1.0, o.rotation_sigma_per_rad);
}

void parse_sonar(const hal::io::TomlReader& r, const toml::table& t, SonarModel& s) {
  r.only_keys(t, {"rays", "sigma_m", "sigma_fraction", "specular_threshold_deg", "max_bounces",
                  "dropout_probability", "crosstalk_probability"},
              "[sim.sonar]");
  s.rays = static_cast<int>(r.integer_in_or(t, "rays", 1, 64, s.rays));
  s.sigma_m = r.number_in_or(t, "sigma_m", 0.0, 1.0, s.sigma_m);
  s.sigma_fraction = r.number_in_or(t, "sigma_fraction", 0.0, 0.5, s.sigma_fraction);
  s.specular_threshold_rad = hal::deg_to_rad(r.number_in_or(
      t, "specular_threshold_deg", 0.0, 90.0, hal::rad_to_deg(s.specular_threshold_rad)));
  s.max_bounces = static_cast<int>(r.integer_in_or(t, "max_bounces", 0, 16, s.max_bounces));
  s.dropout_probability = r.number_in_or(t, "dropout_probability", 0.0, 1.0, s.dropout_probability);
  s.crosstalk_probability =
      r.number_in_or(t, "crosstalk_probability", 0.0, 1.0, s.crosstalk_probability);
}

void parse_ir(const hal::io::TomlReader& r, const toml::table& t, IrModel& ir) {
  r.only_keys(t, {"rays", "sigma_m", "dropout_probability"}, "[sim.ir]");
  ir.rays = static_cast<int>(r.integer_in_or(t, "rays", 1, 64, ir.rays));
  ir.sigma_m = r.number_in_or(t, "sigma_m", 0.0, 1.0, ir.sigma_m);
  ir.dropout_probability = r.number_in_or(t, "dropout_probability", 0.0, 1.0, ir.dropout_probability);
}

void parse_laser(const hal::io::TomlReader& r, const toml::table& t, LaserModel& l) {
  r.only_keys(t, {"sigma_m", "dropout_probability", "max_incidence_deg"}, "[sim.laser]");
  l.sigma_m = r.number_in_or(t, "sigma_m", 0.0, 1.0, l.sigma_m);
  l.dropout_probability = r.number_in_or(t, "dropout_probability", 0.0, 1.0, l.dropout_probability);
  l.max_incidence_rad = hal::deg_to_rad(
      r.number_in_or(t, "max_incidence_deg", 0.0, 90.0, hal::rad_to_deg(l.max_incidence_rad)));
}
}  // namespace

SimConfig parse_sim_config(std::string_view text, const std::string& source) {
  const hal::io::TomlReader r(text, source);
  const toml::table& sim = r.table(r.root(), "sim");
  r.only_keys(sim, {"physics_substeps", "index_cell_m", "odometry", "sonar", "ir", "laser"}, "[sim]");
  SimConfig c;
  c.physics_substeps = static_cast<int>(r.integer_in_or(sim, "physics_substeps", 1, 1000, c.physics_substeps));
  c.index_cell_m = r.number_in_or(sim, "index_cell_m", 0.05, 10.0, c.index_cell_m);
  if (const toml::table* t = r.optional_table(sim, "odometry")) parse_odometry(r, *t, c.odometry);
  if (const toml::table* t = r.optional_table(sim, "sonar")) parse_sonar(r, *t, c.sonar);
  if (const toml::table* t = r.optional_table(sim, "ir")) parse_ir(r, *t, c.ir);
  if (const toml::table* t = r.optional_table(sim, "laser")) parse_laser(r, *t, c.laser);
  return c;
}

SimConfig default_sim_config() {
  static const char* kPath = "assets/robot/nomad200.toml";
  const auto text = hal::io::find_embedded(kPath);
  if (!text) throw hal::io::ConfigError(kPath, 0, "built-in robot configuration missing from this build");
  return parse_sim_config(*text, kPath);
}

}  // namespace magellan::hal::sim
