// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> a hostile curve soup (tests/mesh_soup.h: the
// first two bytes pick the canvas and the number of curves, up to 24; every
// further byte is one choice of the generator, the bytes repeating once they
// run out) -> build_mesh. Every call must succeed (Limit aside) with a valid
// mesh: indices in range, every triangle of positive area, the areas summing
// to the canvas, every value finite and colours within [0, 1].
#include "../mesh_soup.h"

#include <dcurves/mesh/mesh.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace dcurves;
  if (size < 3) return 0;
  const double W = 8 + data[0] % 200, H = 8 + (data[0] / 8) * 6.0;
  const std::size_t curves = 1 + data[1] % 24;
  std::size_t at = 2;
  auto next = [&] {
    const double v = (data[at] + 0.5) / 256.0;
    at = at + 1 < size ? at + 1 : 2;
    return v;
  };
  const Document d = soup::make_soup(W, H, curves, next);
  auto r = build_mesh(d);
  if (!r) {
    if (r.error().code == ErrorCode::Limit) return 0;
    std::abort();
  }
  const Mesh& m = *r;
  if (m.colors.size() != m.positions.size() || m.sigma.size() != m.positions.size()) std::abort();
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const Vec2 p = m.positions[v];
    if (!(p.x >= 0 && p.x <= W && p.y >= 0 && p.y <= H)) std::abort();
    const Rgb c = m.colors[v];
    for (int ch = 0; ch < 3; ++ch)
      if (!(c[ch] >= -1e-6 && c[ch] <= 1 + 1e-6)) std::abort();
    if (!std::isfinite(m.sigma[v])) std::abort();
  }
  double sum = 0;
  for (const auto& t : m.triangles) {
    for (auto i : t)
      if (i >= m.positions.size()) std::abort();
    const Vec2 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
    const double area = 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
    if (!(area > 1e-12)) std::abort();
    sum += area;
  }
  if (std::fabs(sum - W * H) > 1e-9 * W * H) std::abort();
  return 0;
}
