// Inputs that never end or never arrive: a FIFO, /dev/zero, a directory, a file beyond the
// stated size. Each is refused at once with a message naming the file, never read until
// memory runs out or waited on for ever; a binary file given as a map YAML is named as such,
// not echoed to the terminal.
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "hal/io/config_error.hpp"
#include "hal/io/map_server.hpp"
#include "hal/io/robot_config_file.hpp"
#include "hal/sim/floor_plan.hpp"
#include "hal/sim/world.hpp"
#include "tests/support/temp_dir.hpp"

namespace magellan::hal::io {
namespace {

// Runs load in a child process that may take at most 10 s and 2 GiB (a blocking read or an
// endless one must fail the test, not hang it or exhaust the machine) and returns the message
// of the ConfigError it threw, or a note of how else it ended.
std::string message_of(const std::function<void()>& load) {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(fds[0]);
    ::alarm(10);
#if !defined(__SANITIZE_ADDRESS__)  // the sanitizer's shadow memory would exceed any limit
    const rlimit memory{2ul << 30, 2ul << 30};
    ::setrlimit(RLIMIT_AS, &memory);
#endif
    std::string m = "(no error)";
    try {
      load();
    } catch (const ConfigError& e) {
      m = e.what();
    } catch (const std::exception& e) {
      m = std::string("(not a ConfigError) ") + e.what();
    }
    if (::write(fds[1], m.data(), m.size()) < 0) _exit(2);
    _exit(0);
  }
  ::close(fds[1]);
  std::string m;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) m.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return "(killed by signal " + std::to_string(WTERMSIG(status)) + ")";
  return m;
}

TEST_CASE("a FIFO, a device or a directory is refused at once as a world or robot file", "[unit]") {
  test::TempDir dir;
  const std::string fifo = dir.file("fifo.toml");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::filesystem::create_directory(dir.file("folder.toml"));
  const std::string m_fifo = message_of([&] { hal::sim::load_world(fifo); });
  CHECK_THAT(m_fifo, Catch::StartsWith(fifo + ": ") && Catch::Contains("FIFO") &&
                         Catch::Contains("only regular files"));
  CHECK_THAT(message_of([] { hal::sim::load_world("/dev/zero"); }),
             Catch::StartsWith("/dev/zero: ") && Catch::Contains("character device"));
  CHECK_THAT(message_of([&] { hal::sim::load_world(dir.file("folder.toml")); }),
             Catch::Contains("is a directory") && !Catch::Contains("missing key"));
  CHECK_THAT(message_of([&] { load_robot_config(fifo); }), Catch::Contains("FIFO"));
  CHECK_THAT(message_of([] { load_robot_config("/dev/zero"); }), Catch::Contains("character device"));
}

TEST_CASE("a world file beyond its size limit is refused without reading it", "[unit]") {
  test::TempDir dir;
  const std::string big = dir.file("big.toml");
  { std::ofstream(big) << "name = \"big\"\n"; }
  std::filesystem::resize_file(big, 17 * 1024 * 1024);  // sparse: no disk needed
  CHECK_THAT(message_of([&] { hal::sim::load_world(big); }),
             Catch::Contains("17 MiB") && Catch::Contains("at most 16 MiB"));
}

TEST_CASE("a floor plan whose YAML or image is endless or blocking is refused", "[unit]") {
  test::TempDir dir;
  const std::string fifo = dir.file("plan.pgm");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  { std::ofstream(dir.file("fifo.yaml")) << "image: plan.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"; }
  { std::ofstream(dir.file("zero.yaml")) << "resolution: 0.05\nimage: /dev/zero\norigin: [0, 0, 0]\n"; }
  const std::string m_fifo = message_of([&] { hal::sim::load_floor_plan(dir.file("fifo.yaml")); });
  CHECK_THAT(m_fifo, Catch::StartsWith(dir.file("fifo.yaml") + ":1: ") && Catch::Contains("FIFO"));
  const std::string m_zero = message_of([&] { hal::sim::load_floor_plan(dir.file("zero.yaml")); });
  CHECK_THAT(m_zero, Catch::StartsWith(dir.file("zero.yaml") + ":2: ") && Catch::Contains("character device"));
  CHECK_THAT(message_of([] { hal::sim::load_floor_plan("/dev/zero"); }), Catch::Contains("character device"));
}

TEST_CASE("a binary file given as a map YAML is named as such, its bytes not echoed", "[unit]") {
  std::string pgm = "P5\n4 2\n255\n";
  for (int i = 0; i < 8; ++i) pgm.push_back(static_cast<char>(i * 30));
  try {
    parse_map_yaml(pgm, "map.yaml");
    FAIL("a PGM parsed as a YAML");
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Catch::Contains("not a text file"));
    for (const char c : m) CHECK(static_cast<unsigned char>(c) >= 0x20);
  }
  // A stray control byte in an otherwise textual line is shown escaped.
  try {
    parse_map_yaml("image: a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode\x1b[31m: x\n", "m.yaml");
    FAIL("accepted");
  } catch (const ConfigError& e) {
    for (const char c : std::string(e.what())) CHECK(static_cast<unsigned char>(c) >= 0x20);
  }
}

}  // namespace
}  // namespace magellan::hal::io
