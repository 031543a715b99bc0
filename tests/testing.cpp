// SPDX-License-Identifier: GPL-3.0-or-later
#include "testing.h"

#include <gtest/gtest.h>

#include <array>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <thread>
#include <fstream>
#include <sstream>
#include <spawn.h>
#include <sys/wait.h>

namespace dcurves::testing {

fs::path source_dir() { return fs::path(DCURVES_SOURCE_DIR); }

fs::path peer_samples_dir() {
  if (const char* e = std::getenv("DCURVES_PEER_SAMPLES")) {
    fs::path p(e);
    return fs::exists(p) ? p : fs::path();
  }
  fs::path p = source_dir().parent_path() / "shared" / "peer-samples" / "orzan2008";
  return fs::exists(p) ? p : fs::path();
}

fs::path opencv_data_dir() {
  fs::path base;
  if (const char* e = std::getenv("DCURVES_DATA")) base = e;
  else if (const char* h = std::getenv("HOME")) base = fs::path(h) / ".cache" / "dcurves";
  fs::path p = base / "opencv";
  return fs::exists(p / ".complete") ? p : fs::path();
}

fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "dcurves";
  for (char& c : name)
    if (c == '/') c = '_';
  fs::path p = fs::temp_directory_path() / ("dcurves-test-" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

int run_self(const std::string& gtest_filter, const std::vector<std::string>& env) {
  std::string a0 = "/proc/self/exe", a1 = "--gtest_filter=" + gtest_filter;
  char* argv[] = {a0.data(), a1.data(), nullptr};
  std::vector<std::string> e = env;
  std::vector<char*> envp;
  for (std::string& v : e) envp.push_back(v.data());
  envp.push_back(nullptr);
  pid_t pid;
  if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv, envp.data()) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

fs::path cli_path() {
  if (const char* e = std::getenv("DCURVES_CLI")) return fs::absolute(fs::path(e));  // tests change folders
  return fs::path(DCURVES_BINARY_DIR) / "dcurves";
}

int run_command(const std::string& command, std::string* output) {
  std::string cmd = command + " 2>&1";
  FILE* f = ::popen(cmd.c_str(), "r");
  if (!f) return -1;
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) out.append(buf.data(), n);
  int st = ::pclose(f);
  if (output) *output = out;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

bool have_program(const std::string& program) {
  return run_command("command -v " + quote(program) + " >/dev/null") == 0;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string quote(const std::string& s) {
  std::string r = "'";
  for (char c : s) {
    if (c == '\'') r += "'\\''";
    else r += c;
  }
  return r + "'";
}

void within(std::chrono::seconds limit, const std::string& what, const std::function<void()>& f) {
  struct State {
    std::mutex m;
    std::condition_variable cv;
    bool done = false;
  };
  auto st = std::make_shared<State>();
  std::thread t([st, &f] {
    f();
    std::lock_guard<std::mutex> lock(st->m);
    st->done = true;
    st->cv.notify_all();
  });
  std::unique_lock<std::mutex> lock(st->m);
  if (!st->cv.wait_for(lock, limit, [&] { return st->done; })) {
    std::fprintf(stderr, "watchdog: %s did not finish within %lld s\n", what.c_str(),
                 static_cast<long long>(limit.count()));
    std::fflush(stderr);
    std::_Exit(1);
  }
  lock.unlock();
  t.join();
}

std::string with_timeout(int seconds) { return "timeout " + std::to_string(seconds) + " "; }

}  // namespace dcurves::testing
