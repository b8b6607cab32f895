// The atomic writer (core/src/atomic_file.cpp): a file appears whole under its name or not at all,
// and no temporary file is left behind.
#include <gtest/gtest.h>

#include "../common/files.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mvnplan/geometry/error.hpp"
#include "output.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mvnplan::testing_files;
using mvnplan::app::write_file_atomically;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mvnplan-output-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> entries(const fs::path& d) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(d)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(AtomicOutput, WritesWholeFileAndLeavesNoTemporary) {
  const fs::path d = fresh_dir("whole");
  std::string big(3 << 20, 'x');
  for (size_t k = 0; k < big.size(); k += 4096) big[k] = static_cast<char>('a' + k % 26);
  write_file_atomically(d / "out.json", big);
  EXPECT_EQ(slurp(d / "out.json"), big);
  write_file_atomically(d / "out.json", "replaced\n");
  EXPECT_EQ(slurp(d / "out.json"), "replaced\n");
  EXPECT_EQ(entries(d), std::vector<std::string>{"out.json"});
  fs::remove_all(d);
}

TEST(AtomicOutput, FailureNamesTheFileAndLeavesNothing) {
  const fs::path d = fresh_dir("fail");
  try {
    write_file_atomically(d / "missing" / "out.json", "x");
    FAIL() << "no error";
  } catch (const mvnplan::geometry::InputError& e) {
    EXPECT_EQ(e.source(), (d / "missing" / "out.json").string());
    EXPECT_EQ(e.place(), "output");
    EXPECT_NE(e.problem().find("cannot be written"), std::string::npos) << e.what();
  }
  // A directory in the way of the rename: the old directory stays, no temporary is left.
  fs::create_directories(d / "taken" / "inner");
  EXPECT_THROW(write_file_atomically(d / "taken", "x"), mvnplan::geometry::InputError);
  EXPECT_TRUE(fs::is_directory(d / "taken"));
  EXPECT_EQ(entries(d), std::vector<std::string>{"taken"});
  fs::remove_all(d);
}

TEST(AtomicOutput, ReadOnlyFolderIsRefusedCleanly) {
  if (::geteuid() == 0) GTEST_SKIP() << "root may write into a read-only folder";
  const fs::path d = fresh_dir("ro");
  fs::permissions(d, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(write_file_atomically(d / "out.json", "x"), mvnplan::geometry::InputError);
  fs::permissions(d, fs::perms::owner_all);
  EXPECT_TRUE(entries(d).empty());
  fs::remove_all(d);
}

// SIGTERM while the temporary file is open: the handler removes it, the target never appears.
TEST(AtomicOutput, SignalDuringWriteLeavesNoFile) {
  const fs::path d = fresh_dir("signal");
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Raise SIGTERM from a timer 2 ms into writing 256 MiB (which takes longer than that).
    const std::string huge(std::size_t{256} << 20, 'y');
    std::signal(SIGALRM, [](int) { std::raise(SIGTERM); });
    ::ualarm(2000, 0);
    write_file_atomically(d / "out.bin", huge);
    ::_exit(0);
  }
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  if (WIFEXITED(raw) && WEXITSTATUS(raw) == 0) {
    // The write finished before the timer: then the file must be whole.
    EXPECT_EQ(fs::file_size(d / "out.bin"), std::uintmax_t{256} << 20);
    fs::remove(d / "out.bin");
  } else {
    EXPECT_TRUE(WIFSIGNALED(raw) && WTERMSIG(raw) == SIGTERM) << raw;
  }
  EXPECT_TRUE(entries(d).empty()) << "left: " << (entries(d).empty() ? "" : entries(d).front());
  fs::remove_all(d);
}

}  // namespace
