// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> parse_camera_path (spec/scene.md). Every success
// must satisfy the file's checks (times increasing, valid cameras), and
// CameraPath::at must give finite cameras with near > 0 and far > near.
#include <dcurves/scene/scene.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace {
bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace dcurves::scene;
  auto r = parse_camera_path(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  if (!r) {
    if (r.error().code == dcurves::ErrorCode::Ok || r.error().message.empty()) std::abort();
    return 0;
  }
  const CameraPath& p = *r;
  if (p.keys.empty()) std::abort();
  for (std::size_t k = 0; k < p.keys.size(); ++k) {
    const Camera& c = p.keys[k].camera;
    if (k > 0 && !(p.keys[k].time > p.keys[k - 1].time)) std::abort();
    if (!finite(c.eye) || !finite(c.target) || !finite(c.up) || c.eye == c.target) std::abort();
    if (!(c.fov_y > 0 && c.fov_y < 180) || !(c.near > 0) || !(c.far > c.near)) std::abort();
  }
  const double t0 = p.keys.front().time, t1 = p.keys.back().time;
  for (int s = -1; s <= 9; ++s) {
    const Camera c = p.at(t0 + (t1 - t0) * s / 8.0);
    if (!finite(c.eye) || !finite(c.target) || !(c.near > 0) || !(c.far > c.near)) std::abort();
  }
  return 0;
}
