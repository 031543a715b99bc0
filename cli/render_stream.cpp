// SPDX-License-Identifier: GPL-3.0-or-later
// Streamed renders (render_stream.h).
#include "render_stream.h"

#include <dcurves/image/image_stream.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace dcurves::cli {

namespace {

std::string lower_ext(const std::string& path) {
  const auto dot = path.rfind('.');
  const auto slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// Tiles of at most about `side` px a side.
Tile grid(int w, int h, int side) { return Tile{0, 0, std::max(1, (w + side - 1) / side), std::max(1, (h + side - 1) / side)}; }

// Renders the W x H image of `ro` tile by tile, band by band, each tile to
// `put(tile, x0, y0)`.
template <class Put>
Status render_tiles(Renderer& r, const Document& doc, RenderOptions ro, int w, int h, int side,
                    std::shared_ptr<const RenderPlan> plan, ProgressReporter* progress, long long& done,
                    Put&& put) {
  const Tile g = grid(w, h, side);
  ro.progress = progress ? progress->render_fn() : nullptr;
  if (g.cols * g.rows == 1) {
    auto img = r.render(doc, ro);
    if (!img) return img.error();
    if (img->width != w || img->height != h)
      return make_error(ErrorCode::Internal, "render: a " + std::to_string(img->width) + "x" + std::to_string(img->height) +
                                                 " image where " + std::to_string(w) + "x" + std::to_string(h) + " was planned");
    if (Status s = put(*img, 0, 0); !s) return s;
    if (progress) progress->group_update(++done);
    return Ok{};
  }
  if (!plan) {
    auto p = make_plan(doc, ro);
    if (!p) return p.error();
    plan = std::make_shared<const RenderPlan>(std::move(*p));
  }
  ro.plan = plan;
  for (int row = 0; row < g.rows; ++row)
    for (int col = 0; col < g.cols; ++col) {
      ro.tile = Tile{col, row, g.cols, g.rows};
      auto rect = tile_rect(*ro.tile, w, h);
      if (!rect) return rect.error();
      auto img = r.render(doc, ro);
      if (!img) return img.error();
      if (Status s = put(*img, rect->x0, rect->y0); !s) return s;
      if (progress) progress->group_update(++done);
    }
  return Ok{};
}

long long tile_count(int w, int h, int side) {
  const Tile g = grid(w, h, side);
  return (long long)g.cols * g.rows;
}

// The box-filtered image (factor f, partial boxes at the right and bottom).
Image shrink(const Image& src, int f, int w, int h) {
  Image d;
  d.width = w, d.height = h;
  d.rgb.assign(std::size_t(w) * h * 3, 0.f);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      double s[3] = {0, 0, 0};
      int n = 0;
      for (int y = i * f; y < std::min(src.height, (i + 1) * f); ++y)
        for (int x = j * f; x < std::min(src.width, (j + 1) * f); ++x, ++n)
          for (int c = 0; c < 3; ++c) s[c] += src.rgb[(std::size_t(y) * src.width + x) * 3 + c];
      for (int c = 0; c < 3; ++c) d.rgb[(std::size_t(i) * w + j) * 3 + c] = float(s[c] / std::max(1, n));
    }
  return d;
}

// The options that render a w x h level of the image of `ro`: its longer
// side given, the other from the aspect ratio (rounded, so it may differ
// from the level's ceil(H / 2^k) by 1 px; fit() crops or repeats that
// edge). *rw, *rh: the size they render.
Result<RenderOptions> level_options(const Document& doc, RenderOptions ro, int w, int h, bool top, int* rw,
                                    int* rh) {
  if (!top) {
    ro.scale = 0;
    ro.width = w >= h ? w : 0;
    ro.height = w >= h ? 0 : h;
  }
  RenderOptions tiled = ro;
  if (!tiled.viewport) tiled.tile = Tile{};  // a tiled image's limit: any area
  auto s = output_size(doc, tiled);
  if (!s) return s.error();
  if (std::abs(s->width - w) > 1 || std::abs(s->height - h) > 1)
    return make_error(ErrorCode::Internal, "Deep Zoom: the render size " + std::to_string(s->width) + "x" +
                                               std::to_string(s->height) + " is not the level's " + std::to_string(w) +
                                               "x" + std::to_string(h));
  *rw = s->width, *rh = s->height;
  return ro;
}

// A tile at (x0, y0) of a rw x rh render, made to fit a w x h level: the
// right and bottom edges cropped, or their last column/row repeated.
Image fit(const Image& t, int x0, int y0, int rw, int rh, int w, int h) {
  const bool right = x0 + t.width == rw, bottom = y0 + t.height == rh;
  const int tw = right ? w - x0 : t.width, th = bottom ? h - y0 : t.height;
  if (tw == t.width && th == t.height) return t;
  Image d;
  d.width = tw, d.height = th;
  d.rgb.resize(std::size_t(tw) * th * 3);
  for (int i = 0; i < th; ++i)
    for (int j = 0; j < tw; ++j)
      for (int c = 0; c < 3; ++c)
        d.rgb[(std::size_t(i) * tw + j) * 3 + c] =
            t.rgb[(std::size_t(std::min(i, t.height - 1)) * t.width + std::min(j, t.width - 1)) * 3 + c];
  return d;
}

Result<StreamStats> render_dzi(const Document& doc, const RenderOptions& ro, const std::string& path,
                               const ImageWriteOptions& wo, int side, std::shared_ptr<const RenderPlan> plan,
                               ProgressReporter* progress, int W, int H) {
  auto writer = DeepZoomWriter::create(path, W, H, {}, wo.force);
  if (!writer) return writer.error();
  const auto levels = deep_zoom_levels(W, H);
  const int top = int(levels.size()) - 1;
  // Levels under kMinLevel px a side are too small for the colour sources
  // of the default offset (3 px); where their own render fails they are
  // box-filtered from the smallest level rendered.
  constexpr int kMinLevel = 64;
  long long total = 0;
  for (const auto& L : levels) total += tile_count(L.width, L.height, side);  // (±1 px: the same grid)
  if (progress) progress->group("tile", total, "tile");
  StreamStats st{W, H, 0};
  long long done = 0;
  Renderer r;
  r.warm_start = false;
  // Top level first (the largest, and its plan may be given), then down.
  std::optional<Image> small_base;  // the smallest rendered level below kMinLevel·2
  int small_level = -1;
  for (int l = top; l >= 0; --l) {
    const DeepZoomLevel& L = levels[std::size_t(l)];
    if (Status s = (*writer)->begin_level(l); !s) return s.error();
    int rw = 0, rh = 0;
    auto lo = level_options(doc, ro, L.width, L.height, l == top, &rw, &rh);
    auto put = [&](const Image& t, int x, int y) -> Status {
      if (x + t.width == rw && rw > L.width && t.width <= rw - L.width) return Ok{};  // nothing left of it
      if (y + t.height == rh && rh > L.height && t.height <= rh - L.height) return Ok{};
      return (*writer)->write(fit(t, x, y, rw, rh, L.width, L.height), x, y);
    };
    Status s = lo ? Status(Ok{}) : Status(lo.error());
    const bool keep = std::max(L.width, L.height) < 2 * kMinLevel;
    if (s) {
      if (keep) {
        // Small: rendered whole, kept for the levels below that cannot be.
        RenderOptions one = *lo;
        one.progress = progress ? progress->render_fn() : nullptr;
        auto img = r.render(doc, one);
        if (img) {
          if (Status w = put(*img, 0, 0); !w) return w.error();
          if (progress) progress->group_update(++done);
          small_base = std::move(*img);
          small_level = l;
          ++st.tiles;
          continue;
        }
        s = img.error();
      } else {
        s = render_tiles(r, doc, *lo, rw, rh, side, l == top ? plan : nullptr, progress, done, put);
        st.tiles += tile_count(rw, rh, side);
        if (s) continue;
      }
    }
    if (!(std::max(L.width, L.height) < kMinLevel && small_base)) return s.error();
    const Image img = shrink(*small_base, 1 << (small_level - l), L.width, L.height);
    if (Status w = (*writer)->write(img, 0, 0); !w) return w.error();
    if (progress) progress->group_update(++done);
  }
  if (Status s = (*writer)->commit(); !s) return s.error();
  return st;
}

}  // namespace

bool can_stream(const std::string& path) {
  const std::string e = lower_ext(path);
  return e == ".png" || e == ".tif" || e == ".tiff" || e == ".dzi";
}

Result<StreamStats> render_streamed(const Document& doc, const RenderOptions& ro, const std::string& path,
                                    const ImageWriteOptions& wo, int side, std::shared_ptr<const RenderPlan> plan,
                                    ProgressReporter* progress) {
  RenderOptions tiled = ro;
  if (!tiled.viewport) tiled.tile = Tile{};  // a tiled image's limit: any area
  auto size = output_size(doc, tiled);
  if (!size) return size.error();
  const int W = size->width, H = size->height;
  if (lower_ext(path) == ".dzi") return render_dzi(doc, ro, path, wo, side, std::move(plan), progress, W, H);
  auto writer = ImageStreamWriter::create(path, W, H, wo);
  if (!writer) return writer.error();
  if (progress) progress->group("tile", tile_count(W, H, side), "tile");
  Renderer r;
  r.warm_start = false;
  long long done = 0;
  Status s = render_tiles(r, doc, ro, W, H, side, std::move(plan), progress, done,
                          [&](const Image& t, int x, int y) { return (*writer)->write(t, x, y); });
  if (!s) return s.error();
  if (Status c = (*writer)->commit(); !c) return c.error();
  return StreamStats{W, H, done};
}

}  // namespace dcurves::cli
