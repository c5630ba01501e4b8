// The three CARMEN runs end to end: on a synthetic log always, and on the two real logs of
// ../shared/data/carmen when they are there (skipped, with a warning, when not).
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "host/carmen/localization_run.hpp"
#include "host/carmen/log_map.hpp"
#include "host/carmen/recognition_run.hpp"
#include "tests/support/log_scenes.hpp"

using namespace magellan;
namespace hc = host::carmen;
using controller::recognition::RecognitionStatus;

namespace {

// The real logs are optional: an outside checkout has none.
bool shared_log(const std::string& name, std::string& path) {
  path = std::string(MAGELLAN_SHARED_DATA_DIR) + "/carmen/" + name;
  if (std::filesystem::exists(path)) return true;
  WARN("skipped: log " << path << " is not present");
  return false;
}

int wrong_places(const hc::RecognitionRun& r) {
  int n = 0;
  for (const hc::CarmenTrial& t : r.trials) n += t.status == RecognitionStatus::kRecognized && !t.right_place;
  return n;
}

struct Means {
  double cl_m, dr_m, cl_max_m;
  std::uint64_t accepted;
};

Means localize(const hal::carmen::CarmenLog& log, std::uint64_t seed) {
  hc::LocalizationRunOptions o;
  o.noise = *hal::carmen::odometry_noise_profile("nomad");
  o.seed = seed;
  const hc::CarmenLocalization cl = hc::run_localization(log, o, nullptr);
  o.localize = false;
  const hc::CarmenLocalization dr = hc::run_localization(log, o, nullptr);
  Means m{0.0, 0.0, 0.0, cl.accepted};
  for (const auto& s : cl.samples) m.cl_m += s.trans_err_m / cl.samples.size(), m.cl_max_m = std::max(m.cl_max_m, s.trans_err_m);
  for (const auto& s : dr.samples) m.dr_m += s.trans_err_m / dr.samples.size();
  CHECK(cl.samples.size() == log.scans.size());
  CHECK(cl.accepted > 0);
  CHECK(dr.accepted == 0);
  return m;
}

// Three passes along the test building's corridor, 0.3 m apart, the third the first's way.
hal::carmen::CarmenLog corridor_log() {
  std::vector<hal::Pose2> poses = test::line_poses({-10.0, 0.1}, {10.0, 0.1}, 67);
  const auto back = test::line_poses({10.0, -0.1}, {-10.0, -0.1}, 67);
  const auto again = test::line_poses({-10.0, 0.25}, {10.0, 0.25}, 67);
  poses.insert(poses.end(), back.begin(), back.end());
  poses.insert(poses.end(), again.begin(), again.end());
  return test::scene_log(test::test_building(), poses);
}

}  // namespace

TEST_CASE("carmen runs: a synthetic log: a map, trials never confidently wrong, localization within inches", "[integration]") {
  const hal::carmen::CarmenLog log = corridor_log();
  const hc::LogMap m = hc::build_map(log, 0.1);
  CHECK(m.scans == 201);
  CHECK(m.occupied > 400);
  const hc::RecognitionRun r = hc::run_recognition(log, {}, nullptr);
  REQUIRE(r.trials.size() >= 3);
  CHECK(wrong_places(r) == 0);
  int correct = 0;
  for (const auto& t : r.trials) correct += t.correct;
  CHECK(correct >= 1);  // the third pass goes the first's way
  // Back and forth along a corridor whose pillars and doors pin the pose along it only here
  // and there (measured: 8.5 cm mean, 27 cm at worst, where dead reckoning is 22 and 50 cm:
  // there and back, its scale error cancels).
  const Means loc = localize(log, 3);
  CHECK(loc.accepted > 20);
  CHECK(loc.cl_m < 0.15);
  CHECK(loc.cl_max_m < 0.4);
}

TEST_CASE("carmen runs: the ACES and MIT CSAIL logs: maps of the buildings' size", "[integration]") {
  for (const char* name : {"aces-corrected.log.gz", "csail-corrected.log.gz"}) {
    std::string path;
    if (!shared_log(name, path)) continue;
    const hal::carmen::CarmenLog log = hal::carmen::read_log(path);
    const hc::LogMap m = hc::build_map(log, 15.24 / 128.0);
    INFO(name);
    CHECK(m.scans == static_cast<int>(log.scans.size()));
    // Both buildings are 40 to 70 m across.
    CHECK(m.grid.width * m.grid.resolution_m > 40.0);
    CHECK(m.grid.width * m.grid.resolution_m < 70.0);
    CHECK(m.grid.height * m.grid.resolution_m > 40.0);
    CHECK(m.grid.height * m.grid.resolution_m < 70.0);
    CHECK(m.occupied > 4000);
  }
}

TEST_CASE("carmen runs: the ACES and MIT CSAIL logs: recognition never names a wrong place at the defaults", "[integration]") {
  for (const char* name : {"aces-corrected.log.gz", "csail-corrected.log.gz"}) {
    std::string path;
    if (!shared_log(name, path)) continue;
    const hc::RecognitionRun r = hc::run_recognition(hal::carmen::read_log(path), {}, nullptr);
    INFO(name);
    CHECK(r.trials.size() >= 5);
    CHECK(wrong_places(r) == 0);
  }
}

TEST_CASE("carmen runs: the ACES and MIT CSAIL logs: continuous localization holds the corrected pose within inches", "[integration]") {
  for (const char* name : {"aces-corrected.log.gz", "csail-corrected.log.gz"}) {
    std::string path;
    if (!shared_log(name, path)) continue;
    const Means m = localize(hal::carmen::read_log(path), 1);
    INFO(name);
    CHECK(m.cl_m < 0.1);       // 4 in (measured: 1.8-1.9 in)
    CHECK(m.cl_max_m < 0.3);   // 12 in (measured: 7-8 in)
    CHECK(m.dr_m > 10.0 * m.cl_m);
  }
}
