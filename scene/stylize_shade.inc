// SPDX-License-Identifier: GPL-3.0-or-later
// The shading loop of Stylizer::render (ch. 5 §3), one row. Included twice,
// inside an unnamed namespace: by stylize.cpp with DC_DYNAMIC =
// detail::dynamic_unchecked (SSE2), and by stylize_avx2.cpp with its AVX2
// build and DC_DYNAMIC2 (two pixels a lookup). Their precondition is
// detail::in_range. No include guard.
//
// The row is cut into runs of one object (or of background); each run is
// shaded by its style's own loop, so the per-pixel work is the style's only.
#ifndef DC_INLINE
#define DC_INLINE __attribute__((always_inline))
#endif
inline void shade_row_impl(const detail::ShadeFrame& f, long y) {
  using detail::Quads;
  const GBuffer& g = f.g;
  const StyleOptions& so = f.so;
  const detail::Encoder& enc = f.enc;
  const int width = f.width;
  const std::size_t row = std::size_t(y) * width;
  // Any q: the fast lookup where it is exact, the reference elsewhere.
  const auto checked = [](const Quads& t, const glm::vec3& q, const ZoomCycle& zc) DC_INLINE {
    return detail::in_range(t, q, zc) ? DC_DYNAMIC(t, q, zc) : detail::dynamic(*t.source, q, zc);
  };
  // C' = C·(1 − (1 − C)·(d − 1)), d − 1 = pigment·D + paper·P (ch. 4 §1).
  const auto put_watercolor = [&](std::size_t k, const glm::vec3& lin, float d) DC_INLINE {
    float d1 = so.pigment * d;
    if (f.paper) d1 += so.paper * f.paper_term[k];
    d1 = std::clamp(d1, -1.0f, 1.0f);
    float* c = f.out + 3 * k;
    for (int ch = 0; ch < 3; ++ch) {
      const float e = enc(lin[ch]);
      c[ch] = e * (1.0f - (1.0f - e) * d1);
    }
  };
  for (int x = 0; x < width;) {
    const int o = g.object[row + x];
    int end = x + 1;
    while (end < width && g.object[row + end] == o) ++end;
    if (o < 0) {
      for (; x < end; ++x) {
        float* c = f.out + 3 * (row + x);
        c[0] = f.bg.x, c[1] = f.bg.y, c[2] = f.bg.z;
      }
      continue;
    }
    const detail::Resolved& r = f.resolved[std::size_t(o)];
    // The shading, texture coordinate and zoom cycle of pixel k (§2.2).
    const auto shade = [&](std::size_t k) DC_INLINE { return lambert(g.normal[k], f.light, so.ambient); };
    const auto coords = [&](std::size_t k, glm::vec3& q, ZoomCycle& zc) DC_INLINE {
      q = r.sigma * g.texcoord[k];
      zc = f.fixed ? f.fixed_c : zoom_cycle(g.depth[k] * r.inv_r);
    };
    // D of the object's own texture: q lies in its bounding box, so the
    // range check is one compare (Resolved::max_rate).
    const auto own = [&](const glm::vec3& q, const ZoomCycle& zc) DC_INLINE {
      return zc.rate <= r.max_rate ? DC_DYNAMIC(*r.quads, q, zc) : checked(*r.quads, q, zc);
    };
    switch (r.style) {
      case Style::Lambert:
        for (; x < end; ++x) {
          const std::size_t k = row + x;
          const glm::vec3 lin = r.lin * shade(k);
          float* c = f.out + 3 * k;
          c[0] = enc(lin.x), c[1] = enc(lin.y), c[2] = enc(lin.z);
        }
        break;
      case Style::Toon:
        for (; x < end; ++x) {
          const std::size_t k = row + x;
          const float t = shade(k);
          const float tq = (std::min(std::floor(t * float(so.tones)), float(so.tones - 1)) + 0.5f) / float(so.tones);
          const glm::vec3 lin = r.lin * tq;
          float* c = f.out + 3 * k;
          c[0] = enc(lin.x), c[1] = enc(lin.y), c[2] = enc(lin.z);
        }
        break;
      case Style::Watercolor:
#ifdef DC_DYNAMIC2
        for (; x + 1 < end; x += 2) {
          const std::size_t k = row + x;
          const glm::vec3 qa = r.sigma * g.texcoord[k], qb = r.sigma * g.texcoord[k + 1];
          // The zoom cycles' rate and s (all DC_DYNAMIC2 reads) of both
          // pixels at once; the full cycles where that or the range fails.
          ZoomCycle za, zb;
          bool fast;
          if (f.fixed) {
            za = zb = f.fixed_c;
            fast = za.rate <= r.max_rate;
          } else {
            fast = DC_ZOOM2(g.depth[k] * r.inv_r, g.depth[k + 1] * r.inv_r, za.rate, zb.rate, za.s, zb.s) &&
                   za.rate <= r.max_rate && zb.rate <= r.max_rate;
          }
          float da, db;
          if (fast) {
            DC_DYNAMIC2(*r.quads, qa, za, qb, zb, da, db);
          } else {
            glm::vec3 q;
            coords(k, q, za);
            coords(k + 1, q, zb);
            da = own(qa, za);
            db = own(qb, zb);
          }
          put_watercolor(k, r.lin * shade(k), da);
          put_watercolor(k + 1, r.lin * shade(k + 1), db);
        }
#endif
        for (; x < end; ++x) {
          const std::size_t k = row + x;
          glm::vec3 q;
          ZoomCycle zc;
          coords(k, q, zc);
          put_watercolor(k, r.lin * shade(k), own(q, zc));
        }
        break;
      case Style::Binary:
        for (; x < end; ++x) {
          const std::size_t k = row + x;
          glm::vec3 q;
          ZoomCycle zc;
          coords(k, q, zc);
          const float h = (*r.eq)(own(q, zc));
          const glm::vec3& col = h > shade(k) ? so.ink : f.bg;
          float* c = f.out + 3 * k;
          c[0] = col.x, c[1] = col.y, c[2] = col.z;
        }
        break;
      case Style::Collage:
        for (; x < end; ++x) {
          const std::size_t k = row + x;
          glm::vec3 q;
          ZoomCycle zc;
          coords(k, q, zc);
          const float wob = so.wobble * checked(*r.tone_tex[15], 0.5f * q, zc);
          const int tone = std::clamp(int(std::floor((shade(k) + wob) * float(so.tones))), 0, so.tones - 1);
          f.label[k] = o * 16 + tone;
          const glm::vec3 strip = r.lin * ((float(tone) + 0.5f) / float(so.tones));
          const float d1 = std::clamp(so.pigment * checked(*r.tone_tex[tone], q, zc), -1.0f, 1.0f);
          float* c = f.out + 3 * k;
          for (int ch = 0; ch < 3; ++ch) {
            const float e = enc(strip[ch]);
            c[ch] = e * (1.0f - (1.0f - e) * d1);
          }
        }
        break;
    }
    x = end;
  }
}
