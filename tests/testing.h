// SPDX-License-Identifier: GPL-3.0-or-later
// Test support: where the test data lives, temporary folders, running the CLI.
#pragma once

#include <dcurves/format/document.h>

#include <filesystem>
#include <string>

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
// True when `program` is on PATH.
bool have_program(const std::string& program);
std::string read_text(const fs::path& p);
void write_text(const fs::path& p, const std::string& text);
// Shell-quotes one argument.
std::string quote(const std::string& s);

}  // namespace dcurves::testing
