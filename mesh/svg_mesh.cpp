// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh as plain SVG: flat-filled triangles, split where their corner
// colours differ, over a stroked copy of themselves that fills the seams
// anti-aliasing leaves between abutting shapes.
#include "raster_mesh.h"

#include <dcurves/mesh/outputs.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dcurves {

Result<std::string> write_mesh_svg(const Mesh& mesh, const MeshSvgOptions& o) {
  if (Status st = meshout::check_mesh(mesh); !st) return st.error();
  if (!(o.step > 0) || !std::isfinite(o.step) || o.max_split < 1 || o.max_split > 64 ||
      !(o.stroke >= 0) || !std::isfinite(o.stroke) || o.threads < 0)
    return make_error(ErrorCode::Argument,
                      "mesh svg: step must be > 0, max_split in 1..64, stroke >= 0, threads >= 0");
  auto colors = export_colors(mesh, o.blur, o.threads);
  if (!colors) return colors.error();
  const std::string w = meshout::number(mesh.canvas.width, 4), h = meshout::number(mesh.canvas.height, 4);

  std::string body;
  body.reserve(mesh.triangles.size() * 64);
  std::size_t count = 0;
  char buf[160];
  auto hex = [](double v) { return int(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  auto emit = [&](Vec2 a, Vec2 b, Vec2 c, Rgb col) {
    const std::string s = "<path d=\"M" + meshout::number(a.x, 2) + " " + meshout::number(a.y, 2) + "L" +
                          meshout::number(b.x, 2) + " " + meshout::number(b.y, 2) + " " +
                          meshout::number(c.x, 2) + " " + meshout::number(c.y, 2) + "Z\"";
    std::snprintf(buf, sizeof buf, " color=\"#%02x%02x%02x\"/>\n", hex(col.r), hex(col.g), hex(col.b));
    body += s;
    body += buf;
    ++count;
  };
  for (const auto& t : mesh.triangles) {
    const Vec2 p0 = mesh.positions[t[0]], p1 = mesh.positions[t[1]], p2 = mesh.positions[t[2]];
    const Rgb c0 = (*colors)[t[0]], c1 = (*colors)[t[1]], c2 = (*colors)[t[2]];
    double diff = 0;
    for (int q = 0; q < 3; ++q)
      diff = std::max({diff, std::abs(c0[q] - c1[q]), std::abs(c1[q] - c2[q]), std::abs(c2[q] - c0[q])});
    const int n = std::clamp(int(std::ceil(diff / o.step - 1e-9)), 1, o.max_split);
    // Barycentric grid (a, b) / n: point v0 + a/n (v1 - v0) + b/n (v2 - v0).
    auto P = [&](double a, double b) { return p0 + (a / n) * (p1 - p0) + (b / n) * (p2 - p0); };
    auto C = [&](double a, double b) { return c0 + (a / n) * (c1 - c0) + (b / n) * (c2 - c0); };
    for (int a = 0; a < n; ++a)
      for (int b = 0; a + b < n; ++b) {
        emit(P(a, b), P(a + 1, b), P(a, b + 1), C(a + 1.0 / 3, b + 1.0 / 3));
        if (a + b + 2 <= n)
          emit(P(a + 1, b), P(a + 1, b + 1), P(a, b + 1), C(a + 2.0 / 3, b + 2.0 / 3));
      }
  }
  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                    "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + w +
                    "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " + h + "\">\n";
  svg += "<!-- dcurves mesh export: " + std::to_string(count) + " flat triangles from " +
         std::to_string(mesh.triangles.size()) + " mesh triangles -->\n";
  const std::string stroke = " stroke=\"currentColor\" stroke-width=\"" + meshout::number(o.stroke, 3) +
                             "\" stroke-linejoin=\"round\"";
  if (o.stroke > 0 && o.underlay) {
    // Stroked copies under exact fills: the strokes show only in the seams.
    svg += "<g fill=\"currentColor\"" + stroke + ">\n" + body + "</g>\n";
    svg += "<g fill=\"currentColor\">\n" + body + "</g>\n";
  } else {
    svg += "<g fill=\"currentColor\"" + (o.stroke > 0 ? stroke : std::string()) + ">\n" + body + "</g>\n";
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace dcurves
