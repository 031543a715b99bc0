// SPDX-License-Identifier: GPL-3.0-or-later
// See progress.h.
#include "progress.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sys/ioctl.h>
#include <unistd.h>

namespace dcurves::cli {

namespace {

constexpr double kDrawInterval = 0.1;   // terminal: at most ~10 redraws a second
constexpr double kJsonInterval = 0.25;  // --progress=json: at most 4 lines a second per level
constexpr double kPlainInterval = 5;    // -v on a non-terminal: a line every 5 s
constexpr int kMinBar = 10;             // "[" + 8 cells + "]"
constexpr int kMaxBarCells = 40;

std::atomic<ProgressReporter*> g_active{nullptr};

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string json_number(double v, const char* fmt) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

void add_progress_option(CLI::App* sub, ProgressMode& mode) {
  sub->add_option_function<std::string>(
         "--progress",
         [&mode](const std::string& v) {
           mode = v == "json" ? ProgressMode::Json : v == "none" ? ProgressMode::Off : ProgressMode::Auto;
         },
         "Progress on stderr: auto (default: a line redrawn in place on a terminal, plain\n"
         "lines with -v elsewhere), json (one JSON object per line, for programs) or none")
      ->check(CLI::IsMember({"auto", "json", "none"}))
      ->type_name("MODE");
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) s = 0;
  char buf[32];
  if (s < 59.95) {
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  } else if (s < 3600) {
    const long t = std::lround(s);
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  } else {
    const long t = std::lround(s / 60);
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", std::min(t / 60, 99999L), t % 60);
  }
  return buf;
}

double estimate_eta(double elapsed_s, double fraction) {
  if (!(fraction > 0.02) || !(elapsed_s >= 0.5) || !std::isfinite(elapsed_s)) return -1;
  if (fraction >= 1) return 0;
  return elapsed_s * (1 - fraction) / fraction;
}

int terminal_width(int fd) {
  winsize ws{};
  if (::ioctl(fd, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  if (const char* c = std::getenv("COLUMNS")) {
    char* end = nullptr;
    const long v = std::strtol(c, &end, 10);
    if (end != c && *end == 0 && v > 0 && v < 100000) return int(v);
  }
  return 80;
}

std::string format_progress_line(const ProgressView& v, int width, bool with_bar) {
  const int max = width - 1;
  if (max <= 0) return "";
  std::string prefix;
  if (!v.group.empty()) {
    prefix = v.group;
    if (v.group_total > 0) prefix += " " + std::to_string(v.group_done) + "/" + std::to_string(v.group_total);
    if (!v.stage.empty()) prefix += ": ";
  }
  double f = v.fraction;
  std::string suffix;  // count or percent
  if (v.total > 0) {
    suffix = " " + std::to_string(v.done) + "/" + std::to_string(v.total);
    if (f < 0) f = double(v.done) / double(v.total);
  } else if (f >= 0 && !v.stage.empty()) {
    suffix = " " + std::to_string(int(std::floor(std::clamp(f, 0.0, 1.0) * 100))) + "%";
  }
  if (v.stage.empty() && !suffix.empty()) suffix.erase(0, 1);
  const std::string core = prefix + v.stage + suffix;
  const std::string elapsed = format_duration(v.elapsed_s);
  const std::string eta = v.eta_s >= 0 && f < 1 ? format_duration(v.eta_s) + " left" : "";
  const std::string times = eta.empty() ? elapsed : elapsed + ", " + eta;
  auto fits = [max](const std::string& s) { return int(s.size()) <= max; };

  // 1. Everything, the bar taking the room left (up to kMaxBarCells cells);
  // inside a group the bar is the group's (the text has the stage's).
  if (v.group_total > 0) f = double(v.group_done) / double(v.group_total);
  if (with_bar && f >= 0) {
    // Room kept for the times at their usual longest ("12.3s, 45.6s left"),
    // so the bar does not change length when the time left appears.
    const int room = max - int(core.size()) - std::max(int(times.size()), 17) - 2;
    if (room >= kMinBar) {
      const int cells = std::min(room - 2, kMaxBarCells);
      const int fill = int(std::floor(std::clamp(f, 0.0, 1.0) * cells));
      const std::string bar = "[" + std::string(fill, '#') + std::string(cells - fill, ' ') + "]";
      return core + " " + bar + " " + times;
    }
  }
  // 2. Without the bar, 3. without the time left, 4. without the elapsed time.
  if (fits(core + " " + times)) return core + " " + times;
  if (fits(core + " " + elapsed)) return core + " " + elapsed;
  if (fits(core)) return core;
  // 5. The stage name shortened (".." marks the cut), then everything cut.
  const int avail = max - int(prefix.size()) - int(suffix.size());
  if (avail >= 3 && !v.stage.empty()) return prefix + v.stage.substr(0, std::size_t(avail - 2)) + ".." + suffix;
  if (avail >= 1 && !v.stage.empty()) return prefix + v.stage.substr(0, std::size_t(avail)) + suffix;
  return core.substr(0, std::size_t(max));
}

std::string format_progress_json(const ProgressView& v) {
  std::string s = "{\"stage\":" + json_string(v.stage);
  double f = v.fraction;
  if (v.total > 0) {
    s += ",\"done\":" + std::to_string(v.done) + ",\"total\":" + std::to_string(v.total);
    if (!v.unit.empty()) s += ",\"unit\":" + json_string(v.unit);
    if (f < 0) f = double(v.done) / double(v.total);
  }
  s += ",\"fraction\":" + json_number(std::clamp(f < 0 ? 0.0 : f, 0.0, 1.0), "%.4g");
  s += ",\"elapsed_s\":" + json_number(v.elapsed_s, "%.3f");
  if (v.eta_s >= 0) s += ",\"eta_s\":" + json_number(v.eta_s, "%.3f");
  if (!v.group.empty()) {
    s += ",\"group\":{\"stage\":" + json_string(v.group) + ",\"done\":" + std::to_string(v.group_done) +
         ",\"total\":" + std::to_string(v.group_total) + "}";
  }
  return s + "}";
}

ProgressReporter::ProgressReporter(std::string command, ProgressMode mode, bool verbose, bool quiet)
    : command_(std::move(command)) {
  if (mode == ProgressMode::Json) kind_ = Kind::Json;
  else if (mode == ProgressMode::Off || quiet) kind_ = Kind::None;
  else if (::isatty(STDERR_FILENO)) kind_ = Kind::Terminal;
  else if (verbose) kind_ = Kind::Plain;
  if (kind_ != Kind::None) g_active.store(this);
  if (kind_ == Kind::Terminal || kind_ == Kind::Plain) {
    ticker_ = std::thread([this] {
      std::unique_lock<std::mutex> lock(mu_);
      while (!stop_) {
        tick_.wait_for(lock, std::chrono::milliseconds(500));
        if (!stop_) emit(false);
      }
    });
  }
}

void ProgressReporter::stop_ticker() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  tick_.notify_all();
  if (ticker_.joinable() && ticker_.get_id() != std::this_thread::get_id()) ticker_.join();
}

ProgressReporter::~ProgressReporter() {
  if (!abandoned_) finish();
  stop_ticker();
  ProgressReporter* self = this;
  g_active.compare_exchange_strong(self, nullptr);
}

ProgressView ProgressReporter::view(Clock::time_point now) const {
  ProgressView v;
  if (stage_.open) {
    v.stage = stage_.name;
    v.unit = stage_.unit;
    v.done = stage_.done;
    v.total = stage_.total;
    v.fraction = stage_.fraction;
    v.elapsed_s = seconds(now - stage_.start);
    v.eta_s = estimate_eta(v.elapsed_s, v.total > 0 ? double(v.done) / double(v.total) : v.fraction);
  }
  if (group_.open) {
    v.group = group_.name;
    v.group_done = group_.done;
    v.group_total = group_.total;
    // Inside a group the group's elapsed time and time left are shown.
    v.elapsed_s = seconds(now - group_.start);
    v.eta_s = group_.total > 0 && group_.done > 0
                  ? estimate_eta(v.elapsed_s, double(group_.done) / double(group_.total))
                  : -1;
  }
  return v;
}

void ProgressReporter::emit(bool force) {
  if (kind_ == Kind::None || abandoned_ || (!stage_.open && !group_.open)) return;
  const auto now = Clock::now();
  const double since = seconds(now - last_emit_);
  switch (kind_) {
    case Kind::Terminal: {
      if (!force && since < kDrawInterval) return;
      const std::string line = "\r" + format_progress_line(view(now), terminal_width(STDERR_FILENO)) + "\x1b[K";
      std::fwrite(line.data(), 1, line.size(), stderr);
      std::fflush(stderr);
      drawn_ = true;
      break;
    }
    case Kind::Plain: {
      // Inside a group (the frames of animate) only the time counts: no
      // line for each frame's stages.
      if (force && group_.open && stage_.open) force = false;
      if (!force && since < kPlainInterval) return;
      std::fprintf(stderr, "dcurves %s: %s\n", command_.c_str(), format_progress_line(view(now), 200, false).c_str());
      break;
    }
    case Kind::Json: {
      // Inside a group the stages' lines are only rate-limited (the group
      // has its own first and last lines: emit_group()).
      if (group_.open) force = false;
      if (!force && since < kJsonInterval) return;
      if (!stage_.open) return;
      ProgressView v = view(now);
      if (group_.open) {
        // The stage's own time inside a group.
        v.elapsed_s = seconds(now - stage_.start);
        v.eta_s = estimate_eta(v.elapsed_s, stage_.total > 0 ? double(stage_.done) / double(stage_.total)
                                                             : stage_.fraction);
      }
      const std::string line = format_progress_json(v) + "\n";
      std::fwrite(line.data(), 1, line.size(), stderr);
      std::fflush(stderr);
      break;
    }
    case Kind::None:
      break;
  }
  last_emit_ = now;
}

void ProgressReporter::emit_group(bool force) {
  if (kind_ != Kind::Json) return emit(force);
  if (abandoned_ || !group_.open) return;
  const auto now = Clock::now();
  if (!force && seconds(now - last_group_emit_) < kJsonInterval) return;
  ProgressView v = view(now);
  v.stage = v.group;
  v.done = v.group_done;
  v.total = v.group_total;
  v.unit = group_.unit;
  v.fraction = -1;
  v.group.clear();
  const std::string line = format_progress_json(v) + "\n";
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
  last_group_emit_ = now;
}

void ProgressReporter::end_stage() {
  if (!stage_.open) return;
  if (kind_ == Kind::Json && !abandoned_) {
    if (stage_.total > 0) stage_.done = stage_.total;
    stage_.fraction = 1;
    emit(true);
  }
  stage_.open = false;
}

void ProgressReporter::clear_line() {
  if (kind_ == Kind::Terminal && drawn_) {
    std::fputs("\r\x1b[K", stderr);
    std::fflush(stderr);
    drawn_ = false;
  }
}

void ProgressReporter::stage(const std::string& name, long long total, const std::string& unit) {
  std::lock_guard<std::mutex> lock(mu_);
  end_stage();
  stage_ = Level{name, unit, 0, std::max(0LL, total), 0, Clock::now(), true};
  emit(true);
}

void ProgressReporter::update(long long done) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!stage_.open) return;
  stage_.done = std::max(0LL, done);
  if (stage_.total > 0) stage_.done = std::min(stage_.done, stage_.total);
  if (stage_.total > 0) stage_.fraction = double(stage_.done) / double(stage_.total);
  emit(false);
}

void ProgressReporter::fraction(double f) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!stage_.open || !(f >= 0)) return;
  stage_.fraction = std::max(stage_.fraction, std::min(f, 1.0));
  emit(false);
}

void ProgressReporter::report(const char* name, double f) {
  std::lock_guard<std::mutex> lock(mu_);
  if (kind_ == Kind::None) return;
  if (!stage_.open || stage_.name != name) {
    end_stage();
    stage_ = Level{name, "", 0, 0, 0, Clock::now(), true};
    emit(true);
  }
  if (f >= 0) stage_.fraction = std::max(stage_.fraction, std::min(f, 1.0));
  if (f >= 1) {
    // The stage is done: its last line now (the line stays drawn until the next stage).
    if (kind_ == Kind::Terminal) emit(false);
    end_stage();
  } else {
    emit(false);
  }
}

void ProgressReporter::group(const std::string& name, long long total, const std::string& unit) {
  std::lock_guard<std::mutex> lock(mu_);
  end_stage();
  group_ = Level{name, unit, 0, std::max(0LL, total), 0, Clock::now(), true};
  emit_group(true);
}

void ProgressReporter::group_update(long long done) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!group_.open) return;
  group_.done = std::max(0LL, done);
  if (group_.total > 0) group_.done = std::min(group_.done, group_.total);
  emit_group(kind_ == Kind::Json && group_.total > 0 && group_.done == group_.total);
}

void ProgressReporter::end_group() {
  std::lock_guard<std::mutex> lock(mu_);
  end_stage();
  if (!group_.open) return;
  if (kind_ == Kind::Json && !abandoned_ && !(group_.total > 0 && group_.done == group_.total)) {
    if (group_.total > 0) group_.done = group_.total;
    emit_group(true);  // its last line (unless group_update() gave it)
  }
  group_.open = false;
}

void ProgressReporter::finish() {
  stop_ticker();
  {
    std::lock_guard<std::mutex> lock(mu_);
    end_stage();
  }
  end_group();
  std::lock_guard<std::mutex> lock(mu_);
  clear_line();
}

void ProgressReporter::abandon() {
  stop_ticker();
  std::lock_guard<std::mutex> lock(mu_);
  clear_line();
  abandoned_ = true;
  stage_.open = group_.open = false;
}

void ProgressReporter::note(const std::string& line) {
  std::lock_guard<std::mutex> lock(mu_);
  const bool redraw = drawn_;
  clear_line();
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
  if (redraw) emit(true);
}

void progress_abandon_active() {
  if (ProgressReporter* p = g_active.load()) p->abandon();
}

}  // namespace dcurves::cli
