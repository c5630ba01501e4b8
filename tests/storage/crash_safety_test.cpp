// Crash safety: a writer process is killed with SIGKILL at random moments while it commits
// taught grids and link outcomes. After every kill the database must open, pass db check, hold
// every transaction the writer reported as committed, and hold no transaction in part.
//
// Each transaction k writes one self-checking group: place g<k> with its grid, a rewrite of
// the room grid, the link g<k-1> -> g<k>, and outcome k of the link hub_a -> hub_b (tick k).
// Every value is a function of k, so the parent can tell exactly what must be there.
#include <catch2/catch.hpp>

#include <SQLiteCpp/Statement.h>
#include <algorithm>
#include <cstdio>
#include <fcntl.h>
#include <iostream>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "storage/checker.hpp"
#include "storage/database.hpp"
#include "storage/map_store.hpp"
#include "storage/network_store.hpp"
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

void write_line(int fd, const std::string& s) {
  // One write of a short line to a pipe is atomic: the parent sees all of it or none.
  if (::write(fd, s.data(), s.size()) < 0) _exit(5);
}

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
      write_line(fd, std::to_string(k) + "\n");
    }
  } catch (const std::exception& e) {
    write_line(fd, std::string("E ") + e.what() + "\n");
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
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      ::close(fds[0]);
      writer(path, fds[1]);
    }
    ::close(fds[1]);
    // The kill comes after 0, 1 or 2 reported commits and a random delay, so it lands in the
    // writer's start-up as well as anywhere in later transactions, however fast the build.
    const auto wait_commits = static_cast<std::size_t>(rng.below(3));
    const auto delay_us = static_cast<long>(rng.below(static_cast<std::uint64_t>(max_delay_us)));
    std::string out;
    char buf[4096];
    while (static_cast<std::size_t>(std::count(out.begin(), out.end(), '\n')) < wait_commits) {
      const ssize_t n = ::read(fds[0], buf, sizeof buf);
      if (n <= 0) break;  // the writer died on its own: reported below
      out.append(buf, static_cast<std::size_t>(n));
    }
    timespec ts{delay_us / 1000000, (delay_us % 1000000) * 1000};
    ::nanosleep(&ts, nullptr);
    ::kill(pid, SIGKILL);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
    ::close(fds[0]);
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

}  // namespace
}  // namespace magellan::storage
