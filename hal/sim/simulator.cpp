#include "hal/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hal/sim/body_contact.hpp"
#include "hal/sim/fault_injector.hpp"
#include "hal/sim/ir_sim.hpp"
#include "hal/sim/laser_sim.hpp"
#include "hal/sim/ray_index.hpp"
#include "hal/sim/scene.hpp"
#include "hal/sim/sonar_sim.hpp"

namespace magellan::hal::sim {

namespace nomad = hal::nomad200;

namespace {
constexpr double kBumperTolerance = 0.002;   // m: a bumper arc this close to something is pressed
constexpr double kPersonClearance = 0.02;    // m: a walking person keeps this gap to the robot
constexpr std::uint64_t kSensorStream = 0x5E4507A11CE5EEDull;  // second stream from one seed

// A rate approaching its target under an acceleration limit for dt: the rate at the end and
// the exact distance (or angle) covered, also when the target is reached within dt.
struct Ramp {
  double rate = 0.0;
  double covered = 0.0;
};
Ramp ramp(double v0, double target, double accel, double dt) {
  const double dv = target - v0;
  if (dv == 0.0) return {target, target * dt};
  const double t_reach = std::abs(dv) / accel;
  if (t_reach >= dt) {
    const double v1 = v0 + (dv > 0 ? accel : -accel) * dt;
    return {v1, 0.5 * (v0 + v1) * dt};
  }
  return {target, 0.5 * (v0 + target) * t_reach + target * (dt - t_reach)};
}
}  // namespace

Simulator::Simulator(World world, hal::RobotConfig robot, SimConfig config, std::uint64_t seed)
    : world_(std::move(world)),
      robot_(std::move(robot)),
      cfg_(config),
      rng_(seed),
      sensor_rng_(seed ^ kSensorStream),
      seed_(seed) {
  if (cfg_.physics_substeps < 1) throw std::invalid_argument("physics_substeps must be at least 1");
  if (robot_.base.radius_m <= 0.0) throw std::invalid_argument("robot base radius must be positive");
  taught_furniture_ = world_.furniture;
  sonar_ = std::make_unique<SonarSim>(robot_.sonar, cfg_.sonar);
  ir_ = std::make_unique<IrSim>(robot_.ir, cfg_.ir);
  laser_ = std::make_unique<LaserSim>(robot_, cfg_.laser);
  for (const Person& p : world_.people) walks_.emplace_back(p);
  for (const PersonWalker& w : walks_) people_state_.push_back(w.state());
  rebuild_index();
  truth_.pose = world_.start;
  truth_.turret_rad = world_.start.theta;
  bumpers_ = bumper_bits(scene(), truth_.pose.translation(), robot_.base.radius_m,
                         truth_.pose.theta, robot_.base.bumper_segments, kBumperTolerance);
  sense();
}

Simulator::~Simulator() = default;

Scene Simulator::scene() const {
  Scene s;
  s.index = index_.get();
  if (people_enabled_) s.people = people_state_;
  return s;
}

void Simulator::rebuild_index() {
  std::vector<Segment> segs = world_.walls;
  for (const Furniture& f : world_.furniture)
    for (const Segment& s : f.segments()) segs.push_back(s);
  for (const Door& d : world_.doors)
    if (d.closed) segs.push_back(d.span);
  RayIndex::Options opt;
  opt.cell_m = cfg_.index_cell_m;
  index_ = std::make_unique<RayIndex>(segs, opt);
}

void Simulator::write(const hal::CommandFrame& command) {
  // Through the robot's own units, so the command is quantised as the real robot takes it.
  command_ = nomad::to_command_frame(nomad::to_native(command));
}

void Simulator::advance() {
  // A definition sets an encoder's count; the shaft keeps its place between two counts, so
  // the part of a count it had turned through stays (a real encoder loses nothing more than
  // its resolution, and the turret's angle on the base does not wander with definitions).
  // (Kept a hair inside half a count, so the defined value still reads back as defined.)
  auto part = [](double v, double unit) {
    const double f = v / unit - std::round(v / unit);
    return std::clamp(f, -0.4999, 0.4999) * unit;
  };
  if (command_.define_position) {
    enc_x_ = command_.define_x_m + part(enc_x_, nomad::kMetresPerIn10);
    enc_y_ = command_.define_y_m + part(enc_y_, nomad::kMetresPerIn10);
    command_.define_position = false;
  }
  if (command_.define_angle) {
    enc_steer_ = command_.define_steering_rad + part(enc_steer_, nomad::kRadPerDeg10);
    enc_turret_ = command_.define_turret_rad + part(enc_turret_, nomad::kRadPerDeg10);
    command_.define_angle = false;
  }
  period();
  // Frames lost on the way (a frame-missing fault): the robot runs on the last command.
  for (int k = faults_ ? faults_->frames_lost(now_us_) : 0; k > 0; --k) {
    ++stats_.frames_lost;
    period();
  }
}

void Simulator::period() {
  const double dt = robot_.period_s() / cfg_.physics_substeps;
  for (int k = 0; k < cfg_.physics_substeps; ++k) {
    step_people(dt);
    step_robot(dt);
  }
  now_us_ += robot_.period_us;
  ++sequence_;
  ++stats_.ticks;
  const std::uint32_t before = bumpers_;
  bumpers_ = bumper_bits(scene(), truth_.pose.translation(), robot_.base.radius_m,
                         truth_.pose.theta, robot_.base.bumper_segments, kBumperTolerance);
  if (bumpers_) ++stats_.bumper_contacts;
  if (bumpers_ && !before) ++stats_.collisions;
  sense();
}

void Simulator::inject_faults(const std::vector<Fault>& faults) {
  faults_.reset();
  if (!faults.empty()) faults_ = std::make_unique<FaultInjector>(faults, robot_, seed_, now_us_);
}

void Simulator::step_people(double dt) {
  if (!people_enabled_) return;
  const Vec2 robot = truth_.pose.translation();
  for (std::size_t i = 0; i < walks_.size(); ++i) {
    PersonWalker& w = walks_[i];
    const PersonWalker::Progress next = w.propose(dt);
    const double before = length(w.position() - robot);
    const double after = length(w.position_of(next) - robot);
    // Someone about to walk into the robot stops and waits for it to move; kept waiting past
    // their patience, they turn round.
    if (after < robot_.base.radius_m + w.radius_m() + kPersonClearance && after < before) {
      if (w.wait(dt)) ++stats_.people_turned_back;
      stats_.people_kept_waiting_s += dt;
      continue;
    }
    w.commit(next);
    people_state_[i] = w.state();
  }
}

void Simulator::step_robot(double dt) {
  const hal::BaseConfig& b = robot_.base;
  const OdometryError& o = cfg_.odometry;
  const double v_cmd = std::clamp(command_.translation_mps, -b.max_translation_mps, b.max_translation_mps);
  const double w_cmd = std::clamp(command_.steering_radps, -b.max_steering_radps, b.max_steering_radps);
  const double t_cmd = std::clamp(command_.turret_radps, -b.max_turret_radps, b.max_turret_radps);
  const Ramp v = ramp(truth_.translation_mps, v_cmd, b.max_translation_accel, dt);
  const Ramp w = ramp(truth_.steering_radps, w_cmd, b.max_steering_accel, dt);
  const Ramp t = faults_ && faults_->turret_stalled(now_us_)
                     ? Ramp{}  // the turret's motor turns nothing
                     : ramp(truth_.turret_radps, t_cmd, b.max_turret_accel, dt);
  // Ideal motion of this substep.
  const double ds = v.covered;
  const double dphi = w.covered;
  const double dturret = t.covered;

  // True motion: the ideal one with slip (sim_config.hpp, OdometryError).
  const double ads = std::abs(ds), adphi = std::abs(dphi);
  double ds_true = ds, lateral = 0.0, z_rot = 0.0;
  if (ads > 0.0) {
    ds_true = ds * (1.0 + o.translation_scale) + o.translation_sigma * std::sqrt(ads) * rng_.normal();
    lateral = o.lateral_sigma * std::sqrt(ads) * rng_.normal();
  }
  if (ads > 0.0 || adphi > 0.0) z_rot = rng_.normal();
  auto body_rotation = [&](double travelled) {
    const double var = o.rotation_sigma_per_m * o.rotation_sigma_per_m * std::abs(travelled) +
                       o.rotation_sigma_per_rad * o.rotation_sigma_per_rad * adphi;
    return dphi * (1.0 + o.rotation_scale) + o.rotation_drift * travelled + std::sqrt(var) * z_rot;
  };
  if (faults_ && ads > 0.0) {
    const double slip = faults_->travel_factor(now_us_);  // a burst of wheel slip
    if (slip != 1.0) ds_true *= slip;
  }
  double dphi_true = body_rotation(ds);
  const double mid = truth_.pose.theta + 0.5 * dphi_true;
  const Vec2 fwd = hal::unit(mid);
  const Vec2 move = fwd * ds_true + Vec2{-fwd.y, fwd.x} * lateral;

  // The body stops at the first contact; the wheels stall for the rest of the substep.
  const Vec2 push = ds > 0.0 ? fwd : (ds < 0.0 ? -fwd : Vec2{});
  const double f = free_fraction(scene(), truth_.pose.translation(), move, b.radius_m, push);
  if (f < 1.0) dphi_true = body_rotation(ds * f);
  truth_.pose.x += move.x * f;
  truth_.pose.y += move.y * f;
  truth_.pose.theta = hal::wrap_angle(truth_.pose.theta + dphi_true);
  truth_.turret_rad = hal::wrap_angle(truth_.turret_rad + dturret + (dphi_true - dphi));
  truth_.translation_mps = f < 1.0 ? 0.0 : v.rate;
  truth_.steering_radps = w.rate;
  truth_.turret_radps = t.rate;
  stats_.distance_m += length(move) * f;

  // Encoders: the ideal motion the wheels actually turned through.
  const Vec2 enc_dir = hal::unit(enc_steer_ + 0.5 * dphi);
  enc_x_ += enc_dir.x * ds * f;
  enc_y_ += enc_dir.y * ds * f;
  enc_steer_ = hal::wrap_angle_positive(enc_steer_ + dphi);
  enc_turret_ = hal::wrap_angle_positive(enc_turret_ + dturret);
}

void Simulator::sense() {
  native_.timestamp_us = now_us_;
  native_.sequence = sequence_;
  const Scene sc = scene();
  const Vec2 c = truth_.pose.translation();
  const Vec2 turret = hal::unit(truth_.turret_rad);

  native_.sonar_fresh = 0;
  sonar_specular_ = 0;
  if (sensors_.sonar) {
    for (int i = 0; i < sonar_->count(); ++i) {
      const SonarReading r = sonar_->read(sc, c, turret, i, sensor_rng_);
      native_.sonar_in10[static_cast<std::size_t>(i)] = nomad::metres_to_in10(r.range_m);
      native_.sonar_fresh |= static_cast<std::uint16_t>(1u << i);
      if (r.specular) {
        ++stats_.specular_readings;
        sonar_specular_ |= static_cast<std::uint16_t>(1u << i);
      }
    }
    stats_.sonar_readings += static_cast<std::uint64_t>(sonar_->count());
  }
  native_.ir_fresh = 0;
  if (sensors_.ir) {
    for (int i = 0; i < ir_->count(); ++i) {
      native_.ir_in10[static_cast<std::size_t>(i)] = nomad::metres_to_in10(ir_->read(sc, c, turret, i, sensor_rng_));
      native_.ir_fresh |= static_cast<std::uint16_t>(1u << i);
    }
    stats_.ir_readings += static_cast<std::uint64_t>(ir_->count());
  }
  native_.laser_count = 0;
  if (sensors_.laser) {
    for (int k = 0; k < laser_->rays(); ++k)
      native_.laser_in10[static_cast<std::size_t>(k)] = nomad::metres_to_in10(laser_->read(sc, c, turret, k, sensor_rng_));
    native_.laser_count = static_cast<std::uint16_t>(laser_->rays());
    native_.laser_turret_deg10 = nomad::wrap_deg10(nomad::radians_to_deg10(enc_turret_));
    stats_.laser_readings += static_cast<std::uint64_t>(laser_->rays());
  }
  native_.x_in10 = nomad::metres_to_in10(enc_x_);
  native_.y_in10 = nomad::metres_to_in10(enc_y_);
  native_.steering_deg10 = nomad::wrap_deg10(nomad::radians_to_deg10(enc_steer_));
  native_.turret_deg10 = nomad::wrap_deg10(nomad::radians_to_deg10(enc_turret_));
  native_.bumpers = bumpers_;
  if (!faults_) {
    frame_ = nomad::to_sensor_frame(native_);
    return;
  }
  faults_->readings(native_, now_us_);
  hal::SensorFrame taken = nomad::to_sensor_frame(native_);
  faults_->garble(taken, now_us_);
  frame_ = hal::SensorFrame(faults_->deliver(taken, frame_, now_us_));
}

void Simulator::place_robot(const Pose2& pose, double turret_rad) {
  truth_ = Truth{};
  truth_.pose = {pose.x, pose.y, hal::wrap_angle(pose.theta)};
  truth_.turret_rad = hal::wrap_angle(turret_rad);
  bumpers_ = bumper_bits(scene(), truth_.pose.translation(), robot_.base.radius_m,
                         truth_.pose.theta, robot_.base.bumper_segments, kBumperTolerance);
  sense();
}

void Simulator::set_door(std::string_view name, bool closed) {
  for (Door& d : world_.doors)
    if (d.name == name) {
      d.closed = closed;
      rebuild_index();
      return;
    }
  throw std::invalid_argument("unknown door '" + std::string(name) + "' in world '" + world_.name + "'");
}

void Simulator::apply_layout(std::string_view name) {
  const Layout* layout = world_.find_layout(name);
  if (!layout) throw std::invalid_argument("unknown layout '" + std::string(name) + "' in world '" + world_.name + "'");
  // Layouts apply to the taught arrangement, so applying one twice changes nothing more.
  std::vector<Furniture> items = taught_furniture_;
  std::vector<bool> keep(items.size(), true);
  for (const FurnitureMove& m : layout->moves) {
    auto it = std::find_if(items.begin(), items.end(), [&](const Furniture& f) { return f.name == m.furniture; });
    if (it == items.end())
      throw std::invalid_argument("layout '" + std::string(name) + "' moves unknown furniture '" + m.furniture + "'");
    const auto i = static_cast<std::size_t>(it - items.begin());
    if (m.removed || !m.pose) keep[i] = false;
    else it->pose = *m.pose;
  }
  world_.furniture.clear();
  for (std::size_t i = 0; i < items.size(); ++i)
    if (keep[i]) world_.furniture.push_back(items[i]);
  for (const Furniture& f : layout->added) world_.furniture.push_back(f);
  rebuild_index();
}

void Simulator::reset_layout() {
  world_.furniture = taught_furniture_;
  rebuild_index();
}

void Simulator::set_people_enabled(bool on) {
  people_enabled_ = on;
  people_state_.clear();
  if (on)
    for (const PersonWalker& w : walks_) people_state_.push_back(w.state());
}

Pose2 Simulator::encoder_pose() const {
  return {frame_.encoder_x_m, frame_.encoder_y_m, hal::wrap_angle(frame_.encoder_steering_rad)};
}

double Simulator::cast(Vec2 origin, double angle, double max_range) const {
  hal::RayHit hit;
  return scene().cast(origin, hal::unit(angle), max_range, &hit) ? hit.distance : max_range;
}

}  // namespace magellan::hal::sim
