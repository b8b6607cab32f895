#include "process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace mvnplan::harness::detail {
namespace {

double status_field_mib(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const size_t n = std::strlen(key);
  while (std::getline(in, line)) {
    if (line.compare(0, n, key) == 0) return std::stod(line.substr(n)) / 1024.0;  // kB
  }
  return std::nan("");
}

void write_all(int fd, const std::string& data) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t k = ::write(fd, data.data() + done, data.size() - done);
    if (k < 0) {
      if (errno == EINTR) continue;
      return;
    }
    done += static_cast<size_t>(k);
  }
}

}  // namespace

double rss_mib() { return status_field_mib("VmRSS:"); }
double peak_rss_mib() { return status_field_mib("VmHWM:"); }

bool reset_peak_rss() {
  std::ofstream out("/proc/self/clear_refs");
  if (!out) return false;
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

ChildOutcome run_in_child(const std::function<std::string()>& work, double timeout_s) {
  using Clock = std::chrono::steady_clock;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe2: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(err));
  }
  if (pid == 0) {
    ::close(fds[0]);
    std::string text;
    try {
      text = work();
      text.insert(text.begin(), 'R');
    } catch (const std::exception& e) {
      text = std::string("E") + e.what();
    } catch (...) {
      text = "Eunknown exception";
    }
    write_all(fds[1], text);
    ::close(fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  std::string data;
  bool timed_out = false;
  char buffer[65536];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::max<long long>(0, left)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      timed_out = ready == 0;
      break;
    }
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n <= 0) break;
    data.append(buffer, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ChildOutcome out;
  if (timed_out) {
    out.status = "timeout";
    out.detail = "killed after " + std::to_string(timeout_s) + " s";
  } else if (WIFSIGNALED(status)) {
    const char* name = ::strsignal(WTERMSIG(status));
    out.status = "crashed";
    out.detail = "signal " + std::to_string(WTERMSIG(status)) + " (" + (name ? name : "unknown") + ")";
  } else if (data.empty()) {
    out.status = "crashed";
    out.detail = "exited without a result";
  } else if (data[0] == 'E') {
    out.status = "error";
    out.detail = data.substr(1);
  } else {
    out.status = "ok";
    out.payload = data.substr(1);
  }
  return out;
}

}  // namespace mvnplan::harness::detail
