// The atomic writer (atomic_file.hpp).
#include "mvnplan/core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <random>
#include <string>

#include "mvnplan/core/input_error.hpp"

namespace mvnplan {
namespace {

// The temporary file being written, so that SIGINT, SIGTERM or SIGHUP removes it before the
// process dies (only async-signal-safe calls in the handler). Outputs are written one at a
// time, so one slot is enough.
std::array<char, 4096> g_temp_name{};
std::atomic<bool> g_temp_active{false};

extern "C" void remove_temp_and_reraise(int sig) {
  if (g_temp_active.load()) ::unlink(g_temp_name.data());
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void install_cleanup_handlers() {
  static const bool installed = [] {
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction action {};
      action.sa_handler = remove_temp_and_reraise;
      sigemptyset(&action.sa_mask);
      struct sigaction previous {};
      // Leave a signal alone that the parent chose to ignore (nohup, a shell's background job).
      if (::sigaction(sig, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN) continue;
      ::sigaction(sig, &action, nullptr);
    }
    return true;
  }();
  (void)installed;
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& problem) {
  throw InputError(path.string(), "output", problem);
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  install_cleanup_handlers();
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::random_device seed;
  std::string name = ".";  // appended piece by piece: GCC 12 misreports '"." + string' (-Wrestrict)
  name.append(path.filename().string());
  name.append(".tmp");
  name.append(std::to_string(::getpid()));
  name.push_back('-');
  name.append(std::to_string(seed()));
  const std::string temp = (dir / name).string();
  if (temp.size() + 1 > g_temp_name.size()) fail(path, "cannot be written: the path is too long");

  // Registered before the file exists, so that a signal arriving just after open() finds it
  // (unlinking a name not created yet is harmless: O_EXCL makes the name ours alone).
  std::memcpy(g_temp_name.data(), temp.c_str(), temp.size() + 1);
  g_temp_active = true;
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int saved = errno;
    g_temp_active = false;
    fail(path, std::string("cannot be written: ") + std::strerror(saved));
  }
  const auto abandon = [&](const std::string& problem) {
    const int saved = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    g_temp_active = false;
    fail(path, problem + (saved != 0 ? std::string(": ") + std::strerror(saved) : std::string()));
  };
  const char* data = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) abandon("writing failed");
    data += n;
    left -= static_cast<size_t>(n);
  }
  // On disk before the rename, so a crash never leaves an empty file under the final name.
  errno = 0;
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) abandon("writing failed");
  if (::close(fd) != 0) {
    const int saved = errno;
    ::unlink(temp.c_str());
    g_temp_active = false;
    fail(path, std::string("writing failed: ") + std::strerror(saved));
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(temp.c_str());
    g_temp_active = false;
    fail(path, std::string("cannot be renamed into place: ") + std::strerror(saved));
  }
  g_temp_active = false;
}

}  // namespace mvnplan
