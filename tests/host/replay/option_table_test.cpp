// The replay log's option table (host/replay/option_table.hpp): it leaves no field of the
// controller's options out, every path is unique, and every entry survives the table and
// `--set` on its own.
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <set>
#include <string>

#include "host/replay/option_table.hpp"

using namespace magellan;
using host::replay::FieldSpan;
using host::replay::option_layout;
using host::replay::option_table;
using host::replay::options_from;
using host::replay::set_option;

TEST_CASE("the option table covers every field of the controller's options", "[unit]") {
  std::vector<FieldSpan> spans = option_layout();
  REQUIRE(spans.size() == option_table({}).size());
  std::sort(spans.begin(), spans.end(), [](const FieldSpan& a, const FieldSpan& b) { return a.offset < b.offset; });
  // Between two fields in the table only padding may lie: fewer bytes than the widest
  // alignment (8). A field left out of the table -- a double, a nested options struct, or a
  // run of smaller fields of 8 bytes or more -- leaves a wider gap. (A lone bool or int left
  // out next to padding can hide; the round trip below then still catches a path typo.)
  std::size_t end = 0;
  for (const FieldSpan& s : spans) {
    INFO("field at byte " << s.offset << " after the previous field ended at byte " << end);
    CHECK(s.offset >= end);      // no field twice
    CHECK(s.offset - end < 8);   // nothing left out before it
    end = s.offset + s.size;
  }
  CHECK(sizeof(controller::core::ControllerOptions) - end < 8);
  std::set<std::string> paths;
  for (const auto& e : option_table({})) CHECK(paths.insert(e.path).second);
  CHECK(paths.count("navigation.network.success_gain") == 1);
  CHECK(paths.count("executive.relocalize_attempts") == 1);
  CHECK(paths.count("guard.stale_after_s") == 1);
  CHECK(paths.count("health.stuck_readings") == 1);
}

TEST_CASE("every option survives the table and --set on its own", "[unit]") {
  const auto defaults = option_table({});
  for (std::size_t i = 0; i < defaults.size(); ++i) {
    const hal::replay::OptionEntry& e = defaults[i];
    INFO(e.path);
    std::string value;
    if (e.type == hal::replay::OptionType::kBoolean) value = e.value != 0 ? "false" : "true";
    else if (e.type == hal::replay::OptionType::kReal) value = std::to_string(std::bit_cast<double>(e.value) + 0.25);
    else value = std::to_string(static_cast<std::int64_t>(e.value) + 1);
    controller::core::ControllerOptions o;
    set_option(o, e.path + "=" + value);
    const auto changed = option_table(o);
    REQUIRE(changed.size() == defaults.size());
    int differing = 0;
    for (std::size_t k = 0; k < changed.size(); ++k) differing += changed[k].value != defaults[k].value;
    CHECK(differing == 1);
    CHECK(changed[i].value != defaults[i].value);
    CHECK(option_table(options_from(changed))[i].value == changed[i].value);
  }
}
