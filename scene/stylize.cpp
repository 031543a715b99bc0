// SPDX-License-Identifier: GPL-3.0-or-later
// Coherent stylization with dynamic solid textures (thesis Part III ch. 5 §3;
// contract in include/dcurves/scene/stylize.h).
#include <dcurves/scene/stylize.h>

#include <dcurves/convert/watercolor.h>
#include <dcurves/core/parallel.h>

#include "solid_sample.h"
#include "stylize_parts.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>

namespace dcurves::scene {
namespace {

float srgb_decode(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
glm::vec3 decode(const glm::vec3& c) { return {srgb_decode(c.x), srgb_decode(c.y), srgb_decode(c.z)}; }
// f(y) for every row, in parallel chunks of 4 rows.
template <class F>
void for_rows(int height, int threads, F&& f) {
  parallel_for(std::size_t(height), 4, [&](std::size_t b, std::size_t e) {
    for (std::size_t y = b; y < e; ++y) f(long(y));
  }, threads);
}

bool check_style(const StyleOptions& o, std::string& why) {
  if (!(o.texture_scale >= 0.0f && o.texture_scale < 1e6f)) why = "texture scale must be positive (0: the style's)";
  else if (o.tones < 2 || o.tones > 16) why = "tones must be 2 to 16";
  else if (!(o.pigment >= 0 && o.pigment <= 10) || !(o.paper >= 0 && o.paper <= 10))
    why = "pigment and paper strengths must be 0 to 10";
  else if (!(o.ambient >= 0 && o.ambient <= 1)) why = "ambient must be 0 to 1";
  else if (!(o.wobble >= 0 && o.wobble <= 1)) why = "wobble must be 0 to 1";
  else if (!(o.border >= 0 && o.border <= 64)) why = "border must be 0 to 64 pixels";
  else if (!(o.fixed_depth >= 0 && o.fixed_depth < 1e30f)) why = "fixed depth must be 0 or positive";
  else return true;
  return false;
}

}  // namespace

namespace {
#define DC_DYNAMIC detail::dynamic_unchecked
#include "stylize_shade.inc"
#undef DC_DYNAMIC
}  // namespace

const detail::Encoder& detail::encoder() {
  static const Encoder e;
  return e;
}

void detail::shade_row_baseline(const ShadeFrame& f, long y) { shade_row_impl(f, y); }

detail::ShadeRow detail::shade_rows() {
#if DCURVES_HAVE_AVX2
  if (cpu_runs_avx2()) return &shade_row_avx2;
#endif
  return &shade_row_baseline;
}

Result<Style> parse_style(const std::string& name) {
  static const std::pair<const char*, Style> kNames[] = {{"lambert", Style::Lambert}, {"toon", Style::Toon},
                                                         {"watercolor", Style::Watercolor}, {"binary", Style::Binary},
                                                         {"collage", Style::Collage}};
  for (const auto& [n, s] : kNames)
    if (name == n) return s;
  return make_error(ErrorCode::Argument,
                    "unknown style '" + name + "' (lambert, toon, watercolor, binary or collage)");
}

const char* style_name(Style style) {
  switch (style) {
    case Style::Lambert: return "lambert";
    case Style::Toon: return "toon";
    case Style::Watercolor: return "watercolor";
    case Style::Binary: return "binary";
    case Style::Collage: return "collage";
  }
  return "?";
}

struct Stylizer::Impl {
  StylizeOptions opt;
  Rasterizer raster;
  GBuffer g;
  StylizeStats stats;
  std::map<std::string, std::unique_ptr<SolidTexture>> textures;
  std::map<std::string, std::unique_ptr<Equalizer>> equalizers;
  std::map<const SolidTexture*, std::unique_ptr<detail::Quads>> quads;
  GreyTexture paper;
  std::vector<float> paper_term;  // paper · P(x, y), for the frame size
  int paper_w = 0, paper_h = 0;
  std::vector<std::int32_t> label;  // collage: object·16 + tone, −1 background
  std::vector<std::uint8_t> border;
  std::vector<detail::Resolved> resolved;

  Result<const SolidTexture*> texture(const std::string& name, int variant) {
    const std::string key = name + "#" + std::to_string(variant);
    if (auto it = textures.find(key); it != textures.end()) return it->second.get();
    const std::uint64_t seed = opt.seed * 1000 + std::uint64_t(variant);
    SolidTexture t;
    if (name == "noise") {
      // 4, 8 and 16 cells per period on 32³ texels (small: the lookups are
      // bound by memory); the collage's tone textures differ in grain.
      static const int kCell[3] = {8, 4, 16};
      static const int kOctaves[3] = {3, 2, 4};
      t = *solid_noise(32, kCell[variant % 3], kOctaves[variant % 3], 0.5, seed);
    } else if (name == "hatching") {
      t = solid_hatching(32, 4);
    } else if (name == "stipple") {
      t = solid_stipple(32, 4, seed);
    } else if (name == "checker") {
      t = solid_checker(32, 4);
    } else if (name == "wobble") {
      t = *solid_noise(32, 16, 1, 0.5, seed + 77);
    } else {
      auto r = read_solid_texture(name);
      if (!r) return r.error();
      t = std::move(*r);
    }
    auto p = std::make_unique<SolidTexture>(std::move(t));
    const SolidTexture* raw = p.get();
    textures.emplace(key, std::move(p));
    return raw;
  }

  const detail::Quads* quad(const SolidTexture* t) {
    auto& q = quads[t];
    if (!q) q = std::make_unique<detail::Quads>(detail::make_quads(*t));
    return q.get();
  }

  const Equalizer* equalize(const SolidTexture* t, const std::string& key) {
    auto& e = equalizers[key];
    if (!e) e = std::make_unique<Equalizer>(equalizer(*t, opt.style.mapping));
    return e.get();
  }

  void make_paper(int w, int h) {
    if (paper_w == w && paper_h == h) return;
    if (paper.v.empty()) paper = paper_texture(opt.seed + 100);
    paper_term.resize(std::size_t(w) * h);
    const float inv = 1.0f / std::max(opt.paper_scale, 1e-3f);
    const int pw = paper.width, ph = paper.height;
    for_rows(h, opt.threads, [&](long y) {
      for (int x = 0; x < w; ++x) {
        // Bilinear, periodic, texel centres at integers.
        const float u = float(x) * inv, v = float(y) * inv;
        const float fu = std::floor(u), fv = std::floor(v);
        const float a = u - fu, b = v - fv;
        const int i0 = ((int(fu) % pw) + pw) % pw, j0 = ((int(fv) % ph) + ph) % ph;
        const int i1 = (i0 + 1) % pw, j1 = (j0 + 1) % ph;
        const auto P = [&](int i, int j) { return paper.v[std::size_t(j) * pw + i]; };
        const float val = (1 - b) * ((1 - a) * P(i0, j0) + a * P(i1, j0)) + b * ((1 - a) * P(i0, j1) + a * P(i1, j1));
        paper_term[std::size_t(y) * w + x] = val;
      }
    });
    paper_w = w;
    paper_h = h;
  }

  Status resolve(const Scene& scene) {
    resolved.assign(scene.objects.size(), {});
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
      const Object& obj = scene.objects[o];
      StyleOptions so = opt.style;
      if (!obj.style.style.empty()) {
        auto s = parse_style(obj.style.style);
        if (!s) return make_error(ErrorCode::Argument, obj.name + ": " + s.error().message);
        so.style = *s;
      }
      if (!obj.style.texture.empty()) so.texture = obj.style.texture;
      if (obj.style.texture_scale >= 0) so.texture_scale = obj.style.texture_scale;
      if (obj.style.color.x >= 0) so.color = obj.style.color;
      std::string why;
      if (!check_style(so, why)) return make_error(ErrorCode::Argument, (obj.name.empty() ? "" : obj.name + ": ") + why);
      detail::Resolved& r = resolved[o];
      r.style = so.style;
      // Radii: object space (of the texture coordinates) and world space.
      const std::vector<glm::vec3>& tc = obj.rest.empty() ? obj.mesh.positions : obj.rest;
      Box ob, wb;
      for (const glm::vec3& p : tc) {
        ob.lo = glm::min(ob.lo, p);
        ob.hi = glm::max(ob.hi, p);
      }
      for (const glm::vec3& p : obj.mesh.positions) {
        const glm::vec3 w = glm::vec3(obj.model * glm::vec4(p, 1.0f));
        wb.lo = glm::min(wb.lo, w);
        wb.hi = glm::max(wb.hi, w);
      }
      const float ro = std::max(ob.radius(), 1e-20f), rw = std::max(wb.radius(), 1e-20f);
      const float scale = so.texture_scale > 0 ? so.texture_scale : so.style == Style::Binary ? 6.0f : 2.0f;
      r.sigma = scale / ro;
      r.inv_r = 1.0f / rw;
      r.lin = decode(glm::clamp(so.color, 0.0f, 1.0f));
      const std::string name =
          !so.texture.empty() ? so.texture : so.style == Style::Binary ? std::string("hatching") : std::string("noise");
      if (so.style == Style::Lambert || so.style == Style::Toon) continue;
      auto t = texture(name, 0);
      if (!t) return t.error();
      r.tex = *t;
      r.quads = quad(r.tex);
      {
        // in_range() for every q = sigma·p, p in the box: |q|·rate·n < 2^24
        // (half in_range's bound, for rounding).
        const float pm = std::max({std::fabs(ob.lo.x), std::fabs(ob.lo.y), std::fabs(ob.lo.z),
                                   std::fabs(ob.hi.x), std::fabs(ob.hi.y), std::fabs(ob.hi.z)});
        const float qm = std::max(r.sigma * pm, 1e-30f);
        r.max_rate = 16777216.0f / (qm * float(1 << r.quads->shift));
      }
      if (so.style == Style::Binary) r.eq = equalize(r.tex, name + "#0");
      if (so.style == Style::Collage) {
        for (int m = 0; m < so.tones; ++m) {
          auto tt = texture(name, m);
          if (!tt) return tt.error();
          r.tone_tex[m] = quad(*tt);
        }
        auto w = texture("wobble", 0);
        if (!w) return w.error();
        r.tone_tex[15] = quad(*w);  // the wobble noise
      }
    }
    return {};
  }
};

Stylizer::Stylizer(StylizeOptions options) : impl_(std::make_unique<Impl>()) { impl_->opt = std::move(options); }
Stylizer::~Stylizer() = default;
Stylizer::Stylizer(Stylizer&&) noexcept = default;
Stylizer& Stylizer::operator=(Stylizer&&) noexcept = default;
const GBuffer& Stylizer::gbuffer() const { return impl_->g; }
const StylizeStats& Stylizer::stats() const { return impl_->stats; }

Status Stylizer::render(const Scene& scene, const Camera& camera, int width, int height, Image& out) {
  Impl& m = *impl_;
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  RasterOptions ro = m.opt.raster;
  if (ro.threads == 0) ro.threads = m.opt.threads;
  if (Status st = m.raster.render(scene, camera, width, height, m.g, ro); !st) return st;
  m.stats.raster = m.raster.stats();
  const auto t1 = clock::now();
  if (Status st = m.resolve(scene); !st) return st;
  const StyleOptions& so = m.opt.style;
  bool any_watercolor = false, any_collage = false;
  for (const detail::Resolved& r : m.resolved) {
    any_watercolor |= r.style == Style::Watercolor;
    any_collage |= r.style == Style::Collage;
  }
  // Paper strength 0: the grain is not read (nor made).
  const bool paper = any_watercolor && so.paper > 0.0f;
  if (paper) m.make_paper(width, height);
  const std::size_t npx = std::size_t(width) * height;
  out.width = width;
  out.height = height;
  out.rgb.resize(3 * npx);
  if (any_collage) m.label.assign(npx, -1);
  const glm::vec3 light = default_light(camera);
  const GBuffer& g = m.g;
  const bool fixed = so.mapping == Mapping::Fixed;
  const ZoomCycle fixed_c = so.fixed_depth > 0 ? zoom_cycle(so.fixed_depth) : detail::fixed_cycle();
  detail::ShadeFrame f{width, g, m.resolved, so, detail::encoder(), light, fixed, fixed_c, so.background, paper,
                       paper ? m.paper_term.data() : nullptr, any_collage ? m.label.data() : nullptr,
                       out.rgb.data()};
  const auto shade = detail::shade_rows();
  for_rows(height, m.opt.threads, [&](long y) { shade(f, y); });
  if (any_collage && so.border > 0.0f) {
    // White border: a pixel whose disk of radius `border` holds another label
    // (object, tone) than its own, where its own is a collage strip.
    const int rad = int(std::ceil(so.border));
    const float r2 = so.border * so.border;
    for_rows(height, m.opt.threads, [&](long y) {
      for (int x = 0; x < width; ++x) {
        const std::size_t k = std::size_t(y) * width + x;
        const int l = m.label[k];
        if (l < 0) continue;
        bool edge = false;
        for (int dy = -rad; dy <= rad && !edge; ++dy) {
          const long yy = y + dy;
          if (yy < 0 || yy >= height) continue;
          for (int dx = -rad; dx <= rad; ++dx) {
            const int xx = x + dx;
            if (xx < 0 || xx >= width || float(dx * dx + dy * dy) > r2) continue;
            const int l2 = m.label[std::size_t(yy) * width + xx];
            if (l2 != l && l2 >= 0) { edge = true; break; }
          }
        }
        if (edge) {
          float* c = out.rgb.data() + 3 * k;
          c[0] = c[1] = c[2] = 1.0f;
        }
      }
    });
  }
  const auto t2 = clock::now();
  m.stats.raster_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  m.stats.shade_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return {};
}

Status Stylizer::texture_image(const Scene& scene, std::vector<float>& out, std::vector<float>* variance) {
  Impl& m = *impl_;
  if (m.resolved.size() != scene.objects.size())
    if (Status st = m.resolve(scene); !st) return st;
  const GBuffer& g = m.g;
  out.assign(g.object.size(), 0.0f);
  const bool fixed = m.opt.style.mapping == Mapping::Fixed;
  const float fd = m.opt.style.fixed_depth;
  const ZoomCycle fixed_c = fd > 0 ? zoom_cycle(fd) : detail::fixed_cycle();
  for (std::size_t k = 0; k < out.size(); ++k) {
    const int o = g.object[k];
    if (o < 0) continue;
    const detail::Resolved& r = m.resolved[std::size_t(o)];
    if (!r.tex) continue;
    const ZoomCycle zc = fixed ? fixed_c : zoom_cycle(g.depth[k] * r.inv_r);
    out[k] = detail::dynamic(*r.quads, r.sigma * g.texcoord[k], zc);
  }
  if (variance) {
    variance->assign(g.object.size(), 0.0f);
    std::map<const SolidTexture*, std::vector<float>> tables;
    for (std::size_t k = 0; k < out.size(); ++k) {
      const int o = g.object[k];
      if (o < 0 || !m.resolved[std::size_t(o)].tex) continue;
      const detail::Resolved& r = m.resolved[std::size_t(o)];
      std::vector<float>& t = tables[r.tex];
      if (t.empty()) {
        t.resize(65);
        for (int i = 0; i <= 64; ++i) {
          const ZoomCycle zc = fixed ? fixed_c : zoom_cycle(std::exp2(float(i) / 64.0f * 0.999999f));
          std::uint64_t h = 12345;
          double s1 = 0, s2 = 0;
          for (int n = 0; n < 4096; ++n) {
            glm::vec3 q;
            for (int c = 0; c < 3; ++c) {
              h = h * 6364136223846793005ull + 1442695040888963407ull;
              q[c] = float(h >> 40) / float(1 << 24) * 16.0f;
            }
            const double v = detail::dynamic(*r.tex, q, zc);
            s1 += v, s2 += v * v;
          }
          t[i] = float(s2 / 4096 - (s1 / 4096) * (s1 / 4096));
        }
      }
      const ZoomCycle zc = fixed ? fixed_c : zoom_cycle(g.depth[k] * r.inv_r);
      const float x = zc.s * 64.0f;
      const int i = std::min(int(x), 63);
      (*variance)[k] = t[i] + (x - float(i)) * (t[i + 1] - t[i]);
    }
  }
  return {};
}

Result<Image> stylize(const Scene& scene, const Camera& camera, int width, int height, const StylizeOptions& options) {
  Stylizer s(options);
  Image img;
  if (Status st = s.render(scene, camera, width, height, img); !st) return st.error();
  return img;
}

}  // namespace dcurves::scene
