// Fault specs: the kinds, their keys and ranges, parsing and printing (docs/faults.md).
#include "hal/sim/fault.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace magellan::hal::sim {

namespace {

// One key of a kind: where it goes in Fault, its range, whether it is an integer.
struct Key {
  const char* name;
  double Fault::*real = nullptr;
  int Fault::*whole = nullptr;
  double lo = 0.0, hi = 0.0;
  const char* what = "";
};

struct KindSpec {
  FaultKind kind;
  const char* name;
  std::vector<Key> keys;  // besides start and duration
};

const Key kSensor{"sensor", nullptr, &Fault::sensor, 0, 31, "index of the transducer or bumper segment"};
const Key kRange{"range", &Fault::range_m, nullptr, 0.0, 20.0, "m read"};
const Key kProbability{"probability", &Fault::probability, nullptr, 0.0, 1.0, "per period"};

const std::vector<KindSpec>& kinds() {
  static const std::vector<KindSpec> k = {
      {FaultKind::kSonarDead, "sonar-dead", {kSensor}},
      {FaultKind::kSonarStuck, "sonar-stuck", {kSensor, kRange}},
      {FaultKind::kSonarNoisy, "sonar-noisy", {kSensor, {"sigma", &Fault::sigma_m, nullptr, 0.0, 5.0, "m of extra noise"}}},
      {FaultKind::kIrStuck, "ir-stuck", {kSensor, kRange}},
      {FaultKind::kLaserDropout, "laser-dropout", {kProbability}},
      {FaultKind::kLaserSector, "laser-sector",
       {{"from", &Fault::from_deg, nullptr, -180.0, 180.0, "deg from the centre ray"},
        {"to", &Fault::to_deg, nullptr, -180.0, 180.0, "deg from the centre ray"}}},
      {FaultKind::kTurretStall, "turret-stall", {}},
      {FaultKind::kEncoderSlip, "encoder-slip",
       {{"every", &Fault::every_s, nullptr, 0.1, 3600.0, "s between burst starts"},
        {"burst", &Fault::burst_s, nullptr, 0.1, 3600.0, "s each burst lasts"},
        {"slip", &Fault::slip, nullptr, -1.0, 0.9, "fraction of the counted travel lost"}}},
      {FaultKind::kBumperStuck, "bumper-stuck", {kSensor}},
      {FaultKind::kFrameLate, "frame-late", {{"delay", &Fault::delay_s, nullptr, 0.01, 10.0, "s late"}}},
      {FaultKind::kFrameRepeat, "frame-repeat", {kProbability}},
      {FaultKind::kFrameMissing, "frame-missing",
       {kProbability, {"frames", nullptr, &Fault::frames, 1, 100, "frames lost at once"}}},
      {FaultKind::kFrameGarbage, "frame-garbage", {kProbability}},
  };
  return k;
}

const Key kStart{"start", &Fault::start_s, nullptr, 0.0, 1e6, "s after arming"};
const Key kDuration{"duration", &Fault::duration_s, nullptr, 0.0, 1e6, "s, 0: to the end"};

const KindSpec& spec_of(std::string_view name) {
  for (const KindSpec& k : kinds())
    if (name == k.name) return k;
  std::string all;
  for (const KindSpec& k : kinds()) all += (all.empty() ? "" : ", ") + std::string(k.name);
  throw std::invalid_argument("unknown fault '" + std::string(name) + "'; the faults are " + all);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void set(Fault& f, const Key& k, double v, std::string_view kind) {
  if (!(std::isfinite(v) && v >= k.lo && v <= k.hi))
    throw std::invalid_argument("fault " + std::string(kind) + ": " + k.name + " = " + number(v) +
                                " is out of range [" + number(k.lo) + ", " + number(k.hi) + "] (" + k.what + ")");
  if (k.whole) {
    if (v != std::floor(v))
      throw std::invalid_argument("fault " + std::string(kind) + ": " + k.name + " must be a whole number");
    f.*k.whole = static_cast<int>(v);
  } else {
    f.*k.real = v;
  }
}

double get(const Fault& f, const Key& k) { return k.whole ? f.*k.whole : f.*k.real; }

}  // namespace

const char* to_string(FaultKind k) {
  for (const KindSpec& s : kinds())
    if (s.kind == k) return s.name;
  return "?";
}

std::vector<std::string> fault_usage() {
  std::vector<std::string> out;
  for (const KindSpec& s : kinds()) {
    std::string line = s.name;
    for (const Key& k : s.keys)
      line += std::string(" ") + k.name + "=" + number(get(Fault{}, k)) + " (" + k.what + ")";
    out.push_back(line);
  }
  return out;
}

Fault make_fault(std::string_view kind, const std::vector<FaultParam>& params) {
  const KindSpec& spec = spec_of(kind);
  Fault f;
  f.kind = spec.kind;
  for (const FaultParam& p : params) {
    const Key* key = nullptr;
    for (const Key* k : {&kStart, &kDuration})
      if (p.key == k->name) key = k;
    for (const Key& k : spec.keys)
      if (p.key == k.name) key = &k;
    if (!key) {
      std::string allowed = "start, duration";
      for (const Key& k : spec.keys) allowed += std::string(", ") + k.name;
      throw std::invalid_argument("fault " + std::string(kind) + " takes no key '" + p.key + "'; its keys are " + allowed);
    }
    set(f, *key, p.value, kind);
  }
  if (f.kind == FaultKind::kLaserSector && f.from_deg > f.to_deg)
    throw std::invalid_argument("fault laser-sector: from must not exceed to");
  if (f.kind == FaultKind::kEncoderSlip && f.burst_s > f.every_s)
    throw std::invalid_argument("fault encoder-slip: burst must not exceed every");
  return f;
}

Fault parse_fault_spec(std::string_view spec) {
  const std::size_t colon = spec.find(':');
  const std::string_view kind = spec.substr(0, colon);
  std::vector<FaultParam> params;
  if (colon != std::string_view::npos) {
    std::string_view rest = spec.substr(colon + 1);
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      const std::string_view item = rest.substr(0, comma);
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
      const std::size_t eq = item.find('=');
      if (eq == std::string_view::npos || eq == 0)
        throw std::invalid_argument("fault '" + std::string(spec) + "': expected key=value, got '" + std::string(item) + "'");
      const std::string text(item.substr(eq + 1));
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size())
        throw std::invalid_argument("fault '" + std::string(spec) + "': '" + text + "' is not a number");
      params.push_back({std::string(item.substr(0, eq)), v});
    }
  }
  return make_fault(kind, params);
}

std::string describe(const Fault& f) {
  const KindSpec& spec = spec_of(to_string(f.kind));
  std::string s = spec.name;
  char sep = ':';
  for (const Key& k : spec.keys) {
    s += sep + std::string(k.name) + "=" + number(get(f, k));
    sep = ',';
  }
  s += sep + std::string("start=") + number(f.start_s);
  if (f.duration_s > 0) s += ",duration=" + number(f.duration_s);
  return s;
}

}  // namespace magellan::hal::sim
