// SPDX-License-Identifier: GPL-3.0-or-later
// Camera paths (include/dcurves/scene/scene.h, spec/scene.md): keyframe
// interpolation, the built-in orbit and dolly paths of the ch. 5 figures, and
// the camera path file.
#include <dcurves/core/file.h>
#include <dcurves/scene/scene.h>

#include "scene_text.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace dcurves::scene {
namespace {

constexpr std::size_t kMaxKeys = 100000;

// Cubic Hermite on [0,1]: p0, p1 the values, m0, m1 the tangents per unit u.
glm::dvec3 hermite(const glm::dvec3& p0, const glm::dvec3& m0, const glm::dvec3& p1, const glm::dvec3& m1,
                   double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
}

// True when up is zero or parallel to the view direction eye -> target.
bool degenerate_up(const glm::vec3& eye, const glm::vec3& target, const glm::vec3& up) {
  const glm::dvec3 d = glm::dvec3(target) - glm::dvec3(eye), u = up;
  const double ld = glm::length(d), lu = glm::length(u);
  if (!(ld > 0) || !(lu > 0)) return true;
  return glm::length(glm::cross(d / ld, u / lu)) < 1e-6;
}

// Orbit geometry of a box: centre, radius (> 0) and the fitting distance.
struct Framing {
  glm::dvec3 c;
  double r, d;
};
Framing framing(const Box& b) {
  Framing f;
  f.c = b.empty() ? glm::dvec3(0.0) : glm::dvec3(b.center());
  f.r = b.empty() ? 0.0 : double(b.radius());
  if (!(f.r > 0) || !std::isfinite(f.r)) f.r = 1.0;  // empty box or a point: the unit sphere
  const double half = glm::radians(double(Camera{}.fov_y)) / 2;
  f.d = 1.05 * f.r / std::sin(half);
  return f;
}

constexpr double kElevation = 20.0;  // degrees

// The camera at `eye` looking at c, near/far from the depth of c.
Camera framed_camera(const glm::dvec3& eye, const Framing& f) {
  Camera cam;
  cam.eye = glm::vec3(eye);
  cam.target = glm::vec3(f.c);
  const double depth = glm::length(eye - f.c);
  cam.far = float(depth + 2 * f.r);
  cam.near = float(std::max(depth - 2 * f.r, 1e-3 * (depth + 2 * f.r)));
  return cam;
}

// Orbit direction from c at angle theta (from +z toward +x), elevation 20°.
glm::dvec3 orbit_dir(double theta) {
  const double el = glm::radians(kElevation);
  return {std::cos(el) * std::sin(theta), std::sin(el), std::cos(el) * std::cos(theta)};
}

}  // namespace

Camera CameraPath::at(double time) const {
  if (keys.empty()) return Camera{};
  if (!(time > keys.front().time)) return keys.front().camera;  // NaN too
  if (time >= keys.back().time) return keys.back().camera;
  // Segment i: keys[i].time <= time < keys[i+1].time.
  const auto it = std::upper_bound(keys.begin(), keys.end(), time,
                                   [](double t, const CameraKey& k) { return t < k.time; });
  const std::size_t i = std::size_t(it - keys.begin()) - 1;
  const CameraKey& a = keys[i];
  const CameraKey& b = keys[i + 1];
  const double h = b.time - a.time, u = (time - a.time) / h;
  Camera c = a.camera;
  auto lerp = [u](double x, double y) { return x + (y - x) * u; };
  if (!smooth) {
    c.eye = glm::vec3(glm::mix(glm::dvec3(a.camera.eye), glm::dvec3(b.camera.eye), u));
    c.target = glm::vec3(glm::mix(glm::dvec3(a.camera.target), glm::dvec3(b.camera.target), u));
    c.up = glm::vec3(glm::mix(glm::dvec3(a.camera.up), glm::dvec3(b.camera.up), u));
    c.fov_y = float(lerp(a.camera.fov_y, b.camera.fov_y));
  } else {
    // Catmull-Rom for uneven times: Hermite with tangents
    // m_k = (P_k+1 − P_k−1)/(t_k+1 − t_k−1) (one-sided at the ends), times h.
    const std::size_t n = keys.size();
    auto tangent = [&](std::size_t k, auto get) {
      const std::size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 < n ? k + 1 : n - 1;
      return (get(keys[hi].camera) - get(keys[lo].camera)) / (keys[hi].time - keys[lo].time) * h;
    };
    auto spline = [&](auto get) {
      return hermite(get(a.camera), tangent(i, get), get(b.camera), tangent(i + 1, get), u);
    };
    c.eye = glm::vec3(spline([](const Camera& k) { return glm::dvec3(k.eye); }));
    c.target = glm::vec3(spline([](const Camera& k) { return glm::dvec3(k.target); }));
    c.up = glm::vec3(spline([](const Camera& k) { return glm::dvec3(k.up); }));
    const glm::dvec3 fov = spline([](const Camera& k) { return glm::dvec3(k.fov_y); });
    // The cubic may overshoot: fov stays inside (0, 180).
    c.fov_y = float(std::clamp(fov.x, 1e-3, 179.999));
  }
  // near/far: linear (stays positive, far > near).
  c.near = float(lerp(a.camera.near, b.camera.near));
  c.far = float(lerp(a.camera.far, b.camera.far));
  if (!(c.far > c.near)) c.far = std::nextafter(c.near, 1e30f);
  // An up vector that vanished or turned parallel on the way: the nearer key's.
  if (degenerate_up(c.eye, c.target, c.up)) c.up = u < 0.5 ? a.camera.up : b.camera.up;
  return c;
}

CameraPath orbit_path(const Box& b, int frames) {
  CameraPath path;
  if (frames < 1) return path;
  const Framing f = framing(b);
  path.keys.reserve(std::size_t(frames));
  for (int k = 0; k < frames; ++k) {
    const double theta = 2 * std::numbers::pi * k / frames;
    path.keys.push_back({double(k), framed_camera(f.c + f.d * orbit_dir(theta), f)});
  }
  return path;
}

CameraPath dolly_path(const Box& b, int frames, double depth_ratio) {
  CameraPath path;
  if (frames < 1) return path;
  if (!(depth_ratio > 0) || !std::isfinite(depth_ratio)) depth_ratio = 8.0;
  const Framing f = framing(b);
  const glm::dvec3 v = orbit_dir(0.0);  // from c toward the orbit's first eye
  path.keys.reserve(std::size_t(frames));
  for (int k = 0; k < frames; ++k) {
    // depth(k) = ratio·d · ratio^(−k/(frames−1)): ratio·d at k = 0, d at the last.
    const double s = frames > 1 ? double(k) / (frames - 1) : 0.0;
    const double depth = depth_ratio * f.d * std::pow(depth_ratio, -s);
    path.keys.push_back({double(k), framed_camera(f.c + depth * v, f)});
  }
  return path;
}

Result<CameraPath> parse_camera_path(const std::string& text, const std::string& name) {
  CameraPath path;
  Error error;
  bool failed = false;
  auto fail = [&](ErrorCode code, std::string m, int line, int column) {
    error = make_error(code, std::move(m), name, line, column);
    failed = true;
    return false;
  };
  bool smooth_seen = false;
  text::for_each_line(text, [&](int ln, std::string_view line) {
    auto split = text::split_line(line, ln, name);
    if (!split) {
      error = split.error();
      failed = true;
      return false;
    }
    const std::vector<text::Word>& w = *split;
    if (w.empty()) return true;
    if (w[0].text == "smooth") {
      if (w.size() > 1) return fail(ErrorCode::Parse, "unexpected '" + w[1].text + "' after smooth", ln, w[1].column);
      if (smooth_seen) return fail(ErrorCode::Parse, "smooth given twice", ln, w[0].column);
      smooth_seen = true;
      path.smooth = true;
      return true;
    }
    if (w[0].text != "key")
      return fail(ErrorCode::Parse, "expected 'key' or 'smooth', not '" + w[0].text + "'", ln, w[0].column);
    if (path.keys.size() >= kMaxKeys)
      return fail(ErrorCode::Limit, "more than " + std::to_string(kMaxKeys) + " keys", ln, w[0].column);
    std::size_t k = 1;
    // One number at w[k], or Parse at its column (or at the line's end).
    auto number = [&](double* v, const char* what) { return text::next_number(w, k, v, what, ln, line.size(), fail); };
    auto vec3 = [&](glm::vec3* out, const char* what) {
      double x, y, z;
      if (!number(&x, what) || !number(&y, what) || !number(&z, what)) return false;
      const glm::vec3 f{float(x), float(y), float(z)};
      if (!std::isfinite(f.x) || !std::isfinite(f.y) || !std::isfinite(f.z))
        return fail(ErrorCode::Parse, std::string(what) + " out of float range", ln, w[k - 3].column);
      *out = f;
      return true;
    };
    CameraKey key;
    if (!number(&key.time, "a time")) return false;
    const int time_column = w[1].column;
    int col_eye = 0, col_target = 0, col_up = 0, col_fov = 0, col_near = 0, col_far = 0;
    while (k < w.size()) {
      const text::Word& part = w[k];
      int* seen = part.text == "eye"      ? &col_eye
                  : part.text == "target" ? &col_target
                  : part.text == "up"     ? &col_up
                  : part.text == "fov"    ? &col_fov
                  : part.text == "near"   ? &col_near
                  : part.text == "far"    ? &col_far
                                          : nullptr;
      if (!seen)
        return fail(ErrorCode::Parse,
                    "expected eye, target, up, fov, near or far, not '" + part.text + "'", ln, part.column);
      if (*seen) return fail(ErrorCode::Parse, part.text + " given twice", ln, part.column);
      *seen = part.column;
      ++k;
      double v = 0;
      if (seen == &col_eye) {
        if (!vec3(&key.camera.eye, "an eye coordinate")) return false;
      } else if (seen == &col_target) {
        if (!vec3(&key.camera.target, "a target coordinate")) return false;
      } else if (seen == &col_up) {
        if (!vec3(&key.camera.up, "an up coordinate")) return false;
      } else {
        if (!number(&v, "a number")) return false;
        if (seen == &col_fov) key.camera.fov_y = float(v);
        else if (seen == &col_near) key.camera.near = float(v);
        else key.camera.far = float(v);
      }
    }
    if (!col_eye) return fail(ErrorCode::Parse, "a key needs an eye", ln, w[0].column);
    if (!col_target) return fail(ErrorCode::Parse, "a key needs a target", ln, w[0].column);
    const Camera& c = key.camera;
    if (!path.keys.empty() && !(key.time > path.keys.back().time))
      return fail(ErrorCode::Invalid,
                  "key times must increase (" + message_number(key.time) + " after " +
                      message_number(path.keys.back().time) + ")",
                  ln, time_column);
    if (c.eye == c.target) return fail(ErrorCode::Invalid, "eye and target are the same point", ln, col_target);
    if (degenerate_up(c.eye, c.target, c.up))
      return fail(ErrorCode::Invalid, "up is zero or parallel to the view direction", ln,
                  col_up ? col_up : w[0].column);
    if (!(c.fov_y > 0.0f && c.fov_y < 180.0f))
      return fail(ErrorCode::Invalid, "fov " + message_number(c.fov_y) + " outside (0, 180) degrees", ln,
                  col_fov);
    if (!(c.near > 0.0f)) return fail(ErrorCode::Invalid, "near must be > 0", ln, col_near);
    if (!(c.far > c.near))
      return fail(ErrorCode::Invalid,
                  "far (" + message_number(c.far) + ") must be > near (" + message_number(c.near) + ")", ln,
                  col_far ? col_far : col_near);
    path.keys.push_back(key);
    return true;
  });
  if (failed) return error;
  if (path.keys.empty()) return make_error(ErrorCode::Invalid, "no key in the camera path", name);
  return path;
}

Result<CameraPath> read_camera_path(const std::string& path) {
  auto text = read_file(path, std::size_t(64) << 20);
  if (!text) return text.error();
  return parse_camera_path(*text, path);
}

}  // namespace dcurves::scene
