#include "console/script.hpp"

#include <charconv>
#include <fstream>
#include <map>
#include <sstream>

#include "console/session.hpp"

namespace magellan::console {

namespace {

using Args = std::vector<std::string>;

struct Parser {
  const std::string& source;
  int line;

  [[noreturn]] void fail(const std::string& why) const {
    throw ScriptError(source + ":" + std::to_string(line) + ": " + why);
  }
  double number(const std::string& s, const char* what) const {
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || end != s.data() + s.size()) fail(std::string(what) + " '" + s + "' is not a number");
    return v;
  }
  void count(const Args& a, std::size_t lo, std::size_t hi, const char* usage) const {
    if (a.size() - 1 < lo || a.size() - 1 > hi) fail(std::string("usage: ") + usage);
  }
  bool choice(const std::string& s, const char* yes, const char* no) const {
    if (s == yes) return true;
    if (s != no) fail("expected '" + std::string(yes) + "' or '" + no + "', not '" + s + "'");
    return false;
  }
  hal::Pose2 pose(const Args& a, std::size_t at) const {
    return {number(a[at], "x"), number(a[at + 1], "y"),
            a.size() > at + 2 ? hal::deg_to_rad(number(a[at + 2], "heading")) : 0.0};
  }
};

using Build = script::Action (*)(const Parser&, const Args&);
using namespace script;

// One function per verb: how its line is read.
Action show(const Parser& p, const Args& a, bool open) {
  p.count(a, 1, 1, open ? "open WINDOW|all" : "close WINDOW|all");
  if (a[1] == "all") return Show{std::nullopt, open};
  const auto w = window_named(a[1]);
  if (!w) p.fail("no window '" + a[1] + "' (world, room-grid, places, match, network, teach, navigate, simulation, events, all)");
  return Show{w, open};
}
Action read_open(const Parser& p, const Args& a) { return show(p, a, true); }
Action read_close(const Parser& p, const Args& a) { return show(p, a, false); }
Action read_rate(const Parser& p, const Args& a) {
  p.count(a, 1, 1, "rate paused|1x|10x|max");
  const auto r = rate_named(a[1]);
  if (!r) p.fail("no rate '" + a[1] + "' (paused, 1x, 10x, max)");
  return SetRate{*r};
}
Action read_wait(const Parser& p, const Args& a) {
  p.count(a, 1, 1, "wait TICKS");
  const double n = p.number(a[1], "ticks");
  if (n < 0 || n != static_cast<double>(static_cast<std::uint64_t>(n))) p.fail("ticks must be a whole number");
  return Wait{static_cast<std::uint64_t>(n)};
}
Action read_drive(const Parser& p, const Args& a) {
  p.count(a, 2, 3, "drive X Y [HEADING_DEG]");
  return Drive{p.pose(a, 1), a.size() == 4};
}
Action read_teach(const Parser& p, const Args& a) {
  p.count(a, 2, 2, "teach PLACE ROOM");
  return Teach{a[1], a[2]};
}
Action read_viewpoint(const Parser& p, const Args& a) {
  p.count(a, 1, 1, "viewpoint ROOM");
  return Viewpoint{a[1]};
}
Action read_link(const Parser& p, const Args& a) {
  p.count(a, 2, 4, "link FROM TO [CONFIDENCE] [both]");
  Link l{a[1], a[2], 0.5, false};
  for (std::size_t i = 3; i < a.size(); ++i) {
    if (a[i] == "both")
      l.both_ways = true;
    else
      l.confidence = p.number(a[i], "confidence");
  }
  return l;
}
Action read_remove(const Parser& p, const Args& a) {
  if (a.size() == 3 && a[1] == "place") return DeletePlace{a[2]};
  if (a.size() == 4 && a[1] == "link") return DeleteLink{a[2], a[3]};
  p.fail("usage: delete place NAME | delete link FROM TO");
}
Action read_recognize(const Parser& p, const Args& a) {
  if (a.size() > 2 || (a.size() == 2 && a[1] != "apply")) p.fail("usage: recognize [apply]");
  return Recognize{a.size() == 2};
}
Action read_kidnap(const Parser& p, const Args& a) {
  p.count(a, 3, 3, "kidnap X Y HEADING_DEG");
  return Kidnap{p.pose(a, 1)};
}
Action read_door(const Parser& p, const Args& a) {
  p.count(a, 2, 2, "door NAME open|closed");
  return Door{a[1], p.choice(a[2], "closed", "open")};
}
Action read_layout(const Parser& p, const Args& a) {
  p.count(a, 1, 1, "layout NAME|built");
  return Layout{a[1] == "built" ? "" : a[1]};
}
Action read_people(const Parser& p, const Args& a) {
  p.count(a, 1, 1, "people on|off");
  return People{p.choice(a[1], "on", "off")};
}
Action read_select(const Parser& p, const Args& a) {
  p.count(a, 1, 1, "select PLACE");
  return Select{a[1]};
}
Action read_navigate(const Parser& p, const Args& a) {
  if (a.size() < 2 || a.size() > 3 || (a.size() == 3 && a[2] != "nowait")) p.fail("usage: navigate PLACE [nowait]");
  return Navigate{a[1], a.size() == 2};
}
Action read_wait_arrival(const Parser& p, const Args& a) {
  p.count(a, 0, 0, "wait-arrival");
  return WaitArrival{};
}
Action read_cancel(const Parser& p, const Args& a) {
  p.count(a, 0, 0, "cancel");
  return Cancel{};
}
Action read_quit(const Parser& p, const Args& a) {
  p.count(a, 0, 0, "quit");
  return Quit{};
}

const std::map<std::string, Build>& verbs() {
  static const std::map<std::string, Build> table = {
      {"open", read_open},     {"close", read_close},         {"rate", read_rate},     {"wait", read_wait},
      {"drive", read_drive},   {"teach", read_teach},         {"viewpoint", read_viewpoint},
      {"link", read_link},     {"delete", read_remove},       {"recognize", read_recognize},
      {"kidnap", read_kidnap}, {"door", read_door},           {"layout", read_layout},
      {"people", read_people}, {"select", read_select},       {"quit", read_quit},
      {"navigate", read_navigate}, {"wait-arrival", read_wait_arrival}, {"cancel", read_cancel},
  };
  return table;
}

// Lines that wait for ticks to pass: they would wait for ever while the session is paused.
bool waits(const Action& a) {
  return std::holds_alternative<Wait>(a) || std::holds_alternative<Drive>(a) || std::holds_alternative<Teach>(a) ||
         std::holds_alternative<Viewpoint>(a) || std::holds_alternative<Link>(a) ||
         std::holds_alternative<Recognize>(a) || std::holds_alternative<Navigate>(a) ||
         std::holds_alternative<WaitArrival>(a) || std::holds_alternative<Cancel>(a);
}

}  // namespace

Script parse_script(const std::string& text, const std::string& source) {
  Script s{source, {}};
  std::istringstream in(text);
  std::string raw;
  bool paused = false;
  for (int n = 1; std::getline(in, raw); ++n) {
    const std::string code = raw.substr(0, raw.find('#'));
    std::istringstream words(code);
    Args a;
    for (std::string w; words >> w;) a.push_back(w);
    if (a.empty()) continue;
    const Parser p{source, n};
    const auto verb = verbs().find(a[0]);
    if (verb == verbs().end()) p.fail("unknown action '" + a[0] + "'");
    script::Action action = verb->second(p, a);
    if (const auto* r = std::get_if<script::SetRate>(&action)) paused = r->rate == Rate::kPaused;
    if (paused && waits(action)) p.fail("'" + a[0] + "' waits for the robot, which is paused: set a rate first");
    s.lines.push_back({n, raw, std::move(action)});
  }
  return s;
}

Script load_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScriptError(path + ": cannot read the script");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_script(text.str(), path);
}

}  // namespace magellan::console
