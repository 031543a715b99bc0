// SPDX-License-Identifier: GPL-3.0-or-later
// Subcommand registration for the dcurves CLI. Each add_* creates its
// subcommand on `app`, with --help text, and a callback that stores the
// process exit status in `status` (0 ok, 1 bad input or failed work,
// 2 usage error — CLI11's own).
#pragma once

#include <dcurves/core/result.h>

#include <CLI/CLI.hpp>

#include <cstddef>
#include "progress.h"

#include <functional>
#include <string>
#include <vector>

namespace dcurves::cli {

// A range check like CLI::Range that also refuses NaN (and "inf" beyond the
// bounds) and prints the bounds briefly (message_number()): "Value X not in range A to B".
CLI::Validator range(double min, double max);
// An odd integer (after a range check that makes it a number).
CLI::Validator odd_number();
// A positive number (> 0) up to `max`: "Value X not in range (0 to MAX]".
CLI::Validator positive(double max);

// The video commands' (simplify-video, watercolor) checks of their names,
// before anything is read or created: OUT a .mp4 or .avi video or a frame
// pattern whose folder exists, IN a valid pattern where it is one, and
// none of OUT's first frame names one of IN's first names or of `also`
// (other inputs, e.g. textures). Argument or Io errors.
Status check_video_names(const std::string& in, const std::string& out, bool force,
                         const std::vector<std::string>& also = {});

// --force on every command that writes: replace a read-only output file.
void add_force_flag(CLI::App* sub, bool& force);
// --quality 1–100 (JPEG and WebP outputs; default 90, ImageWriteOptions).
void add_quality_option(CLI::App* sub, int& quality);

// The command line's limits: one table for every command.
inline constexpr int kMaxOutputSide = 65536;  // --width, --height of render and animate
inline constexpr int kMinPreviewSize = 16, kMaxPreviewSize = 16384;  // --preview-size
inline constexpr int kMaxThreads = 1024;  // --threads, --jobs
inline constexpr std::size_t kMaxStdinBytes = std::size_t(1) << 30;  // `-` as an input: 1 GiB
// --threads 0..kMaxThreads, with the same words in every command (`names`:
// "-j,--threads" where -j is not --jobs).
void add_threads_option(CLI::App* sub, int& threads, const std::string& names = "--threads");
// --preview-size kMinPreviewSize..kMaxPreviewSize; `what` says what it sizes.
void add_preview_size_option(CLI::App* sub, int& size, const std::string& what);

// Checks made before any input is read: the output's folder exists and is
// writable, the output is not a read-only file (unless force) and is not
// the same file (device and inode) as one of `inputs`.
Status check_output(const std::string& output, bool force, const std::vector<std::string>& inputs);

// --threads: values above the usable cores (sched_getaffinity) are clamped
// to the core count (their extra threads only add overhead); a note goes to
// stderr under -v. 0 (all cores) is kept.
int clamp_threads(int requested, bool verbose, const char* command);

void add_info(CLI::App& app, int& status);
void add_validate(CLI::App& app, int& status);
void add_convert(CLI::App& app, int& status);
void add_keyframe(CLI::App& app, int& status);
void add_render(CLI::App& app, int& status);
// plan: the shared coarse solve of a tiled render (cmd_render.cpp).
void add_plan(CLI::App& app, int& status);
void add_animate(CLI::App& app, int& status);
}  // namespace dcurves::cli
#include <dcurves/raster/render.h>
namespace dcurves::cli {
// The embedded preview of spec §10: the render with `base`'s blur and
// solver settings, at most `size` px on its longest side (never upscaled
// beyond the canvas), as PNG. (convert --preview, render --update-preview,
// vectorize --preview.)
Result<Preview> make_preview(const Document& doc, int size, RenderOptions base = {});
// The vision plugin's commands (vision_commands.h).
void add_vectorize(CLI::App& app, int& status);
void add_sample_colors(CLI::App& app, int& status);
}  // namespace dcurves::cli
namespace dcurves {
struct StructureOptions;
}
namespace dcurves::cli {
// The scale-space options (--scales, --sigma0, --delta-sigma, --canny-*,
// --birth-distance, --link-step) of the commands built on the structure.
void add_structure_options(CLI::App* sub, StructureOptions& s);
void add_abstract(CLI::App& app, int& status);
void add_simplify_video(CLI::App& app, int& status);
void add_watercolor(CLI::App& app, int& status);
void add_stylize3d(CLI::App& app, int& status);
void add_intrinsic(CLI::App& app, int& status);
void add_relight(CLI::App& app, int& status);

// Puts the process heap in transparent huge pages (glibc only; a no-op where
// GLIBC_TUNABLES is set, so a user's own malloc tuning wins). The CLI owns
// its process, so it may: the libraries never touch malloc's settings.
// Why: a fresh process pays one page fault per 4 KiB it touches, ~2-4 us
// each on this VM, and reading fish.xml touches ~8 MB (docs/PERFORMANCE.md,
// "Start-up").
void use_huge_page_heap();

// Runs a command's body: installs the temporary-file signal handlers and
// turns an escaped exception (out of memory included) into a message and
// exit status 1.
int run_guarded(const std::function<int()>& body);
// Parses argv with `app` (whose callbacks run the command and set `status`):
// the command's status, or 0/2 for --help and usage errors.
int parse_and_run(CLI::App& app, int argc, char** argv, const int& status);
// The nearest of `candidates` to `word` when it is a likely typo (optimal
// string alignment distance at most 1 + |word| / 4, or `word` a prefix of at
// least 3 characters of exactly one), else "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

// Prints "dcurves <command>: <error>" to stderr; returns exit status 1.
int report(const char* command, const Error& e);

}  // namespace dcurves::cli
