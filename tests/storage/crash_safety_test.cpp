// Crash safety: a writer process is killed with SIGKILL at random moments while it commits.
// After every kill the database must open, pass db check, hold every transaction the writer
// reported as committed, and hold no transaction in part.
//
// First the stores themselves: each transaction k writes one self-checking group: place g<k>
// with its grid, a rewrite of the room grid, the link g<k-1> -> g<k>, and outcome k of the link
// hub_a -> hub_b (tick k). Every value is a function of k, so the parent can tell exactly what
// must be there. Then the two writes that replace what a map holds: `teach --replace` swapping
// a whole map, and `localize --adapt on` writing adapted room grids back. Killed at any moment,
// the file holds the old map or the new one, whole: db check passes and the map loads.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <SQLiteCpp/Statement.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>

#include "host/map_database.hpp"
#include <fcntl.h>
#include "storage/checker.hpp"
#include "storage/controller_map.hpp"
#include "storage/database.hpp"
#include "storage/map_store.hpp"
#include "storage/network_store.hpp"
#include "tests/support/kill_cycle.hpp"
#include "tests/support/map_fixtures.hpp"
#include "tests/support/storage_test_util.hpp"

namespace magellan::storage {
namespace {

constexpr const char* kRoom = "crash_room";

std::string group_place(std::int64_t k) {
  std::string name = "g";  // (appending sidesteps a false -Wrestrict of GCC 12 on "g" + string)
  name += std::to_string(k);
  return name;
}
GridRecord room_grid(std::int64_t k) {
  return test::sample_grid("room", 128, 128, 7000 + static_cast<std::uint64_t>(k));
}
PlaceRecord place(std::int64_t k) {
  return {group_place(k), kRoom, {0.01 * static_cast<double>(k), -0.02 * static_cast<double>(k), 0.0},
          test::sample_grid("place", 16, 16, static_cast<std::uint64_t>(k))};
}
LinkOutcome outcome(std::int64_t k) { return k % 3 == 0 ? LinkOutcome::kFailure : LinkOutcome::kSuccess; }
double confidence(std::int64_t k) { return k == 0 ? 1.0 : 0.05 + 0.01 * static_cast<double>((k * 37) % 95); }

using magellan::test::report_line;

// The writer child. Free of Catch2: it only touches the storage library and the pipe.
[[noreturn]] void writer(const std::string& path, int fd) {
  try {
    Database db(path, OpenMode::kReadWrite);
    MapStore maps(db);
    NetworkStore net(db);
    if (!maps.read_room(kRoom)) {  // the first start, or every start killed before this commit
      Batch setup(db);
      maps.write_room({kRoom, "", room_grid(0)});
      maps.write_place({"hub_a", kRoom, {}, test::sample_grid("place", 16, 16, 900001)});
      maps.write_place({"hub_b", kRoom, {}, test::sample_grid("place", 16, 16, 900002)});
      net.upsert_link({"hub_a", "hub_b", 1.0, 0, 0});
      setup.commit();
    }
    SQLite::Statement last(db.sql(), "SELECT COALESCE(max(tick), 0) FROM link_events");
    last.executeStep();
    std::int64_t k = last.getColumn(0).getInt64() + 1;
    last.reset();
    for (;; ++k) {
      Batch batch(db);
      maps.write_place(place(k));
      maps.write_room({kRoom, "", room_grid(k)});
      net.upsert_link({k == 1 ? "hub_b" : group_place(k - 1), group_place(k), 0.5, 0, 0});
      net.apply_outcome(0, k, "hub_a", "hub_b", outcome(k), confidence(k));
      batch.commit();
      report_line(fd, std::to_string(k) + "\n");
    }
  } catch (const std::exception& e) {
    report_line(fd, std::string("E ") + e.what() + "\n");
    _exit(3);
  }
}

struct KillStats {
  int cycles = 0;
  std::int64_t reported = 0;          // highest transaction the writer reported committed
  std::int64_t verified = 0;          // groups whose full contents were compared
  int committed_unreported = 0;       // kills between a commit and its report
  int cycles_without_commit = 0;      // kills before a start reported any commit
};

// Checks the database after a kill against everything reported so far.
void verify(const std::string& path, KillStats& s) {
  const CheckReport report = check_database(path);
  if (s.reported == 0 && !report.ok()) {
    // Killed before the schema was committed: the file may be missing, empty or bare, but
    // no more than that (the next writer must be able to start on it).
    for (const std::string& f : report.faults) {
      INFO(f);
      CHECK((f.find("no such file") != std::string::npos ||
             f.find("empty file") != std::string::npos ||
             f.find("no magellan schema (user_version 0, no tables)") != std::string::npos));
    }
    return;
  }
  for (const std::string& f : report.faults) UNSCOPED_INFO(f);
  REQUIRE(report.ok());

  Database db(path, OpenMode::kReadOnly);
  MapStore maps(db);
  NetworkStore net(db);
  const auto room = maps.read_room(kRoom);
  if (!room) {
    REQUIRE(s.reported == 0);
    REQUIRE(maps.place_names().empty());
    return;
  }
  const std::vector<LinkEvent> h = net.history("hub_a", "hub_b");
  const auto K = static_cast<std::int64_t>(h.size());
  // What must be there: every group reported committed and every group found before.
  const std::int64_t known = std::max(s.reported, s.verified);
  INFO("reported " << s.reported << ", found before " << s.verified << ", found now " << K);
  REQUIRE(K >= known);      // nothing committed is lost
  REQUIRE(K <= known + 1);  // at most the one the kill cut off between commit and report
  if (K == known + 1) ++s.committed_unreported;
  for (std::int64_t i = 0; i < K; ++i) {
    const LinkEvent& e = h[static_cast<std::size_t>(i)];
    REQUIRE(e.tick == i + 1);
    REQUIRE(e.outcome == outcome(i + 1));
    REQUIRE(e.before == confidence(i));
    REQUIRE(e.after == confidence(i + 1));
  }
  // Every other part of each group is there, and no part of group K + 1.
  const auto hub = net.read_link("hub_a", "hub_b");
  REQUIRE(hub);
  REQUIRE(hub->successes + hub->failures == K);
  REQUIRE(hub->confidence == confidence(K));
  REQUIRE(maps.place_names().size() == static_cast<std::size_t>(K) + 2);
  REQUIRE_FALSE(maps.read_place(group_place(K + 1)));
  REQUIRE(net.read_links().size() == static_cast<std::size_t>(K) + 1);
  REQUIRE(room->grid == room_grid(K));
  for (std::int64_t k = s.verified + 1; k <= K; ++k) {
    REQUIRE(maps.read_place(group_place(k)) == place(k));
    REQUIRE(net.read_link(k == 1 ? "hub_b" : group_place(k - 1), group_place(k)));
  }
  s.verified = K;
}

KillStats run_kill_cycles(int cycles, std::uint64_t seed, int max_delay_us) {
  test::TempDir dir;
  const std::string path = dir.file("crash.db");
  hal::Rng rng(seed);
  KillStats s;
  for (int cycle = 0; cycle < cycles; ++cycle) {
    // The kill comes after 0, 1 or 2 reported commits and a random delay, so it lands in the
    // writer's start-up as well as anywhere in later transactions, however fast the build.
    const auto wait_commits = static_cast<std::size_t>(rng.below(3));
    const auto delay_us = static_cast<long>(rng.below(static_cast<std::uint64_t>(max_delay_us)));
    const magellan::test::KillCycle kc =
        magellan::test::kill_cycle([&](int fd) { writer(path, fd); }, wait_commits, delay_us);
    const std::string& out = kc.reported;
    const int status = kc.status;
    INFO("cycle " << cycle << ", delay " << delay_us << " us, writer said: " << out);
    REQUIRE(out.find('E') == std::string::npos);
    REQUIRE(WIFSIGNALED(status));
    REQUIRE(WTERMSIG(status) == SIGKILL);
    std::int64_t last = 0;
    for (std::size_t pos = 0; pos < out.size();) {
      const std::size_t end = out.find('\n', pos);
      REQUIRE(end != std::string::npos);  // every line arrives whole
      const std::int64_t k = std::stoll(out.substr(pos, end - pos));
      REQUIRE(k > std::max({last, s.reported, s.verified}));  // each start continues the file
      last = k;
      pos = end + 1;
    }
    if (last == 0) ++s.cycles_without_commit;
    s.reported = std::max(s.reported, last);
    verify(path, s);
    ++s.cycles;
  }
  return s;
}

void print(const char* name, const KillStats& s) {
  std::cout << name << ": " << s.cycles << " kill cycles, " << s.reported
            << " transactions reported committed, " << s.verified << " found, "
            << s.committed_unreported << " committed but killed before reporting, "
            << s.cycles_without_commit << " kills before a start reported its first commit\n";
}

TEST_CASE("a writer killed 200 times loses no committed transaction and leaves none in part",
          "[integration]") {
  const KillStats s = run_kill_cycles(200, 20240501, 60000);
  print("crash safety", s);
  CHECK(s.cycles == 200);
  CHECK(s.reported > 0);  // the writer made progress between kills
}

TEST_CASE("a writer killed 1000 times loses no committed transaction and leaves none in part",
          "[slow]") {
  const KillStats s = run_kill_cycles(1000, 19960101, 100000);
  print("crash safety (slow)", s);
  CHECK(s.cycles == 1000);
  CHECK(s.reported > 0);
}

// --- Swapping the map: old or new, whole ---------------------------------------------------

const host::RunInfo kSwapRun{"synthetic", 1, "crash test"};

// Version v of the adapted room grids over the synthetic map of version 0 (v = 0: as taught).
storage::MapRecord adapted_map(storage::MapRecord m, int v) {
  if (v == 0) return m;
  for (RoomRecord& r : m.rooms)
    r.grid.cells = magellan::test::controller_cells(90000 + 1000 * static_cast<std::uint64_t>(v) +
                                                    static_cast<unsigned char>(r.name[0]));
  return m;
}

// The replacing writer: versions from, from + 1, ... by the code path of `teach --replace`.
[[noreturn]] void replace_writer(const std::string& path, int fd, int from) {
  try {
    for (int v = from;; ++v) {
      const auto ctl = magellan::test::controller_with(magellan::test::synthetic_map(v),
                                                       magellan::test::synthetic_links(v));
      host::TeachingWriter writer(path, true, kSwapRun);
      writer.finish(*ctl);
      report_line(fd, std::to_string(v) + "\n");
    }
  } catch (const std::exception& e) {
    report_line(fd, std::string("E ") + e.what() + "\n");
    _exit(3);
  }
}

// The adapting writer: loads the stored map as `localize` does, takes room grids of version
// from, from + 1, ... as what adaptation made of them, and writes them back.
[[noreturn]] void adapt_writer(const std::string& path, int fd, int from) {
  try {
    for (int v = from;; ++v) {
      const auto loaded = magellan::test::new_controller();
      std::int64_t generation = 0;
      if (!host::load_taught_map(path, {}, *loaded, &generation)) throw std::runtime_error("no map");
      const storage::MapRecord m = adapted_map(storage::to_record(loaded->map()), v);
      const auto adapted = magellan::test::controller_with(m, storage::links_of(loaded->map()));
      host::save_room_grids(path, kSwapRun, *adapted, generation);
      report_line(fd, std::to_string(v) + "\n");
    }
  } catch (const std::exception& e) {
    report_line(fd, std::string("E ") + e.what() + "\n");
    _exit(3);
  }
}

// What the file holds, row for row, after checking that db check passes it and that it loads.
std::string loaded_fingerprint(const std::string& path) {
  const CheckReport report = check_database(path);
  for (const std::string& f : report.faults) UNSCOPED_INFO(f);
  REQUIRE(report.ok());
  const auto ctl = magellan::test::new_controller();
  REQUIRE(host::load_taught_map(path, {}, *ctl));
  Database db(path, OpenMode::kReadOnly);
  return magellan::test::fingerprint(MapStore(db).read_all(), NetworkStore(db).read_links());
}

struct SwapStats {
  int cycles = 0;
  int old_map = 0;     // the kill cut the write in progress off: the map before it, whole
  int new_map = 0;     // the write in progress had committed: the map after it, whole
  int reported = 0;    // writes the writers reported committed, over all cycles
};

// Kills writer(path, fd, next version) `cycles` times; after each kill the file must hold the
// last version reported (or, before any, the one there before) or the one after it.
SwapStats run_swap_cycles(int cycles, std::uint64_t seed, int max_delay_us,
                          const std::function<void(const std::string&, int, int)>& writer,
                          const std::function<std::string(int)>& expected) {
  magellan::test::TempDir dir;
  const std::string path = dir.file("swap.db");
  host::save_taught_map(path, false, kSwapRun,
                        *magellan::test::controller_with(magellan::test::synthetic_map(0),
                                                         magellan::test::synthetic_links(0)));
  std::map<int, std::string> want;
  auto fingerprint_of = [&](int v) -> const std::string& {
    if (!want.count(v)) want[v] = expected(v);
    return want[v];
  };
  hal::Rng rng(seed);
  SwapStats s;
  int in_file = 0;
  for (; s.cycles < cycles; ++s.cycles) {
    const auto wait = static_cast<std::size_t>(rng.below(2));
    const auto delay_us = static_cast<long>(rng.below(static_cast<std::uint64_t>(max_delay_us)));
    const magellan::test::KillCycle kc =
        magellan::test::kill_cycle([&](int fd) { writer(path, fd, in_file + 1); }, wait, delay_us);
    INFO("cycle " << s.cycles << ", delay " << delay_us << " us, writer said: " << kc.reported);
    REQUIRE(kc.reported.find('E') == std::string::npos);
    REQUIRE(kc.killed());
    int last = in_file;
    for (std::size_t pos = 0; pos < kc.reported.size(); pos = kc.reported.find('\n', pos) + 1) {
      REQUIRE(std::stoi(kc.reported.substr(pos)) == last + 1);  // versions in order, none lost
      ++last;
      ++s.reported;
    }
    const std::string now = loaded_fingerprint(path);
    if (now == fingerprint_of(last)) {
      ++s.old_map;
      in_file = last;
    } else {
      REQUIRE(now == fingerprint_of(last + 1));  // anything else is a map in part
      ++s.new_map;
      in_file = last + 1;
    }
  }
  return s;
}

SwapStats replace_cycles(int cycles, std::uint64_t seed) {
  return run_swap_cycles(cycles, seed, 40000, replace_writer, [](int v) {
    return magellan::test::stored_fingerprint(*magellan::test::controller_with(
        magellan::test::synthetic_map(v), magellan::test::synthetic_links(v)));
  });
}

SwapStats adapt_cycles(int cycles, std::uint64_t seed) {
  return run_swap_cycles(cycles, seed, 60000, adapt_writer, [](int v) {
    // The taught map as stored, with the room grids of version v.
    const auto taught = magellan::test::controller_with(magellan::test::synthetic_map(0),
                                                        magellan::test::synthetic_links(0));
    return magellan::test::fingerprint(adapted_map(storage::to_record(taught->map()), v),
                                       storage::links_of(taught->map()));
  });
}

void print(const char* name, const SwapStats& s) {
  std::cout << name << ": " << s.cycles << " kills, " << s.old_map << " left the old map, " << s.new_map
            << " the new one, every one whole, passing db check and loading; " << s.reported
            << " writes reported committed\n";
}

TEST_CASE("teach --replace killed 200 times leaves the old map or the new one, whole", "[integration]") {
  const SwapStats s = replace_cycles(200, 1515);
  print("replace", s);
  CHECK(s.cycles == 200);
  CHECK(s.old_map > 0);
  CHECK(s.reported > 0);
}

TEST_CASE("teach --replace killed 1000 times leaves the old map or the new one, whole", "[slow]") {
  const SwapStats s = replace_cycles(1000, 15151515);
  print("replace (slow)", s);
  CHECK(s.cycles == 1000);
  CHECK(s.new_map > 0);
}

TEST_CASE("an adapted map's write-back killed 200 times leaves the old grids or the new, whole",
          "[integration]") {
  const SwapStats s = adapt_cycles(200, 4242);
  print("adapt write-back", s);
  CHECK(s.cycles == 200);
  CHECK(s.old_map > 0);
  CHECK(s.reported > 0);
}

TEST_CASE("an adapted map's write-back killed 1000 times leaves the old grids or the new, whole",
          "[slow]") {
  const SwapStats s = adapt_cycles(1000, 42424242);
  print("adapt write-back (slow)", s);
  CHECK(s.cycles == 1000);
  CHECK(s.new_map > 0);
}

}  // namespace
}  // namespace magellan::storage
