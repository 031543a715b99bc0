// SPDX-License-Identifier: GPL-3.0-or-later
// Hostile curve soups for the FEM mesher, shared by the stress test
// (tests/test_mesh_build.cpp, from a seeded generator) and the fuzz target
// (tests/fuzz/fuzz_mesh_soup.cpp, from the fuzz bytes). Each curve is one of:
// a random cubic, an exact or reversed duplicate of an earlier curve
// (coincident), a copy shifted by 10^-k px or turned by 10^-k rad
// (near-parallel, nearly coincident after the mesher's 1/1024 px snapping),
// a collinear overlapping line, a circle tangent to an earlier circle or a
// line tangent to it, or a fan of lines through one point at 10^-k rad
// (crossings at tiny angles).
#pragma once

#include <dcurves/format/document.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace dcurves::soup {

// `next()` returns numbers in [0, 1).
// `reach` (0, 1]: the largest extent of a random cubic, line or fan as a
// fraction of the canvas diagonal; 1 makes every curve cross most others
// (O(n^2) crossings), small values give the density of real files.
template <class Next>
Document make_soup(double W, double H, std::size_t curves, Next&& next, double reach = 1) {
  auto u = [&] { return std::clamp(double(next()), 0.0, 0.999999); };
  auto pick = [&](std::size_t n) { return std::min(n - 1, std::size_t(u() * double(n))); };
  auto pt = [&] { return Vec2(-0.1 * W + 1.2 * W * u(), -0.1 * H + 1.2 * H * u()); };
  const double R = reach * std::hypot(W, H);
  auto near = [&](Vec2 p) { return p + Vec2(R * (u() - 0.5), R * (u() - 0.5)); };
  auto rgb = [&] { return Rgb(u(), u(), u()); };
  auto line = [](Vec2 a, Vec2 b) {
    Curve c;
    c.points = {a, a + (b - a) / 3.0, a + (b - a) * (2.0 / 3.0), b};
    return c;
  };
  auto circle = [](Vec2 c, double r) {
    const double k = 0.5522847498307936 * r;
    Curve cv;
    cv.points = {c + Vec2(r, 0),   c + Vec2(r, k),   c + Vec2(k, r),   c + Vec2(0, r),  c + Vec2(-k, r),
                 c + Vec2(-r, k),  c + Vec2(-r, 0),  c + Vec2(-r, -k), c + Vec2(-k, -r), c + Vec2(0, -r),
                 c + Vec2(k, -r),  c + Vec2(r, -k),  c + Vec2(r, 0)};
    cv.closed = true;
    return cv;
  };
  std::vector<std::pair<Vec2, double>> circles;  // centre, radius
  Document d;
  d.canvas = {W, H};
  while (d.curves.size() < curves) {
    const double kind = u();
    const double tiny = std::pow(10.0, -1.0 - 9.0 * u());  // 1e-1 .. 1e-10
    Curve c;
    if (d.curves.empty() || kind < 0.25) {  // random cubic path, 1-3 segments
      const Vec2 o = pt();
      c.points.push_back(o);
      const int segs = 1 + int(u() * 3);
      for (int s = 0; s < 3 * segs; ++s) c.points.push_back(reach >= 1 ? pt() : near(o));
    } else if (kind < 0.35) {  // coincident, maybe reversed
      c = d.curves[pick(d.curves.size())];
      if (u() < 0.5) std::reverse(c.points.begin(), c.points.end());
    } else if (kind < 0.5) {  // shifted or turned by a tiny amount
      c = d.curves[pick(d.curves.size())];
      const Vec2 o = c.points[0];
      const double a = u() < 0.5 ? tiny : 0, ca = std::cos(a), sa = std::sin(a);
      const Vec2 shift = a == 0 ? Vec2(tiny * (u() - 0.5), tiny * (u() - 0.5)) : Vec2(0);
      for (Vec2& p : c.points) {
        const Vec2 q = p - o;
        p = o + Vec2(ca * q.x - sa * q.y, sa * q.x + ca * q.y) + shift;
      }
    } else if (kind < 0.6) {  // collinear overlap of a straight line
      const Vec2 a = pt(), b = reach >= 1 ? pt() : near(a);
      d.curves.push_back(line(a, b));
      if (d.curves.size() == curves) break;
      const double t0 = u() - 0.5, t1 = 0.5 + u();
      c = line(a + t0 * (b - a), a + t1 * (b - a));
    } else if (kind < 0.75) {  // a circle, or one tangent to an earlier circle or a line tangent to it
      if (circles.empty() || u() < 0.3) {
        const Vec2 ce = pt();
        const double r = 0.5 + 0.2 * std::min(reach, 1.0) * std::min(W, H) * u();
        circles.push_back({ce, r});
        c = circle(ce, r);
      } else {
        const auto [ce, r] = circles[pick(circles.size())];
        const double th = 6.283185307179586 * u();
        const Vec2 n(std::cos(th), std::sin(th)), t(-n.y, n.x);
        const double m = u();
        if (m < 0.4) {  // tangent line
          const Vec2 p = ce + r * n;
          const double len = 0.5 + std::min(reach, 1.0) * std::min(W, H) * u();
          c = line(p - len * t, p + len * t);
        } else {  // externally or internally tangent circle
          const double r2 = 0.3 + r * 1.5 * u();
          const Vec2 c2 = m < 0.7 ? ce + (r + r2) * n : ce + (r - r2) * n;
          circles.push_back({c2, r2});
          c = circle(c2, r2);
        }
      }
    } else if (kind < 0.85) {  // fan through one point at tiny angles
      const Vec2 p = pt();
      const double th = 6.283185307179586 * u(), len = 1 + 0.5 * R * u();
      const int n = 2 + int(u() * 4);
      for (int k = 0; k < n && d.curves.size() + 1 < curves; ++k) {
        const double a = th + k * tiny;
        const Vec2 dir(std::cos(a), std::sin(a));
        d.curves.push_back(line(p - len * dir, p + len * dir));
      }
      const double a = th - tiny;
      const Vec2 dir(std::cos(a), std::sin(a));
      c = line(p - len * dir * u(), p + len * dir);
    } else {  // a short curve ending on (or just off) an earlier curve's point
      const Curve& e = d.curves[pick(d.curves.size())];
      const Vec2 q = e.points[pick(e.points.size())] + Vec2(tiny * (u() - 0.5), tiny * (u() - 0.5));
      c = line(reach >= 1 ? pt() : near(q), q);
      if (u() < 0.3) {  // zero-length segment
        for (int k = 0; k < 3; ++k) c.points.push_back(q);
      }
    }
    c.left = {{0, rgb()}, {1, rgb()}};
    c.right = {{0, rgb()}};
    c.blur.clear();
    if (u() < 0.3) c.blur = {{0, 3 * u()}};
    d.curves.push_back(std::move(c));
  }
  for (std::size_t i = 0; i < d.curves.size(); ++i) {
    Curve& c = d.curves[i];
    c.id = "s" + std::to_string(i);
    if (c.left.empty()) c.left = {{0, Rgb(0.5)}};
    if (c.right.empty()) c.right = {{0, Rgb(0.5)}};
  }
  return d;
}

}  // namespace dcurves::soup
