// The malformed-input corpus (tests/corpus/manifest.txt): every case runs the built
// `mvnplan` and must exit with status 2, print exactly one line on stderr (the expected
// one), and leave its output folder empty (no output file, no temporary file).
#include <gtest/gtest.h>

#include "../common/files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace mvnplan::testing_files;
const std::string kCorpus = MVNPLAN_SOURCE_DIR "/tests/corpus";
const std::string kData = MVNPLAN_SOURCE_DIR "/data";
constexpr auto kTimeLimit = std::chrono::seconds(120);

struct Case {
  std::string name;
  std::string run;       // arguments, with {C}, {D} and {O} (may be empty: no arguments)
  bool has_run = false;
  std::string expected;  // the stderr line without its newline
  bool pattern = false;  // expected is an ECMAScript regex matching the whole line
  int line = 0;          // in the manifest
};

// A literal for an ECMAScript regular expression.
std::string regex_literal(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (std::string(".^$|?*+()[]{}\\/").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

// {C}, {D} and {O} replaced by their folders (as regex literals when `for_regex`).
std::string substitute(std::string s, const std::string& out_dir, bool for_regex = false) {
  const auto literal = [&](const std::string& v) { return for_regex ? regex_literal(v) : v; };
  const std::pair<std::string, std::string> keys[] = {
      {"{C}", literal(kCorpus)}, {"{D}", literal(kData)}, {"{O}", literal(out_dir)}};
  for (const auto& [key, value] : keys) {
    for (size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size())) {
      s.replace(at, key.size(), value);
    }
  }
  return s;
}

std::vector<Case> load_manifest() {
  std::ifstream in(kCorpus + "/manifest.txt");
  std::vector<Case> cases;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    const auto space = line.find(' ');
    const std::string key = line.substr(0, space);
    const std::string value = space == std::string::npos ? std::string() : line.substr(space + 1);
    if (key == "case") {
      cases.push_back({value, "", false, "", false, number});
    } else if (!cases.empty() && key == "run") {
      cases.back().run = value;
      cases.back().has_run = true;
    } else if (!cases.empty() && (key == "err" || key == "err~")) {
      cases.back().expected = value;
      cases.back().pattern = key == "err~";
    } else {
      cases.push_back({"manifest_line_" + std::to_string(number), "", false, "unparsable manifest line: " + line, false,
                       number});
    }
  }
  return cases;
}

// Splits on spaces; '...' groups an argument that holds spaces (no other quoting).
std::vector<std::string> split_args(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false, any = false;
  for (const char c : s) {
    if (c == '\'') {
      quoted = !quoted;
      any = true;
    } else if (c == ' ' && !quoted) {
      if (any) out.push_back(cur);
      cur.clear();
      any = false;
    } else {
      cur += c;
      any = true;
    }
  }
  if (any) out.push_back(cur);
  return out;
}

struct Outcome {
  int status = -1;  // exit status, or 128 + signal
  bool timed_out = false;
  std::string err;
};

Outcome run_program(const std::vector<std::string>& args, const fs::path& work) {
  const fs::path err_file = work / "stderr.txt", out_file = work / "stdout.txt";
  std::vector<char*> argv;
  std::vector<std::string> storage = args;
  storage.insert(storage.begin(), kBinary);
  for (auto& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) ::_exit(126);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::execv(kBinary.c_str(), argv.data());
    ::_exit(127);
  }
  Outcome r;
  int raw = 0;
  const auto deadline = std::chrono::steady_clock::now() + kTimeLimit;
  while (::waitpid(pid, &raw, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &raw, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  r.err = slurp(err_file);
  return r;
}

class Corpus : public testing::TestWithParam<Case> {};

TEST_P(Corpus, ExitTwoOneLineNoOutput) {
  const Case& c = GetParam();
  SCOPED_TRACE("tests/corpus/manifest.txt line " + std::to_string(c.line) + ": " + c.name);
  ASSERT_TRUE(c.has_run) << "case without a run line";
  ASSERT_FALSE(c.expected.empty()) << "case without an err line";
  const fs::path work = fs::temp_directory_path() / ("mvnplan-corpus-" + std::to_string(::getpid()) + "-" + c.name);
  const fs::path out_dir = work / "out";
  fs::remove_all(work);
  fs::create_directories(out_dir);
  const Outcome r = run_program(split_args(substitute(c.run, out_dir.string())), work);
  EXPECT_FALSE(r.timed_out) << "no answer within the time limit";
  EXPECT_EQ(r.status, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n') << r.err;
  const std::string line = r.err.substr(0, r.err.size() - (r.err.back() == '\n' ? 1 : 0));
  EXPECT_EQ(line.find('\n'), std::string::npos) << "more than one line on stderr:\n" << r.err;
  EXPECT_EQ(line.find('\r'), std::string::npos) << r.err;
  const std::string expected = substitute(c.expected, out_dir.string(), c.pattern);
  if (c.pattern) {
    EXPECT_TRUE(std::regex_match(line, std::regex(expected))) << "stderr:   " << line << "\npattern:  " << expected;
  } else {
    EXPECT_EQ(line, expected);
  }
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(out_dir)) left.push_back(e.path().string());
  EXPECT_TRUE(left.empty()) << "files left in the output folder, first: " << (left.empty() ? "" : left.front());
  fs::remove_all(work);
}

std::string case_name(const testing::TestParamInfo<Case>& info) {
  std::string n = info.param.name;
  for (char& ch : n) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return n;
}

INSTANTIATE_TEST_SUITE_P(Manifest, Corpus, testing::ValuesIn(load_manifest()), case_name);

// True when some other file in `dir` (a YAML map) names `file_name`.
bool slurp_dir_mentions(const fs::path& dir, const std::string& file_name) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename() != file_name && slurp(e.path()).find(file_name) != std::string::npos) return true;
  }
  return false;
}

// The manifest itself: enough cases, unique names, every corpus file used by some case.
TEST(CorpusManifest, CoversEveryFileAndHasUniqueNames) {
  const auto cases = load_manifest();
  EXPECT_GE(cases.size(), 60U);
  std::set<std::string> names;
  std::string all_runs;
  for (const auto& c : cases) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate case name " << c.name;
    all_runs += c.run + "\n";
  }
  for (const auto& e : fs::recursive_directory_iterator(kCorpus)) {
    if (!e.is_regular_file() || e.path().filename() == "manifest.txt" || e.path().filename() == "README.md") continue;
    const std::string rel = fs::relative(e.path(), kCorpus).string();
    // Images are named by the YAML files that use them; fuzz regression inputs have their own runner.
    if (rel.rfind("fuzz/", 0) == 0) continue;
    const std::string stem = e.path().filename().string();
    const bool used = all_runs.find("{C}/" + rel) != std::string::npos ||
                      slurp_dir_mentions(e.path().parent_path(), stem);
    EXPECT_TRUE(used) << rel << " is used by no case";
  }
}

}  // namespace
