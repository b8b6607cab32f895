// The fork isolator (isolate.hpp).
#include "mvnplan/core/isolate.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>

namespace mvnplan {
namespace {

using Clock = std::chrono::steady_clock;

IsolatedOutcome outcome(std::string status, std::string detail) {
  IsolatedOutcome r;
  r.status = std::move(status);
  r.detail = std::move(detail);
  return r;
}

void write_all(int fd, const std::string& data) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // the parent went away; nothing to do
    }
    done += static_cast<size_t>(n);
  }
}

// The child's message: 'R' and the payload, or 'E' and the exception's what().
[[noreturn]] void child_main(int fd, const std::function<std::string()>& work) {
  std::string text;
  try {
    text = work();
    text.insert(text.begin(), 'R');
  } catch (const std::exception& e) {
    text = "E";
    text.append(e.what());
  } catch (...) {
    text = "Eunknown exception";
  }
  write_all(fd, text);
  ::close(fd);
  std::fflush(nullptr);
  ::_exit(0);
}

std::string describe_signal(int sig) {
  const char* name = ::strsignal(sig);
  std::string s = "signal ";
  s.append(std::to_string(sig));
  s.append(" (");
  s.append(name ? name : "unknown");
  s.push_back(')');
  return s;
}

}  // namespace

IsolatedOutcome run_isolated(const std::function<std::string()>& work, double timeout_s) {
  if (!(timeout_s > 0)) throw std::invalid_argument("run_isolated: timeout_s must be positive");
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe2: ") + std::strerror(errno));
  std::fflush(nullptr);  // buffered output would otherwise be written twice
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(err));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(fds[1], work);
  }
  ::close(fds[1]);

  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  const auto remaining_ms = [&]() {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    return static_cast<int>(std::max<long long>(0, left));
  };
  std::string data;
  bool timed_out = false;
  char buffer[65536];
  for (;;) {
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, remaining_ms());
    if (ready < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (ready == 0) {
      timed_out = true;
      break;
    }
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      break;
    }
    if (n == 0) break;  // the child closed the pipe (done or dead)
    data.append(buffer, static_cast<size_t>(n));
  }
  ::close(fds[0]);

  // Reap the child; one that has not exited by the deadline is killed.
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, timed_out ? 0 : WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) return outcome("crashed", std::string("waitpid: ") + std::strerror(errno));
    if (remaining_ms() == 0) {  // closed its pipe but still running
      timed_out = true;
      ::kill(pid, SIGKILL);
      continue;  // now wait blocking
    }
    ::usleep(1000);
  }
  if (timed_out) return outcome("timeout", "killed after " + std::to_string(timeout_s) + " s");
  if (WIFSIGNALED(status)) return outcome("crashed", describe_signal(WTERMSIG(status)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return outcome("crashed", "exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1));
  }
  if (data.empty()) return outcome("crashed", "exited without a result");
  if (data[0] == 'E') return outcome("error", data.substr(1));
  IsolatedOutcome ok = outcome("ok", "");
  ok.payload = data.substr(1);
  return ok;
}

}  // namespace mvnplan
