// SPDX-License-Identifier: GPL-3.0-or-later
// Line drawing (thesis ch. 2 §4.3, Fig. 2.11): the edge chains of lifetime
// ≥ level, fitted with Béziers (vectorize/fit.h), as black strokes whose
// width grows with lifetime, so that important (long-lived) structures stand
// out from details.
#include <dcurves/convert/abstract.h>
#include <dcurves/format/memory.h>

#include <dcurves/vectorize/chains.h>
#include "convert_util.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace dcurves {

using convert_detail::check_mask;
using chains::Chain;
using chains::trace_chains;

namespace {

void put(std::string& s, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string t = buf;
  // Trim trailing zeros ("12.50" → "12.5", "3.00" → "3").
  while (!t.empty() && t.back() == '0') t.pop_back();
  if (!t.empty() && t.back() == '.') t.pop_back();
  if (t == "-0") t = "0";
  s += t;
}

}  // namespace

Result<std::string> line_drawing_svg(const Structure& S, const LineDrawingOptions& o) {
  const int w = S.width, h = S.height;
  const std::size_t npx = std::size_t(w) * h;
  if (w <= 0 || h <= 0 || S.edges.size() != npx || S.lifetime.size() != npx)
    return make_error(ErrorCode::Argument, "line_drawing: empty or malformed structure");
  if (!(o.level >= 0) || !std::isfinite(o.level))
    return make_error(ErrorCode::Argument, "line_drawing: level must be >= 0");
  if (!(o.min_width > 0) || !(o.max_width >= o.min_width) || !std::isfinite(o.max_width))
    return make_error(ErrorCode::Argument, "line_drawing: need 0 < min_width <= max_width");
  if (o.despeckle < 1) return make_error(ErrorCode::Argument, "line_drawing: despeckle must be >= 1");
  if (Status s = check_mask(o.mask, w, h, "line_drawing"); !s) return s.error();
  const double N = S.sigmas.empty() ? 1.0 : double(S.sigmas.size());

  // The kept edges: lifetime ≥ level·(1 − mask).
  std::vector<std::uint8_t> keep(npx, 0);
  for (std::size_t p = 0; p < npx; ++p) {
    if (!S.edges[p]) continue;
    const double thr = o.mask.empty() ? o.level : o.level * (1.0 - o.mask[p]);
    keep[p] = o.level <= 0 || S.lifetime[p] >= thr;
  }
  std::vector<Chain> chains = trace_chains(keep.data(), w, h, o.despeckle);

  struct Stroke {
    double width;
    std::string d;
  };
  std::vector<Stroke> strokes;
  strokes.reserve(chains.size());
  std::vector<Vec2> pts;
  std::vector<float> lives;
  for (const Chain& ch : chains) {
    if (ch.pixels.size() < 2) continue;
    pts.clear();
    lives.clear();
    for (const auto& px : ch.pixels) {
      pts.emplace_back(px.x + 0.5, px.y + 0.5);
      lives.push_back(S.lifetime[std::size_t(px.y) * w + px.x]);
    }
    std::nth_element(lives.begin(), lives.begin() + lives.size() / 2, lives.end());
    const double life = lives[lives.size() / 2];
    auto fit = fit_chain(pts, ch.closed, o.fit);
    if (!fit) return fit.error();
    const auto& P = fit->points;
    Stroke s;
    s.width = std::max(o.min_width, o.max_width * life / N);
    s.d = "M";
    put(s.d, P[0].x);
    s.d += ' ';
    put(s.d, P[0].y);
    for (std::size_t k = 1; k + 2 < P.size(); k += 3) {
      s.d += " C";
      for (int m = 0; m < 3; ++m) {
        if (m) s.d += ' ';
        put(s.d, P[k + m].x);
        s.d += ' ';
        put(s.d, P[k + m].y);
      }
    }
    if (fit->closed) s.d += " Z";
    strokes.push_back(std::move(s));
  }
  // Thin strokes first, so that the important ones are drawn on top.
  std::stable_sort(strokes.begin(), strokes.end(),
                   [](const Stroke& a, const Stroke& b) { return a.width < b.width; });

  std::string svg;
  svg.reserve(64 * strokes.size() + 512);
  svg += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + std::to_string(w) +
         "\" height=\"" + std::to_string(h) + "\" viewBox=\"0 0 " + std::to_string(w) + " " +
         std::to_string(h) + "\">\n";
  svg += "<!-- dcurves abstract, line drawing: edge chains, stroke width proportional to lifetime "
         "(thesis ch. 2 4.3) -->\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<g fill=\"none\" stroke=\"black\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  for (const Stroke& s : strokes) {
    svg += "<path stroke-width=\"";
    put(svg, s.width);
    svg += "\" d=\"" + s.d + "\"/>\n";
  }
  svg += "</g>\n</svg>\n";
  return svg;
}

Result<std::string> line_drawing(const Image& photo, const LineDrawingOptions& o,
                                 const ProgressFn& progress) {
  if (Status s = check_mask(o.mask, photo.width, photo.height, "line_drawing"); !s) return s.error();
  if (Status m = check_memory(estimate_bytes(kAbstractBytesPerPixel, photo.width, photo.height), photo.width,
                              photo.height, "abstract");
      !m)
    return m.error();
  StructureOptions so = o.structure;
  so.threads = o.threads;
  auto S = extract_structure(photo, so, progress);
  if (!S) return S.error();
  return line_drawing_svg(*S, o);
}

}  // namespace dcurves
