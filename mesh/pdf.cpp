// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh as a one-page PDF: a free-form Gouraud-shaded triangle mesh
// (PDF 1.4 reference §4.6.3, shading type 4) painted by `sh`.
#include "raster_mesh.h"

#include <dcurves/mesh/outputs.h>

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace dcurves {

namespace {

constexpr double kMaxPage = 14400;  // pt: the usual viewer limit per side

void put_be(std::string& s, std::uint64_t v, int bytes) {
  for (int b = bytes - 1; b >= 0; --b) s.push_back(char((v >> (8 * b)) & 0xff));
}

}  // namespace

Result<std::string> write_mesh_pdf(const Mesh& mesh, const PdfOptions& o) {
  if (Status st = meshout::check_mesh(mesh); !st) return st.error();
  if (o.threads < 0) return make_error(ErrorCode::Argument, "threads must not be negative");
  if (mesh.triangles.empty()) return make_error(ErrorCode::Argument, "mesh: no triangles");
  auto colors = export_colors(mesh, o.blur, o.threads);
  if (!colors) return colors.error();

  const double cw = mesh.canvas.width, ch = mesh.canvas.height;
  const double s = std::min(1.0, kMaxPage / std::max(cw, ch));  // pt per canvas px
  const std::string pw = meshout::number(cw * s, 4), ph = meshout::number(ch * s, 4);

  // Vertex records: flag (8 bits), x, y (32 bits, 0..2^32-1 over the page
  // box, y up), r, g, b (16 bits); three per triangle, every flag 0.
  std::string data;
  data.reserve(mesh.triangles.size() * 3 * 15);
  constexpr double kMaxCoord = 4294967295.0;
  for (const auto& t : mesh.triangles)
    for (std::uint32_t v : t) {
      const Vec2 p = mesh.positions[v];
      const Rgb& c = (*colors)[v];
      data.push_back(0);
      put_be(data, std::uint64_t(std::llround(std::clamp(p.x / cw, 0.0, 1.0) * kMaxCoord)), 4);
      put_be(data, std::uint64_t(std::llround(std::clamp(1.0 - p.y / ch, 0.0, 1.0) * kMaxCoord)), 4);
      for (int q = 0; q < 3; ++q)
        put_be(data, std::uint64_t(std::lround(std::clamp(double(c[q]), 0.0, 1.0) * 65535)), 2);
    }
  std::string filter;
  if (o.compress) {
    uLongf n = compressBound(uLong(data.size()));
    std::string z(n, '\0');
    if (compress2(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(data.data()),
                  uLong(data.size()), 6) != Z_OK)
      return make_error(ErrorCode::Internal, "pdf: zlib compression failed");
    z.resize(n);
    data = std::move(z);
    filter = " /Filter /FlateDecode";
  }

  std::string pdf = "%PDF-1.4\n%\xe2\xe3\xcf\xd3\n";
  std::vector<std::size_t> offset;
  auto object = [&](const std::string& body) {
    offset.push_back(pdf.size());
    pdf += std::to_string(offset.size()) + " 0 obj\n" + body + "\nendobj\n";
  };
  const std::string content = "/Sh0 sh\n";
  object("<< /Type /Catalog /Pages 2 0 R >>");
  object("<< /Type /Pages /Kids [3 0 R] /Count 1 >>");
  object("<< /Type /Page /Parent 2 0 R /MediaBox [0 0 " + pw + " " + ph +
         "] /Resources << /Shading << /Sh0 5 0 R >> >> /Contents 4 0 R >>");
  object("<< /Length " + std::to_string(content.size()) + " >>\nstream\n" + content + "endstream");
  object("<< /ShadingType 4 /ColorSpace /DeviceRGB /BitsPerCoordinate 32 /BitsPerComponent 16"
         " /BitsPerFlag 8 /Decode [0 " + pw + " 0 " + ph + " 0 1 0 1 0 1]" + filter +
         " /Length " + std::to_string(data.size()) + " >>\nstream\n" + data + "\nendstream");
  object("<< /Producer (dcurves) >>");
  const std::size_t xref = pdf.size();
  pdf += "xref\n0 " + std::to_string(offset.size() + 1) + "\n0000000000 65535 f \n";
  for (std::size_t off : offset) {
    char line[24];
    std::snprintf(line, sizeof line, "%010zu 00000 n \n", off);
    pdf += line;
  }
  pdf += "trailer\n<< /Size " + std::to_string(offset.size() + 1) +
         " /Root 1 0 R /Info 6 0 R >>\nstartxref\n" + std::to_string(xref) + "\n%%EOF\n";
  return pdf;
}

}  // namespace dcurves
