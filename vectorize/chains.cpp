// SPDX-License-Identifier: GPL-3.0-or-later
#include <dcurves/vectorize/chains.h>

#include <algorithm>
#include <array>
#include <cstdlib>

namespace dcurves::chains {

namespace {

// 8-neighbour offsets, clockwise from east.
constexpr std::array<int, 8> kDx{1, 1, 0, -1, -1, -1, 0, 1};
constexpr std::array<int, 8> kDy{0, 1, 1, 1, 0, -1, -1, -1};

struct Grid {
  int w, h;
  std::vector<std::uint8_t> on;     // thinned mask
  std::vector<std::uint8_t> count;  // 8-neighbour count
  std::vector<std::uint8_t> used;   // non-node pixel already in a chain
  bool at(int x, int y) const { return x >= 0 && y >= 0 && x < w && y < h && on[y * w + x]; }
  bool node(int x, int y) const { return count[y * w + x] != 2; }
};

// Follows a chain from node (or loop start) `a` through its neighbour `b`
// until a node or, for a loop, the start again.
Chain walk(Grid& g, Pixel a, Pixel b) {
  Chain c;
  c.pixels.push_back(a);
  Pixel prev = a, cur = b;
  for (;;) {
    c.pixels.push_back(cur);
    if (g.node(cur.x, cur.y)) break;
    g.used[cur.y * g.w + cur.x] = 1;
    Pixel next{-1, -1};
    // Prefer 4-neighbours: after thinning a pixel with two neighbours has
    // exactly one besides `prev`, but look at 4-neighbours first anyway.
    for (int pass = 0; pass < 2 && next.x < 0; ++pass)
      for (int k = pass; k < 8; k += 2) {
        const Pixel q{cur.x + kDx[k], cur.y + kDy[k]};
        if (!g.at(q.x, q.y) || q == prev) continue;
        if (!g.node(q.x, q.y) && g.used[q.y * g.w + q.x]) {
          if (q == a) { next = q; break; }  // closing a loop
          continue;
        }
        next = q;
        break;
      }
    if (next.x < 0) break;  // dead end (cannot happen after thinning; safe)
    if (next == a && !g.node(a.x, a.y)) {
      c.closed = true;
      break;
    }
    prev = cur;
    cur = next;
  }
  return c;
}


// Removes the corner pixels of 4-connected steps (two perpendicular
// 4-neighbours) whose 8-neighbours stay 8-connected without them: the
// "staircase" pixels Canny leaves, and the extra pixels of 2-pixel-thick
// diagonal runs; sequentially in raster order until none is left. This keeps every line's extent and
// topology, unlike Zhang–Suen thinning (cv::ximgproc::thinning), which
// shortens line ends and leaves 4-connected corners on one-pixel curves.
// Returns the number of pixels left.
std::size_t thin_redundant(Grid& g) {
  auto removable = [&](int x, int y) {
    bool n[8];
    int count = 0;
    for (int k = 0; k < 8; ++k) count += n[k] = g.at(x + kDx[k], y + kDy[k]);
    // Only a corner of a 4-connected step: two perpendicular 4-neighbours
    // (E=0, S=2, W=4, N=6). Without this, the ends of a 2-pixel-thick run
    // would erode pixel by pixel.
    if (count < 2 || !((n[0] && n[2]) || (n[2] && n[4]) || (n[4] && n[6]) || (n[6] && n[0])))
      return false;
    // Components of the neighbours: ring-consecutive cells touch, and so do
    // the two 4-neighbours around each corner (k even, k+2).
    int parent[8];
    for (int k = 0; k < 8; ++k) parent[k] = k;
    auto find = [&](int a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    auto join = [&](int a, int b) {
      if (n[a] && n[b]) parent[find(a)] = find(b);
    };
    for (int k = 0; k < 8; ++k) join(k, (k + 1) & 7);
    for (int k = 0; k < 8; k += 2) join(k, (k + 2) & 7);
    int roots = 0;
    for (int k = 0; k < 8; ++k) roots += n[k] && find(k) == k;
    return roots == 1;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < g.h; ++y)
      for (int x = 0; x < g.w; ++x)
        if (g.on[y * g.w + x] && removable(x, y)) {
          g.on[y * g.w + x] = 0;
          changed = true;
        }
  }
  return static_cast<std::size_t>(std::count(g.on.begin(), g.on.end(), std::uint8_t(1)));
}

}  // namespace

std::vector<Chain> trace_chains(const std::uint8_t* mask, int width, int height, int min_pixels,
                                ChainStats* stats) {
  std::vector<Chain> out;
  if (width <= 0 || height <= 0) return out;
  Grid g{width, height, std::vector<std::uint8_t>(std::size_t(width) * height),
         std::vector<std::uint8_t>(std::size_t(width) * height),
         std::vector<std::uint8_t>(std::size_t(width) * height)};
  for (std::size_t k = 0; k < g.on.size(); ++k) g.on[k] = mask[k] ? 1 : 0;
  const std::size_t npx = thin_redundant(g);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (!g.on[y * width + x]) continue;
      int n = 0;
      for (int k = 0; k < 8; ++k) n += g.at(x + kDx[k], y + kDy[k]);
      g.count[y * width + x] = static_cast<std::uint8_t>(n);
    }

  std::size_t dropped = 0;
  auto keep = [&](Chain&& c) {
    if (static_cast<int>(c.pixels.size()) < min_pixels) {
      ++dropped;
      return;
    }
    out.push_back(std::move(c));
  };
  // Chains between nodes (free ends, junctions). A chain between two
  // adjacent nodes is walked from both; keep it once (from the first in
  // raster order).
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (!g.on[y * width + x] || !g.node(x, y)) continue;
      for (int k = 0; k < 8; ++k) {
        const Pixel q{x + kDx[k], y + kDy[k]};
        if (!g.at(q.x, q.y)) continue;
        if (g.node(q.x, q.y)) {
          if (q.y * width + q.x > y * width + x) keep(Chain{{Pixel{x, y}, q}, false});
          continue;
        }
        if (g.used[q.y * width + q.x]) continue;
        keep(walk(g, Pixel{x, y}, q));
      }
    }
  // Loops: every remaining pixel has two neighbours.
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (!g.on[y * width + x] || g.node(x, y) || g.used[y * width + x]) continue;
      g.used[y * width + x] = 1;
      Pixel next{-1, -1};
      for (int k = 0; k < 8 && next.x < 0; ++k) {
        const Pixel q{x + kDx[k], y + kDy[k]};
        if (g.at(q.x, q.y) && !g.used[q.y * width + q.x]) next = q;
      }
      if (next.x < 0) continue;
      Chain c = walk(g, Pixel{x, y}, next);
      // walk() stops when it comes back next to the start.
      if (!c.closed && c.pixels.size() > 2) {
        const Pixel a = c.pixels.front(), b = c.pixels.back();
        c.closed = std::abs(a.x - b.x) <= 1 && std::abs(a.y - b.y) <= 1;
      }
      keep(std::move(c));
    }
  if (stats) {
    stats->pixels = npx;
    stats->dropped_short = dropped;
  }
  return out;
}

}  // namespace dcurves::chains
