// SPDX-License-Identifier: GPL-3.0-or-later
// The file names of the commands: `-` for standard input and output, and
// batches (several inputs, `-o DIR/` or `-o 'out/{name}.png'`).
//
// `-` as an input: standard input is read whole (once per process, at most
// kMaxStdinBytes) and spooled to a private temporary folder under
// $TMPDIR (or /tmp) as "stdin.EXT", EXT from its first bytes (gzip: .svgz;
// an <svg> root: .svg; other XML: .xml; PNG, JPEG, TIFF, WebP, EXR, BMP,
// PNM, HDR, GIF by magic number). The commands then read that path like any
// other; report() writes "-" for it.
// `-` as an output: the command writes a spool file "stdout.EXT", EXT from
// --format, and finish_output() copies it to standard output once the
// command succeeded (nothing is written to stdout on failure). A binary
// format is refused when stdout is a terminal.
// The spool folder is removed at exit; on SIGINT/SIGTERM/SIGHUP its files
// are removed by the handlers of core/file.h.
#pragma once

#include <dcurves/core/result.h>

#include <CLI/CLI.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace dcurves::cli {

// What a command reads, to name a spooled standard input.
enum class InputKind { Document, Image };

// The path to read for `arg`: `arg` itself, or for "-" the spool of
// standard input. Errors: Argument (stdin read twice in one command, or
// empty), Io (read or spool failure), Limit (beyond kMaxStdinBytes).
Result<std::string> resolve_input(const std::string& arg, InputKind kind);

// Where a command writes `arg`: `arg` itself, or for "-" a spool path whose
// extension is ".FORMAT" (format: --format, without the dot; required).
struct OutputTarget {
  std::string path;        // what the command writes
  bool to_stdout = false;  // finish_output() copies path to stdout
};
Result<OutputTarget> resolve_output(const std::string& arg, const std::string& format);
// Copies a stdout target's spool to standard output (no-op for a file).
Status finish_output(const OutputTarget& target);

// --format: the output format where no file name tells it (`-o -`, and the
// extension of batch outputs in a folder). `what` lists the choices.
void add_format_option(CLI::App* sub, std::string& format, const std::string& what);

// The extension of `path`, lower case, with its dot (".png"; "" if none).
std::string lower_extension(const std::string& path);
// With --format given, a named output's extension must agree with it (jpg
// and jpeg, tif and tiff are one); "-" and names without an extension pass.
Status check_format_agrees(const std::string& output, const std::string& format);

// `path` with the spool paths replaced by "-" (for messages).
std::string display_name(std::string path);

// One input of a batch and where its output goes.
struct BatchJob {
  std::string input;   // as given ("-" for stdin)
  std::string output;  // as planned ("-" for stdout, "" when the command writes none)
};

// The outputs of `inputs` for -o `spec`:
//  - one input, and `spec` neither a folder nor a pattern: `spec` itself;
//  - `spec` ends with '/' or names an existing folder: DIR/NAME + ext, NAME
//    the input's file name without its extension (".svgz" and ".mesh.svg"
//    count as one), ext = "." + default_ext; a missing folder given with a
//    trailing '/' is created;
//  - `spec` contains {name}: each of {name}, {dir} (the input's folder, "."
//    if none), {ext} (its extension without the dot) and {index} (1-based)
//    replaced; missing folders of the outputs are created.
// Errors (before any work): several inputs with a plain file name or `-`,
// two inputs with the same output, stdin given twice.
Result<std::vector<BatchJob>> plan_batch(const std::vector<std::string>& inputs, const std::string& spec,
                                         const std::string& default_ext);

// Runs `job` for each of `jobs`, `parallel` at a time (1: in order on this
// thread; more: on the thread pool, each job single-threaded). A failed job
// is reported ("dcurves COMMAND: FILE: error: ...") and the others still
// run. Several jobs: a last line counts the failures. Returns the exit
// status: 0 if all succeeded, else 1.
int run_batch(const char* command, const std::vector<BatchJob>& jobs, int parallel,
              const std::function<Status(const BatchJob&)>& job);

// --jobs 1..kMaxThreads: files processed at once in a batch.
void add_jobs_option(CLI::App* sub, int& jobs);

}  // namespace dcurves::cli
