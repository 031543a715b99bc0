// SPDX-License-Identifier: GPL-3.0-or-later
#include "svg_path.h"

#include "number.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace dcurves::detail {

namespace {

constexpr double kCloseTolerance = 1e-6;  // target-space distance for Z

bool is_command(char c) {
  switch (c) {
    case 'M': case 'm': case 'L': case 'l': case 'H': case 'h': case 'V': case 'v':
    case 'C': case 'c': case 'S': case 's': case 'Q': case 'q': case 'T': case 't':
    case 'A': case 'a': case 'Z': case 'z':
      return true;
    default:
      return false;
  }
}

bool starts_number(char c) { return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.'; }

// Accumulates segments (user space in, target space out) and subpaths.
class Builder {
 public:
  Builder(const Affine& m, std::size_t max_segments) : m_(m), max_segments_(max_segments) {}

  // Starts a subpath at user-space point p (the previous one is finished).
  void move_to(Vec2 p) {
    finish();
    start_ = cur_ = p;
    piece_.points.assign(1, m_.apply(p));
  }
  // A cubic from the current point; c1, c2, p in user space.
  bool cubic(Vec2 c1, Vec2 c2, Vec2 p) {
    if (segments() >= max_segments_) return false;
    piece_.points.push_back(m_.apply(c1));
    piece_.points.push_back(m_.apply(c2));
    piece_.points.push_back(m_.apply(p));
    cur_ = p;
    return true;
  }
  bool line(Vec2 p) { return cubic(cur_ + (p - cur_) / 3.0, cur_ + (p - cur_) * (2.0 / 3.0), p); }
  bool close() {
    const Vec2 a = piece_.points.front(), b = piece_.points.back();
    if (std::hypot(b.x - a.x, b.y - a.y) > kCloseTolerance) {
      if (segments() >= max_segments_) return false;
      piece_.points.push_back(b + (a - b) / 3.0);
      piece_.points.push_back(b + (a - b) * (2.0 / 3.0));
      piece_.points.push_back(a);
    }
    piece_.points.back() = a;
    piece_.closed = true;
    cur_ = start_;
    finish();
    return true;
  }
  // Called before a drawing command: after Z, a new subpath begins at the start.
  void ensure_open() {
    if (piece_.points.empty()) piece_.points.assign(1, m_.apply(start_));
  }
  Vec2 current() const { return cur_; }
  std::vector<PathPiece> take() {
    finish();
    return std::move(pieces_);
  }

 private:
  std::size_t segments() const {
    return piece_.points.empty() ? 0 : (piece_.points.size() - 1) / 3;
  }
  void finish() {
    if (segments() > 0) pieces_.push_back(std::move(piece_));
    piece_ = PathPiece{};
  }

  Affine m_;
  std::size_t max_segments_;
  Vec2 start_{0, 0}, cur_{0, 0};
  PathPiece piece_;
  std::vector<PathPiece> pieces_;
};

// SVG appendix F.6.5/F.6.6: the arc from p0 to p1 as cubics of <= 90 degrees.
bool arc(Builder& b, double rx, double ry, double phi_deg, bool large, bool sweep, Vec2 p1) {
  const Vec2 p0 = b.current();
  if (p0 == p1) return true;  // F.6.2: omitted
  rx = std::fabs(rx);
  ry = std::fabs(ry);
  if (rx == 0 || ry == 0) return b.line(p1);
  const double phi = std::fmod(phi_deg, 360.0) * std::numbers::pi / 180.0;
  const double cphi = std::cos(phi), sphi = std::sin(phi);
  // Step 1: (x1', y1').
  const double dx = (p0.x - p1.x) / 2, dy = (p0.y - p1.y) / 2;
  const double x1 = cphi * dx + sphi * dy, y1 = -sphi * dx + cphi * dy;
  // F.6.6: scale radii up when no ellipse fits.
  const double lambda = (x1 * x1) / (rx * rx) + (y1 * y1) / (ry * ry);
  if (lambda > 1) {
    const double s = std::sqrt(lambda);
    rx *= s;
    ry *= s;
  }
  // Step 2: (cx', cy').
  const double rx2 = rx * rx, ry2 = ry * ry;
  const double num = rx2 * ry2 - rx2 * y1 * y1 - ry2 * x1 * x1;
  const double den = rx2 * y1 * y1 + ry2 * x1 * x1;
  double coef = den > 0 && num > 0 ? std::sqrt(num / den) : 0;
  if (large == sweep) coef = -coef;
  const double cx1 = coef * rx * y1 / ry, cy1 = -coef * ry * x1 / rx;
  // Step 3: centre.
  const double cx = cphi * cx1 - sphi * cy1 + (p0.x + p1.x) / 2;
  const double cy = sphi * cx1 + cphi * cy1 + (p0.y + p1.y) / 2;
  // Step 4: start angle and sweep.
  auto angle = [](double ux, double uy, double vx, double vy) {
    return std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
  };
  const double ux = (x1 - cx1) / rx, uy = (y1 - cy1) / ry;
  const double vx = (-x1 - cx1) / rx, vy = (-y1 - cy1) / ry;
  const double theta1 = angle(1, 0, ux, uy);
  double dtheta = angle(ux, uy, vx, vy);
  if (!sweep && dtheta > 0) dtheta -= 2 * std::numbers::pi;
  if (sweep && dtheta < 0) dtheta += 2 * std::numbers::pi;
  // Coordinates near the double range overflow the centre parameterisation:
  // keep the end points (a straight segment); limits reject such files later.
  if (!std::isfinite(dtheta) || !std::isfinite(theta1) || !std::isfinite(cx) ||
      !std::isfinite(cy) || !std::isfinite(rx) || !std::isfinite(ry))
    return b.line(p1);
  // Pieces of at most 90 degrees, up to a tolerance of 1e-5 quarter turns, so
  // that quarter arcs written with 6-8 digits stay one cubic (spec §5.2).
  const int n = std::max(1, static_cast<int>(std::ceil(std::fabs(dtheta) / (std::numbers::pi / 2) - 1e-5)));
  const double delta = dtheta / n;
  const double k = 4.0 / 3.0 * std::tan(delta / 4);
  auto on_ellipse = [&](double ex, double ey) {
    return Vec2{cx + rx * cphi * ex - ry * sphi * ey, cy + rx * sphi * ex + ry * cphi * ey};
  };
  double t = theta1;
  for (int i = 0; i < n; ++i) {
    const double t2 = t + delta;
    const double c1 = std::cos(t), s1 = std::sin(t), c2 = std::cos(t2), s2 = std::sin(t2);
    const Vec2 q1 = on_ellipse(c1 - k * s1, s1 + k * c1);
    const Vec2 q2 = on_ellipse(c2 + k * s2, s2 - k * c2);
    const Vec2 q3 = i + 1 == n ? p1 : on_ellipse(c2, s2);
    if (!b.cubic(q1, q2, q3)) return false;
    t = t2;
  }
  return true;
}

class Parser {
 public:
  Parser(std::string_view d, const Affine& m, std::size_t max_segments)
      : d_(d), b_(m, max_segments), max_segments_(max_segments) {}

  Result<std::vector<PathPiece>> run() {
    skip_space(d_, pos_);
    if (pos_ == d_.size()) return b_.take();
    if (d_[pos_] != 'M' && d_[pos_] != 'm') return fail("path data must start with M or m");
    char prev = 0;  // the previous command letter, upper case, for S/T reflection
    while (pos_ < d_.size()) {
      char cmd = d_[pos_];
      if (!is_command(cmd)) return fail(std::string("unknown command '") + cmd + "'");
      ++pos_;
      skip_space(d_, pos_);
      if (auto st = command(cmd, prev); !st) return st.error();
      skip_space(d_, pos_);
    }
    return b_.take();
  }

 private:
  Error fail(const std::string& what) const { return fail_at(what, pos_); }
  Error fail_at(const std::string& what, std::size_t at) const {
    return make_error(ErrorCode::Parse, "path data: " + what + " at character " + std::to_string(at));
  }
  Error limit() const {
    return make_error(ErrorCode::Limit, "path data: a subpath has more than " +
                                            std::to_string(max_segments_) +
                                            " segments (the limit) at character " +
                                            std::to_string(pos_));
  }

  bool number(double& v) { return parse_number(d_, pos_, v); }
  Status need_number(double& v) {
    if (!number(v)) return fail("expected a number");
    return Ok{};
  }
  // comma-wsp? between arguments of one group.
  void separator() { skip_comma_space(d_, pos_); }
  Status need_flag(bool& f) {
    if (pos_ < d_.size() && (d_[pos_] == '0' || d_[pos_] == '1')) {
      f = d_[pos_++] == '1';
      return Ok{};
    }
    return fail("expected an arc flag (0 or 1)");
  }
  // After a complete argument group: true when another group follows
  // (comma-wsp? then a number); a comma must be followed by one.
  Result<bool> another_group() {
    std::size_t save = pos_;
    skip_space(d_, pos_);
    bool comma = pos_ < d_.size() && d_[pos_] == ',';
    if (comma) {
      ++pos_;
      skip_space(d_, pos_);
    }
    if (pos_ < d_.size() && starts_number(d_[pos_])) return true;
    if (comma) return fail("expected a number");
    pos_ = save;
    return false;
  }
  Status pair(Vec2& p, bool relative) {
    if (auto st = need_number(p.x); !st) return st;
    separator();
    if (auto st = need_number(p.y); !st) return st;
    if (relative) p += b_.current();
    return Ok{};
  }

  Status command(char cmd, char& prev) {
    const bool rel = cmd >= 'a' && cmd <= 'z';
    const char up = static_cast<char>(rel ? cmd - 'a' + 'A' : cmd);
    if (up == 'Z') {
      b_.ensure_open();
      if (!b_.close()) return limit();
      prev = 'Z';
      return Ok{};
    }
    bool first = true;
    while (true) {
      if (up == 'M' && first) {
        Vec2 p;
        if (auto st = pair(p, rel); !st) return st;
        b_.move_to(p);
        prev = 'M';
      } else {
        b_.ensure_open();
        if (auto st = segment(up == 'M' ? 'L' : up, rel, prev); !st) return st;
      }
      first = false;
      auto more = another_group();
      if (!more) return more.error();
      if (!*more) return Ok{};
    }
  }

  // One argument group of a drawing command (upper-case letter `up`).
  Status segment(char up, bool rel, char& prev) {
    const Vec2 cur = b_.current();
    bool ok = true;
    switch (up) {
      case 'L': {
        Vec2 p;
        if (auto st = pair(p, rel); !st) return st;
        ok = b_.line(p);
        break;
      }
      case 'H': case 'V': {
        double v;
        if (auto st = need_number(v); !st) return st;
        Vec2 p = cur;
        (up == 'H' ? p.x : p.y) = rel ? (up == 'H' ? cur.x : cur.y) + v : v;
        ok = b_.line(p);
        break;
      }
      case 'C': case 'S': {
        Vec2 c1, c2, p;
        if (up == 'C') {
          if (auto st = pair(c1, rel); !st) return st;
          separator();
        } else {
          c1 = (prev == 'C' || prev == 'S') ? 2.0 * cur - last_ctrl_ : cur;
        }
        if (auto st = pair(c2, rel); !st) return st;
        separator();
        if (auto st = pair(p, rel); !st) return st;
        ok = b_.cubic(c1, c2, p);
        last_ctrl_ = c2;
        break;
      }
      case 'Q': case 'T': {
        Vec2 q, p;
        if (up == 'Q') {
          if (auto st = pair(q, rel); !st) return st;
          separator();
        } else {
          q = (prev == 'Q' || prev == 'T') ? 2.0 * cur - last_ctrl_ : cur;
        }
        if (auto st = pair(p, rel); !st) return st;
        ok = b_.cubic(cur + (q - cur) * (2.0 / 3.0), p + (q - p) * (2.0 / 3.0), p);
        last_ctrl_ = q;
        break;
      }
      case 'A': {
        double rx, ry, phi;
        bool large = false, sweep = false;
        Vec2 p;
        if (auto st = need_number(rx); !st) return st;
        separator();
        if (auto st = need_number(ry); !st) return st;
        separator();
        if (auto st = need_number(phi); !st) return st;
        separator();
        if (auto st = need_flag(large); !st) return st;
        separator();
        if (auto st = need_flag(sweep); !st) return st;
        separator();
        if (auto st = pair(p, rel); !st) return st;
        ok = arc(b_, rx, ry, phi, large, sweep, p);
        break;
      }
    }
    if (!ok) return limit();
    prev = up;
    return Ok{};
  }

  std::string_view d_;
  std::size_t pos_ = 0;
  Builder b_;
  std::size_t max_segments_;
  Vec2 last_ctrl_{0, 0};  // user space: second control of C/S, control of Q/T
};

}  // namespace

Result<std::vector<PathPiece>> parse_path_data(std::string_view d, const Affine& to_target,
                                               std::size_t max_segments) {
  return Parser(d, to_target, max_segments).run();
}

}  // namespace dcurves::detail
