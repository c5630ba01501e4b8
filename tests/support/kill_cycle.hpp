// One cycle of a kill test: a writer runs in a child process, reporting each commit as a line
// on a pipe, and is killed with SIGKILL at a chosen moment -- after some reported commits and
// a delay -- so the kill lands anywhere in a transaction. What it reported comes back whole
// (a short write to a pipe is atomic).
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace magellan::test {

struct KillCycle {
  std::string reported;  // every line the writer wrote before it died
  int status = 0;        // waitpid status
  bool killed() const { return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL; }
};

// Writes s to the pipe; for the child (exits on failure rather than throwing into a fork).
inline void report_line(int fd, const std::string& s) {
  if (::write(fd, s.data(), s.size()) < 0) _exit(5);
}

// Runs writer(fd) in a child (it must never return), waits for wait_lines reported lines,
// then for delay_us microseconds, and kills it.
inline KillCycle kill_cycle(const std::function<void(int fd)>& writer, std::size_t wait_lines, long delay_us) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(fds[0]);
    writer(fds[1]);
    _exit(4);  // a writer that returns is a fault of the test
  }
  ::close(fds[1]);
  KillCycle c;
  char buf[4096];
  while (static_cast<std::size_t>(std::count(c.reported.begin(), c.reported.end(), '\n')) < wait_lines) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n <= 0) break;  // the writer died on its own: the caller sees it in status
    c.reported.append(buf, static_cast<std::size_t>(n));
  }
  timespec ts{delay_us / 1000000, (delay_us % 1000000) * 1000};
  ::nanosleep(&ts, nullptr);
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &c.status, 0);
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) c.reported.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  return c;
}

}  // namespace magellan::test
