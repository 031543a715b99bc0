// SPDX-License-Identifier: GPL-3.0-or-later
// Test support: where the test data lives, temporary folders, running the CLI.
#pragma once

#include <dcurves/format/document.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace dcurves::testing {

namespace fs = std::filesystem;

// The source tree (samples/, tests/golden/).
fs::path source_dir();
// ../shared/peer-samples/orzan2008 beside the checkout, or $DCURVES_PEER_SAMPLES.
// Empty path when absent (tests then GTEST_SKIP with a message).
fs::path peer_samples_dir();
// The opencv-doc example data fetched by scripts/setup ($DCURVES_DATA/opencv,
// default ~/.cache/dcurves/opencv). Empty when absent.
fs::path opencv_data_dir();
// A fresh, empty temporary folder for the current test.
fs::path temp_dir();
// Path of the dcurves CLI ($DCURVES_CLI or build/dcurves).
fs::path cli_path();
// Runs a shell command line; returns its exit status, stdout+stderr in *output.
int run_command(const std::string& command, std::string* output = nullptr);
// Runs this test program again in a child process, only the tests that
// `gtest_filter` names, with exactly the environment `env` ("NAME=value"
// each; nothing else inherited). Returns its exit status (-1 when it could
// not start or did not exit).
int run_self(const std::string& gtest_filter, const std::vector<std::string>& env);
// True when `program` is on PATH.
bool have_program(const std::string& program);
std::string read_text(const fs::path& p);
void write_text(const fs::path& p, const std::string& text);
// Shell-quotes one argument.
std::string quote(const std::string& s);
// Watchdog for code that once hung: runs f on its own thread and waits at
// most `limit`. If f has not returned by then the test process prints what
// hung and exits with status 1 at once (a hung thread cannot be stopped),
// so the test fails instead of blocking the suite.
void within(std::chrono::seconds limit, const std::string& what, const std::function<void()>& f);
// The shell prefix that runs a CLI command under a watchdog: `timeout S`
// (exit status 124 when it runs past S seconds).
std::string with_timeout(int seconds);

}  // namespace dcurves::testing
