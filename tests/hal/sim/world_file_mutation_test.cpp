// Mutated world files, as a hostile user would write them: numbers replaced by NaN, infinity,
// huge values or integers beyond 2^53, names by over-long or NUL-holding ones, lines dropped
// or repeated. Each mutant either loads as a world whose every number is finite and in range
// and whose names fit the controller, or is refused with a ConfigError whose message can be
// shown on a terminal -- never another exception, never a crash.
#include <catch2/catch.hpp>

#include <cctype>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include "hal/io/config_error.hpp"
#include "hal/io/embedded_files.hpp"
#include "hal/rng.hpp"
#include "hal/sim/world.hpp"

namespace magellan::hal::sim {
namespace {

bool sane(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::abs(p.x) <= 1000 && std::abs(p.y) <= 1000; }
bool sane(const Pose2& p) { return sane(p.translation()) && std::isfinite(p.theta) && std::abs(p.theta) <= hal::kPi; }
bool sane_name(const std::string& n, std::size_t max) {
  if (n.empty() || n.size() > max) return false;
  for (const char c : n)
    if (static_cast<unsigned char>(c) < 0x20) return false;
  return true;
}

// What a loaded world must satisfy, whatever file it came from.
void check_sane(const World& w) {
  CHECK(sane(w.start));
  for (const Segment& s : w.walls) CHECK((sane(s.a) && sane(s.b)));
  for (const Furniture& f : w.furniture)
    CHECK((sane(f.pose) && f.length_m > 0 && f.length_m <= 20 && f.width_m > 0 && f.width_m <= 20));
  for (const Room& r : w.rooms) {
    CHECK(sane_name(r.name, kMaxNameLength));
    CHECK(sane(r.frame));
    for (const Vec2 p : r.outline) CHECK(sane(p));
  }
  for (const Place& p : w.places) CHECK((sane_name(p.name, kMaxNameLength) && sane(p.pose)));
  for (const Viewpoint& v : w.viewpoints) CHECK(sane(v.pose));
  for (const Link& l : w.links) CHECK((l.confidence > 0 && l.confidence <= 1));
  for (const Person& p : w.people) {
    CHECK((std::isfinite(p.speed_mps) && std::isfinite(p.radius_m) && std::isfinite(p.pause_s)));
    for (const Vec2 q : p.path) CHECK(sane(q));
  }
  for (std::size_t i = 1; i < w.tour.size(); ++i) CHECK((w.tour[i] - w.tour[i - 1]).norm() >= 0.01);
}

// Byte ranges of the file's number tokens and quoted strings, to mutate.
struct Token {
  std::size_t at, size;
  bool number;
};
std::vector<Token> tokens(const std::string& t) {
  std::vector<Token> out;
  for (std::size_t i = 0; i < t.size();) {
    if (t[i] == '#') {
      i = t.find('\n', i);
      if (i == std::string::npos) break;
    } else if (t[i] == '"') {
      const std::size_t end = t.find('"', i + 1);
      if (end == std::string::npos) break;
      out.push_back({i, end + 1 - i, false});
      i = end + 1;
    } else if ((t[i] >= '0' && t[i] <= '9') || (t[i] == '-' && i + 1 < t.size() && t[i + 1] >= '0' && t[i + 1] <= '9')) {
      std::size_t end = i + 1;
      while (end < t.size() && (std::isdigit(static_cast<unsigned char>(t[end])) || t[end] == '.' || t[end] == 'e')) ++end;
      out.push_back({i, end - i, true});
      i = end;
    } else {
      ++i;
    }
  }
  return out;
}

std::string mutate(const std::string& text, hal::Rng& rng) {
  static const char* numbers[] = {"nan", "-nan", "inf", "-inf", "1e308", "-1e308", "9007199254740993",
                                  "-18014398509481984", "1e-320", "0", "1e9", "3600.5"};
  static const std::string names[] = {"\"" + std::string(40, 'x') + "\"", "\"a\\u0000b\"", "\"tab\\there\"",
                                      "\"\"", "\"\\u001b[31mred\"", "\"" + std::string(39, 'y') + "\""};
  const std::vector<Token> all = tokens(text);
  std::string t = text;
  const int edits = 1 + static_cast<int>(rng.below(3));
  for (int e = 0; e < edits; ++e) {
    const Token& k = all[rng.below(all.size())];
    if (k.at + k.size > t.size()) continue;
    const std::string with = k.number ? numbers[rng.below(std::size(numbers))] : names[rng.below(std::size(names))];
    t.replace(k.at, k.size, with);
  }
  if (rng.below(4) == 0) {  // drop a line
    const std::size_t at = t.find('\n', rng.below(t.size()));
    const std::size_t end = at == std::string::npos ? at : t.find('\n', at + 1);
    if (at != std::string::npos && end != std::string::npos) t.erase(at, end - at);
  }
  return t;
}

void run_mutants(int count, std::uint64_t seed) {
  const auto base = hal::io::find_embedded("assets/worlds/stanford.toml");
  REQUIRE(base);
  const std::string text(*base);
  hal::Rng rng(seed);
  int loaded = 0, refused = 0;
  for (int i = 0; i < count; ++i) {
    const std::string m = mutate(text, rng);
    try {
      const World w = parse_world(m, "mutant.toml", ".");
      ++loaded;
      INFO("mutant " << i << " loaded");
      check_sane(w);
    } catch (const hal::io::ConfigError& e) {
      ++refused;
      INFO("mutant " << i << ": " << e.what());
      CHECK_THAT(e.what(), Catch::StartsWith("mutant.toml"));
      for (const char c : std::string(e.what())) CHECK(static_cast<unsigned char>(c) >= 0x20);
    }
    // Anything else thrown escapes and fails the test.
  }
  CHECK(refused > count / 2);  // most mutations break a rule
  CHECK(loaded + refused == count);
}

TEST_CASE("mutated world files load sane or are refused with file:line", "[unit]") { run_mutants(150, 2015); }

TEST_CASE("2000 mutated world files load sane or are refused with file:line", "[slow]") {
  run_mutants(2000, 201515);
}

}  // namespace
}  // namespace magellan::hal::sim
