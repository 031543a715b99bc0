// SPDX-License-Identifier: GPL-3.0-or-later
// Scale-space structure extraction (thesis ch. 2 §3.1). The pipeline, one
// pass from the finest scale σ₁ to the coarsest σ_N (nothing per scale is kept
// beyond the current one, except the optional masks):
//  1. L_σi = G_√(σi²−σi−1²) ⊗ L_σi−1 (incremental separable blur), 5-tap
//     derivatives, Di Zenzo tensor → edge strength E_σ (header: Units);
//  2. Canny with hysteresis on (E cosθ, E sinθ) as int16 → C_σi (§3.1.1);
//  3. projection P_σi(p) of every tracked pixel p of C*_σ₁ onto the nearest
//     pixel of C_σi; membership ‖P − p‖ < σi/Δσ (§3.1.2) and, by default,
//     ‖P_σi − P_σi−1‖ ≤ link_step; the first failure fixes the lifetime L(p);
//  4. while p is a member, √σi·|∇I|(P_σi(p)) feeds a streaming search for the
//     first local maximum along scale → best scale B(p), refined by a
//     parabola, and (keep_gradients) the gradients interpolated at B (§3.1.3);
//  5. drag (case (c), Fig. 2.6): pixels of C_σi farther than birth_distance
//     from C_σi−1 and from the finest mask so far are "born" at σi: they join
//     C*_σ₁ at their own position and are tracked from σi on.
#include <dcurves/structure/structure.h>

#include "scale_space.h"
#include <dcurves/structure/thread_scope.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace dcurves {

namespace {

using namespace structure_detail;

constexpr double kSqrt2Pi = 2.5066282746310002;
// E (a contrast, ≲ 2 in practice) → int16 Canny gradients.
constexpr double kCannyUnit = 8000.0;


// One pixel of the finest mask C*_σ₁, followed through the scales.
struct Track {
  int x = 0, y = 0;
  int px = 0, py = 0;      // P_σ(p) at the last scale where it was a member
  int birth = 0;           // scale index where it entered (0: finest Canny mask)
  int life = 0;            // lifetime once dead (count of scales), 0 while alive
  bool searching = true;   // best-scale search still running
  int samples = 0;         // samples taken by the search
  int k = 0;               // scale index of s1
  float s0 = 0, s1 = 0;    // √σ|∇I| at scales k−1 and k
  float best = 0;          // B(p), σ
  float nx = 0, ny = 0;    // normal at birth
  float ox = 0, oy = 0;    // sub-pixel offset of the edge point from the pixel centre
  int g = -1;              // index of this track's 18 floats in the gradient pool
};

// Bilinear sample of a CV_32F image at pixel coordinates (x, y) (integer
// = pixel centre), clamped to the image.
float bilinear(const cv::Mat& m, float x, float y) {
  x = std::clamp(x, 0.0f, float(m.cols - 1));
  y = std::clamp(y, 0.0f, float(m.rows - 1));
  const int x0 = std::min(int(x), m.cols - 1), y0 = std::min(int(y), m.rows - 1);
  const int x1 = std::min(x0 + 1, m.cols - 1), y1 = std::min(y0 + 1, m.rows - 1);
  const float fx = x - x0, fy = y - y0;
  const float a = m.at<float>(y0, x0), b = m.at<float>(y0, x1);
  const float c = m.at<float>(y1, x0), d = m.at<float>(y1, x1);
  return (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
}

Status check(const Image& img, const StructureOptions& o) {
  if (img.width <= 0 || img.height <= 0)
    return make_error(ErrorCode::Argument, "extract_structure: empty image");
  if (img.rgb.size() != std::size_t(img.width) * img.height * 3)
    return make_error(ErrorCode::Argument, "extract_structure: rgb holds " +
                                               std::to_string(img.rgb.size()) + " floats, not 3·" +
                                               std::to_string(img.width) + "·" +
                                               std::to_string(img.height));
  if (o.scales <= 0 || o.scales > 1024)
    return make_error(ErrorCode::Argument, "extract_structure: scales must be in 1..1024");
  if (!(o.sigma0 > 0) || !std::isfinite(o.sigma0))
    return make_error(ErrorCode::Argument, "extract_structure: sigma0 must be > 0");
  if (!(o.delta_sigma > 0) || !std::isfinite(o.delta_sigma))
    return make_error(ErrorCode::Argument, "extract_structure: delta_sigma must be > 0");
  if (!std::isfinite(o.sigma0 + (o.scales - 1) * o.delta_sigma))
    return make_error(ErrorCode::Argument, "extract_structure: coarsest sigma is not finite");
  if (!(o.canny_low >= 0) || !(o.canny_high >= o.canny_low) || !std::isfinite(o.canny_high))
    return make_error(ErrorCode::Argument,
                      "extract_structure: Canny thresholds need 0 <= canny_low <= canny_high");
  if (o.canny_high * kCannyUnit > 32767.0 * 1.4)
    return make_error(ErrorCode::Argument, "extract_structure: canny_high too large (max 5)");
  if (!(o.canny_gamma >= 0 && o.canny_gamma <= 1))
    return make_error(ErrorCode::Argument, "extract_structure: canny_gamma must be in [0,1]");
  if (o.birth_distance < 0 || o.birth_distance > 64)
    return make_error(ErrorCode::Argument, "extract_structure: birth_distance must be in 0..64");
  if (!std::isfinite(o.link_step))
    return make_error(ErrorCode::Argument, "extract_structure: link_step must be finite");
  if (o.threads < 0) return make_error(ErrorCode::Argument, "extract_structure: threads must be >= 0");
  return Ok{};
}

}  // namespace

Result<Structure> extract_structure(const Image& img, const StructureOptions& o,
                                    const ProgressFn& progress) {
  if (Status s = check(img, o); !s) return s.error();
  CvThreadScope threads(o.threads);
  const int w = img.width, h = img.height, N = o.scales;
  const std::size_t npx = std::size_t(w) * h;

  Structure S;
  S.width = w;
  S.height = h;
  S.sigmas.resize(N);
  for (int i = 0; i < N; ++i) S.sigmas[i] = o.sigma0 + i * o.delta_sigma;

  const cv::Mat input(h, w, CV_32FC3, const_cast<float*>(img.rgb.data()));
  cv::Mat L, dx, dy, mag, cx, cy, C, prevC, near, covered, fresh, dist, labels;
  const int bd = o.birth_distance;
  const cv::Mat box = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * bd + 1, 2 * bd + 1));
  covered = cv::Mat::zeros(h, w, CV_8U);

  std::vector<Track> tracks;
  std::vector<int> alive;  // indices of the tracks still alive
  std::vector<float> pool;  // keep_gradients: per track, gradients at k−1, k, k+1
  std::vector<int> label_pixel;
  std::array<float, 6> gbuf{};

  auto gradient_at = [&](int x, int y, float* out) {
    const float* a = dx.ptr<float>(y) + 3 * x;
    const float* b = dy.ptr<float>(y) + 3 * x;
    for (int c = 0; c < 3; ++c) out[2 * c] = a[c], out[2 * c + 1] = b[c];
  };
  // Ends a track's best-scale search at scale index t.k: with a sample on
  // each side (s_next < s1, s0 ≤ s1) the parabola through the three refines
  // B within ±Δσ/2, and the gradients are interpolated linearly at B.
  auto finish = [&](Track& t, bool has_next, float s_next) {
    double off = 0;
    if (has_next && t.samples >= 2) {
      const double den = double(t.s0) - 2.0 * t.s1 + s_next;
      if (den < 0) off = std::clamp(0.5 * (t.s0 - s_next) / den, -0.5, 0.5);
    }
    t.best = static_cast<float>(S.sigmas[t.k] + off * o.delta_sigma);
    t.searching = false;
    if (t.g >= 0) {
      float* g = pool.data() + t.g;  // [k−1 | k | k+1]
      const float a = static_cast<float>(std::abs(off));
      const float* other = off < 0 ? g : g + 12;
      for (int c = 0; c < 6; ++c) g[6 + c] = (1 - a) * g[6 + c] + a * other[c];
    }
  };

  for (int i = 0; i < N; ++i) {
    const double sigma = S.sigmas[i];
    // 1. Scale space (§2): incremental blur, derivatives, Di Zenzo.
    blur_to(i == 0 ? input : L, L, i == 0 ? 0.0 : S.sigmas[i - 1], sigma);
    if (i == 0) cv::patchNaNs(L, 0.0);  // non-finite input: spread by the blur, then 0
    derivatives(L, dx, dy);
    const double factor =
        kSqrt2Pi * std::pow(o.sigma0, 1 - o.canny_gamma) * std::pow(sigma, o.canny_gamma);
    canny_input(dx, dy, factor, kCannyUnit, mag, cx, cy);
    // 2. Canny with hysteresis (§3.1.1).
    cv::Canny(cx, cy, C, o.canny_low * kCannyUnit, o.canny_high * kCannyUnit, true);
    if (o.keep_scales) {
      S.scale_edges.emplace_back(npx);
      std::uint8_t* dst = S.scale_edges.back().data();
      for (int y = 0; y < h; ++y) {
        const std::uint8_t* src = C.ptr<std::uint8_t>(y);
        for (int x = 0; x < w; ++x) dst[std::size_t(y) * w + x] = src[x] ? 1 : 0;
      }
    }

    // 3. Projection and membership (§3.1.2) of the tracks born earlier.
    const double T = sigma / o.delta_sigma;
    const double step = o.link_step;
    const float root = static_cast<float>(std::sqrt(sigma));
    // The tracks still alive (members at every scale so far).
    std::size_t n_alive = 0;
    for (int n : alive)
      if (tracks[n].life == 0) alive[n_alive++] = n;
    alive.resize(n_alive);
    if (!alive.empty()) {
      // P_σi(p), the edge pixel of C_σi nearest to p. With link_step > 0 a
      // member's projection lies within R = ‖P_σi−1(p) − p‖ + link_step of p,
      // so an exact search of that disc gives it (and an empty disc means
      // m = 0); a labelled distance transform costs ~20 ms a scale at
      // 800×600 (OpenCV runs it on one thread), more than the rest of the
      // scale. Without the bound: the distance transform with nearest-pixel
      // labels.
      const bool windowed = step > 0;
      int nedge = 0;
      if (!windowed && (nedge = cv::countNonZero(C)) > 0) {
        cv::Mat inv = C == 0;
        cv::distanceTransform(inv, dist, labels, cv::DIST_L2, cv::DIST_MASK_5,
                              cv::DIST_LABEL_PIXEL);
        label_pixel.assign(std::size_t(nedge) + 1, -1);
        for (int y = 0; y < h; ++y) {
          const std::uint8_t* c = C.ptr<std::uint8_t>(y);
          const int* l = labels.ptr<int>(y);
          for (int x = 0; x < w; ++x)
            if (c[x] && l[x] >= 0 && l[x] <= nedge) label_pixel[l[x]] = y * w + x;
        }
      }
      auto nearest = [&](const Track& t) {
        if (!windowed) {
          if (nedge == 0) return -1;
          const int l = labels.at<int>(t.y, t.x);
          return l >= 0 && l <= nedge ? label_pixel[l] : -1;
        }
        const double R = std::hypot(t.px - t.x, t.py - t.y) + step;
        const int r = static_cast<int>(R);
        const int y0 = std::max(0, t.y - r), y1 = std::min(h - 1, t.y + r);
        const int x0 = std::max(0, t.x - r), x1 = std::min(w - 1, t.x + r);
        int best = -1;
        long long bd2 = static_cast<long long>(R * R) + 1;
        for (int y = y0; y <= y1; ++y) {
          const std::uint8_t* c = C.ptr<std::uint8_t>(y);
          const long long dy2 = (long long)(y - t.y) * (y - t.y);
          if (dy2 >= bd2) continue;
          for (int x = x0; x <= x1; ++x) {
            if (!c[x]) continue;
            const long long d2 = dy2 + (long long)(x - t.x) * (x - t.x);
            if (d2 < bd2) bd2 = d2, best = y * w + x;
          }
        }
        return best;
      };
      cv::parallel_for_(cv::Range(0, static_cast<int>(alive.size())), [&](const cv::Range& r) {
        std::array<float, 6> g{};
        for (int n = r.start; n < r.end; ++n) {
          Track& t = tracks[alive[n]];
          const int q = nearest(t);
          const int qx = q >= 0 ? q % w : 0, qy = q >= 0 ? q / w : 0;
          const double ddx = qx - t.x, ddy = qy - t.y;
          const double jx = qx - t.px, jy = qy - t.py;
          if (q < 0 || !(ddx * ddx + ddy * ddy < T * T) ||
              (step > 0 && jx * jx + jy * jy > step * step)) {
            t.life = i;  // m_σi(p) = 0: survived scales 0..i−1
            if (t.searching) finish(t, false, 0);
            continue;
          }
          t.px = qx;
          t.py = qy;
          if (!t.searching) continue;
          // 4. Best scale (§3.1.3): √σ·|∇I| at P_σi(p).
          const float s = root * mag.at<float>(qy, qx);
          float* gp = t.g >= 0 ? pool.data() + t.g : nullptr;
          if (gp) gradient_at(qx, qy, g.data());
          if (s < t.s1) {
            if (gp) std::copy(g.begin(), g.end(), gp + 12);
            finish(t, true, s);
          } else {
            t.s0 = t.s1;
            t.s1 = s;
            t.k = i;
            ++t.samples;
            if (gp) {
              std::copy(gp + 6, gp + 12, gp);
              std::copy(g.begin(), g.end(), gp + 6);
            }
          }
        }
      }, std::max(1.0, alive.size() / 4096.0));
    }

    // 5. Births (case (c) of Fig. 2.6; at i = 0, the finest Canny mask).
    if (i == 0) {
      C.copyTo(fresh);
    } else {
      cv::dilate(prevC, near, box);
      cv::bitwise_or(near, covered, near);
      cv::bitwise_not(near, near);
      cv::bitwise_and(C, near, fresh);
    }
    const bool any = cv::countNonZero(fresh) > 0;
    for (int y = 0; any && y < h; ++y) {
      const std::uint8_t* f = fresh.ptr<std::uint8_t>(y);
      for (int x = 0; x < w; ++x) {
        if (!f[x]) continue;
        Track t;
        t.x = t.px = x;
        t.y = t.py = y;
        t.birth = i;
        t.samples = 1;
        t.k = i;
        t.s1 = root * mag.at<float>(y, x);
        gradient_at(x, y, gbuf.data());
        float gxs[3], gys[3];
        for (int c = 0; c < 3; ++c) gxs[c] = gbuf[2 * c], gys[c] = gbuf[2 * c + 1];
        const DiZenzo n = di_zenzo(gxs, gys);
        t.nx = n.nx;
        t.ny = n.ny;
        // Sub-pixel position: the vertex of the parabola through the
        // strength at p − n, p, p + n (the maximum Canny picked at pixel
        // precision), within half a pixel along n.
        {
          const float mm = bilinear(mag, x - n.nx, y - n.ny), m0 = mag.at<float>(y, x);
          const float mp = bilinear(mag, x + n.nx, y + n.ny);
          const float den = mm - 2 * m0 + mp;
          if (den < 0) {
            const float off = std::clamp(0.5f * (mm - mp) / den, -0.5f, 0.5f);
            t.ox = off * n.nx;
            t.oy = off * n.ny;
          }
        }
        if (o.keep_gradients) {
          t.g = static_cast<int>(pool.size());
          pool.resize(pool.size() + 18, 0.f);
          std::copy(gbuf.begin(), gbuf.end(), pool.begin() + t.g + 6);
        }
        alive.push_back(static_cast<int>(tracks.size()));
        tracks.push_back(t);
      }
    }
    if (any) {
      cv::Mat grown;
      cv::dilate(fresh, grown, box);
      covered |= grown;
    }
    std::swap(prevC, C);
    if (progress) progress(double(i + 1) / N);
  }

  // Outputs.
  S.edges.assign(npx, 0);
  S.lifetime.assign(npx, 0.f);
  S.best_scale.assign(npx, 0.f);
  S.normal.assign(2 * npx, 0.f);
  S.position.assign(2 * npx, 0.f);
  S.birth.assign(npx, 0);
  if (o.keep_gradients) S.gradients.assign(6 * npx, 0.f);
  if (o.keep_projections) S.projection.assign(2 * npx, 0.f);
  for (Track& t : tracks) {
    if (t.searching) finish(t, false, 0);  // alive to σ_N, still growing
    const std::size_t p = std::size_t(t.y) * w + t.x;
    S.edges[p] = 1;
    S.lifetime[p] = static_cast<float>(t.life == 0 ? N : t.life);
    S.best_scale[p] = t.best;
    S.normal[2 * p] = t.nx;
    S.normal[2 * p + 1] = t.ny;
    S.position[2 * p] = static_cast<float>(t.x + 0.5 + t.ox);
    S.position[2 * p + 1] = static_cast<float>(t.y + 0.5 + t.oy);
    S.birth[p] = static_cast<std::uint16_t>(t.birth);
    if (o.keep_projections) {
      S.projection[2 * p] = static_cast<float>(t.px + 0.5);
      S.projection[2 * p + 1] = static_cast<float>(t.py + 0.5);
    }
    if (t.g >= 0) std::copy(pool.begin() + t.g + 6, pool.begin() + t.g + 12, S.gradients.begin() + 6 * p);
  }
  return S;
}

}  // namespace dcurves
