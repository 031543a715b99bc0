// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> read_mesh_text (spec/mesh.md). Every success
// must be consistent (one colour and sigma per vertex, finite values,
// indices in range) and survive a write/read round trip unchanged.
#include <dcurves/mesh/mesh.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace dcurves;
  auto r = read_mesh_text(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
  if (!r) return 0;
  const Mesh& m = *r;
  if (m.colors.size() != m.positions.size() || m.sigma.size() != m.positions.size()) std::abort();
  if (!(m.canvas.width > 0) || !(m.canvas.height > 0)) std::abort();
  for (std::size_t v = 0; v < m.positions.size(); ++v)
    if (!std::isfinite(m.positions[v].x) || !std::isfinite(m.positions[v].y) || !std::isfinite(m.colors[v].r) ||
        !std::isfinite(m.colors[v].g) || !std::isfinite(m.colors[v].b) || !std::isfinite(m.sigma[v]) ||
        !(m.sigma[v] >= 0))
      std::abort();
  for (const auto& t : m.triangles)
    for (auto i : t)
      if (i >= m.positions.size()) std::abort();
  const std::string text = write_mesh_text(m);
  auto back = read_mesh_text(text, "round-trip");
  if (!back || back->triangles != m.triangles || back->positions.size() != m.positions.size()) std::abort();
  if (write_mesh_text(*back) != text) std::abort();
  return 0;
}
