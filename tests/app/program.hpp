// Running the `magellan` program as a user would: arguments in, exit code, standard output and
// standard error out, with a time limit (a run that spins for ever is a failure, not a hang
// of the test suite). MAGELLAN_PROGRAM is the built program's path (tests/CMakeLists.txt).
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/temp_dir.hpp"

namespace magellan::test {

struct ProgramRun {
  int exit_code = -1;      // -1 when killed by a signal or by the time limit
  bool timed_out = false;  // still running at the limit (then killed)
  int signal = 0;          // the signal that ended it, if one did
  double seconds = 0.0;    // wall time
  std::string out, err;
  std::string all() const { return out + err; }
};

// Starts magellan with args, its output going to out_path and err_path; returns its pid.
// unprivileged: as user and group 65534 (nobody) when the tests run as root, to whom every
// folder is writable.
inline pid_t start_magellan(const std::vector<std::string>& args, const std::string& out_path,
                            const std::string& err_path, bool unprivileged = false) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  if (unprivileged && ::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) _exit(125);
  const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (out < 0 || err < 0) _exit(126);
  ::dup2(out, STDOUT_FILENO);
  ::dup2(err, STDERR_FILENO);
  std::vector<char*> argv;
  std::string program = MAGELLAN_PROGRAM;
  argv.push_back(program.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(program.c_str(), argv.data());
  _exit(127);
}

inline std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs magellan to its end or to the time limit.
inline ProgramRun run_magellan(const std::vector<std::string>& args, double limit_s = 120.0,
                               bool unprivileged = false) {
  TempDir io;
  ::chmod(io.path().c_str(), 0777);  // an unprivileged program writes its output here
  const std::string out = io.file("stdout"), err = io.file("stderr");
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = start_magellan(args, out, err, unprivileged);
  ProgramRun r;
  int status = 0;
  for (;;) {
    if (::waitpid(pid, &status, WNOHANG) == pid) break;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.seconds > limit_s) {
      r.timed_out = true;
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    timespec ts{0, 5'000'000};
    ::nanosleep(&ts, nullptr);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = file_text(out);
  r.err = file_text(err);
  return r;
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// The smallest world worth teaching: one room, one viewpoint, two places and a link, no
// people; a teach takes three sweeps. Names are parameters so tests can make two different
// maps of it.
inline std::string tiny_world(const std::string& room = "shop", const std::string& a = "bench",
                              const std::string& b = "door") {
  return "name = \"tiny\"\n"
         "start = [1.5, 2.0, 0]\n"
         "tour = [[1.5, 2.0], [3.5, 2.0]]\n"
         "[[wall]]\npoints = [[0, 0], [5, 0], [5, 4], [0, 4]]\nclosed = true\n"
         "[[furniture]]\nname = \"crate\"\npose = [4.2, 3.3, 0]\nsize = [0.8, 0.6]\n"
         "[[room]]\nname = \"" + room + "\"\noutline = [[0, 0], [5, 0], [5, 4], [0, 4]]\n"
         "frame = [2.5, 2.0, 0]\n"
         "[[place]]\nname = \"" + a + "\"\nroom = \"" + room + "\"\npose = [1.5, 2.0, 0]\n"
         "[[place]]\nname = \"" + b + "\"\nroom = \"" + room + "\"\npose = [3.5, 1.5, 90]\n"
         "[[link]]\nfrom = \"" + a + "\"\nto = \"" + b + "\"\n"
         "[[viewpoint]]\nroom = \"" + room + "\"\npose = [2.5, 2.0, 0]\n";
}

}  // namespace magellan::test
