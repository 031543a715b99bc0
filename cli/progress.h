// SPDX-License-Identifier: GPL-3.0-or-later
// The progress display of the long commands (render, animate, vectorize,
// sample-colors, abstract, simplify-video, watercolor), on stderr:
//  - on a terminal (--progress=auto, the default): one line redrawn in
//    place ("\r", the line, erase to its end "\x1b[K"), at most ~10 times a
//    second: stage, count (12/73) or percent, bar, elapsed and time left,
//    never longer than the terminal's width - 1 (width from
//    ioctl(TIOCGWINSZ), else $COLUMNS, else 80), so it never wraps; cleared
//    when the work ends. As the width shrinks the bar goes first, then the
//    time left, then the elapsed time; the stage name is shortened last.
//  - not a terminal: nothing, unless -v: then a plain line per stage change
//    and every 5 s ("dcurves render: diffusion 40% 3.2s, 4.8s left").
//  - --progress=json: one JSON object per line, whatever stderr is (a
//    program's pipe: the Inkscape extension), at most 4 a second per
//    stage plus its first line and always a last line with "fraction":1:
//      {"stage":"diffusion","fraction":0.4,"elapsed_s":3.2,"eta_s":4.8}
//    with "done","total","unit" for counted stages (frames, files);
//    "eta_s" only once it is estimated. A group (the frames of animate,
//    the files of a batch) has its own lines by the same rules
//      {"stage":"frame","done":12,"total":73,"unit":"frame","fraction":0.164,...}
//    and the stages inside it carry "group":{"stage":"frame","done":12,
//    "total":73}; they are only rate-limited (no forced first and last
//    lines, or a 73-frame animation would write 6 lines per frame).
//  - --progress=none or -q: nothing (an explicit --progress=json wins over -q).
// Time left: elapsed·(1 - f)/f once the fraction f > 2 % and 0.5 s passed.
// Thread-safe: every member may be called from any thread (the renderers
// report from their workers); one thread draws at a time. On a terminal
// (and for -v's plain lines) a ticker thread redraws twice a second, so the
// elapsed time moves during a stage that reports nothing (the blur).
#pragma once

#include <CLI/CLI.hpp>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace dcurves::cli {

enum class ProgressMode { Auto, Off, Json };

// --progress=auto|json|none (default auto) on `sub`.
void add_progress_option(CLI::App* sub, ProgressMode& mode);

// What one drawn line shows (format_progress_line's input).
struct ProgressView {
  std::string group;            // outer count's name ("file"), "" when none
  long long group_done = 0, group_total = 0;
  std::string stage;            // "diffusion"
  long long done = 0, total = 0;  // a count (total > 0) ...
  std::string unit;             // ... of these ("frame")
  double fraction = -1;         // 0..1, < 0 unknown
  double elapsed_s = 0;
  double eta_s = -1;            // < 0 unknown
};

// One line for a terminal `width` columns wide: at most width - 1
// characters (ASCII), no control characters. Pure (unit-tested).
std::string format_progress_line(const ProgressView& v, int width, bool bar = true);
// One JSON object (no newline).
std::string format_progress_json(const ProgressView& v);
// "3.2s", "1m05s", "2h03m".
std::string format_duration(double seconds);
// The time left from elapsed time and fraction, or -1 while unknown
// (fraction <= 2 % or less than 0.5 s elapsed).
double estimate_eta(double elapsed_s, double fraction);
// Width of the terminal on fd: TIOCGWINSZ, else $COLUMNS, else 80.
int terminal_width(int fd);

class ProgressReporter {
 public:
  // command: "render" (the plain lines' prefix); quiet, verbose: the
  // command's -q and -v.
  ProgressReporter(std::string command, ProgressMode mode, bool verbose, bool quiet);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // Anything shown at all?
  bool active() const { return kind_ != Kind::None; }
  // A new stage (the previous one ends: its last line, fraction 1). With
  // total > 0 it counts `unit`s (update(done)), else it reports fractions.
  void stage(const std::string& name, long long total = 0, const std::string& unit = "");
  void update(long long done);   // of a counted stage
  void fraction(double f);        // 0..1 of the current stage
  // stage + fraction in one call (the renderers' callbacks).
  void report(const char* stage, double f);
  // An outer count ("file 2/5: diffusion 40%"): stages inside it are shown
  // after it; its own time left is shown (from its done count).
  void group(const std::string& name, long long total, const std::string& unit = "");
  void group_update(long long done);
  void end_group();
  // Ends the current stage (and group) and clears the terminal line.
  void finish();
  // An error is about to be printed: the line is cleared, no last lines.
  void abandon();
  // Prints `line` and a newline to stderr (a -v line or a warning during
  // the work): a terminal's progress line is cleared first and redrawn after.
  void note(const std::string& line);

  // A callback for the library functions that take a ProgressFn.
  std::function<void(double)> fraction_fn() {
    return [this](double f) { fraction(f); };
  }
  // A callback for RenderOptions::progress.
  std::function<void(const char*, double)> render_fn() {
    return [this](const char* s, double f) { report(s, f); };
  }

 private:
  enum class Kind { None, Terminal, Plain, Json };
  using Clock = std::chrono::steady_clock;
  struct Level {
    std::string name, unit;
    long long done = 0, total = 0;
    double fraction = -1;
    Clock::time_point start;
    bool open = false;
  };
  ProgressView view(Clock::time_point now) const;
  void emit(bool force);          // under mu_
  void emit_group(bool force);    // under mu_: --progress=json's group lines
  void end_stage();                // under mu_
  void clear_line();               // under mu_
  void stop_ticker();              // not under mu_

  std::string command_;
  Kind kind_ = Kind::None;
  mutable std::mutex mu_;
  Level stage_, group_;
  Clock::time_point last_emit_{}, last_group_emit_{};
  bool drawn_ = false;
  bool abandoned_ = false;
  std::thread ticker_;
  std::condition_variable tick_;
  bool stop_ = false;
};

// Clears the line of the active terminal reporter, if any (report() calls
// it before printing an error).
void progress_abandon_active();

}  // namespace dcurves::cli
