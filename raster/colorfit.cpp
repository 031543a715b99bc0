// SPDX-License-Identifier: GPL-3.0-or-later
// Least-squares colour stops for the raster renderer's model. See
// include/dcurves/raster/colorfit.h and colorfit_model.h. The forward model
// is render()'s pipeline (render.cpp) at the target's size: rasterize →
// multigrid solve → antialias → variable blur with the blur map solved once
// (geometry and blur stops do not change).
#include "colorfit_model.h"
#include "rows.h"

namespace dcurves {

namespace raster {

namespace {
constexpr std::size_t kPar = 16384;
}  // namespace

int stop_weights(const std::vector<ColorStop>& st, double s, std::size_t idx[2], double w[2]) {
  if (s < st.front().pos) {
    idx[0] = 0;
    w[0] = 1;
    return 1;
  }
  auto it = std::upper_bound(st.begin(), st.end(), s,
                             [](double v, const ColorStop& c) { return v < c.pos; });
  if (it == st.end()) {
    idx[0] = st.size() - 1;
    w[0] = 1;
    return 1;
  }
  const std::size_t b = std::size_t(it - st.begin()), a = b - 1;
  const double span = st[b].pos - st[a].pos;
  const double u = span > 0 ? (s - st[a].pos) / span : 1.0;
  idx[0] = a;
  idx[1] = b;
  w[0] = 1 - u;
  w[1] = u;
  return 2;
}

ColorModel::ColorModel(const Document& doc, int W, int H, const ColorFitOptions& o)
    : work_(doc), W_(W), H_(H) {
  fr_.sx = W / doc.canvas.width;
  fr_.sy = H / doc.canvas.height;
  d_ = o.offset;
  base_.resize(2 * doc.curves.size() + 1);
  std::size_t n = 0;
  for (std::size_t k = 0; k < doc.curves.size(); ++k) {
    base_[2 * k] = n;
    n += doc.curves[k].left.size();
    base_[2 * k + 1] = n;
    n += doc.curves[k].right.size();
  }
  base_.back() = n;
  stops_ = n;
  sc_.keep_sources = true;

  // Constraint pattern, source counts and the blur map (as render.cpp).
  Grid& g = mg_.fine();
  g.resize(W, H, 3);
  Grid* bg = nullptr;
  if (o.blur && max_document_sigma(doc) > 0) {
    bg = &mgb_.fine();
    bg->resize(W, H, 1);
  }
  const double k = std::sqrt(fr_.sx * fr_.sy);
  const RasterResult rr = rasterize(work_, fr_, d_, g, bg, k, sc_);
  sources_ = rr.sources;
  if (bg && rr.max_sigma >= kBlurMin) {
    mgb_.build(true);
    mgb_.solve(kBlurTolerance, true, false);
    sigma_ = bg->u[0];
  }
  mgb_ = Multigrid();  // not needed any more
  // The kept colour sources (rasterize()'s steps 2–3) and their count per pixel.
  count_.assign(g.size(), 0.f);
  kept_.resize(doc.curves.size());
  for (std::size_t c = 0; c < doc.curves.size(); ++c) {
    const std::vector<Sample>& S = sc_.curves[c].samples;
    for (std::size_t v = 0; v < S.size(); ++v) {
      if (S[v].tx == 0 && S[v].ty == 0) continue;
      for (int side = 0; side < 2; ++side) {
        std::size_t q;
        if (source_pixel(S[v], side, d_, W_, H_, fr_, &q) && sc_.src[q] == std::int32_t(2 * c + side)) {
          count_[q] += 1.f;
          kept_[c].push_back({std::uint32_t(v), std::uint32_t(side), q});
        }
      }
    }
  }
}

std::vector<double> ColorModel::colors() const {
  std::vector<double> x(3 * stops_);
  for (std::size_t k = 0; k < work_.curves.size(); ++k) {
    const Curve& c = work_.curves[k];
    for (std::size_t j = 0; j < c.left.size(); ++j)
      for (int ch = 0; ch < 3; ++ch) x[3 * (base_[2 * k] + j) + ch] = c.left[j].color[ch];
    for (std::size_t j = 0; j < c.right.size(); ++j)
      for (int ch = 0; ch < 3; ++ch) x[3 * (base_[2 * k + 1] + j) + ch] = c.right[j].color[ch];
  }
  return x;
}

void ColorModel::set_colors(const std::vector<double>& x) {
  for (std::size_t k = 0; k < work_.curves.size(); ++k) {
    Curve& c = work_.curves[k];
    for (std::size_t j = 0; j < c.left.size(); ++j)
      for (int ch = 0; ch < 3; ++ch) c.left[j].color[ch] = x[3 * (base_[2 * k] + j) + ch];
    for (std::size_t j = 0; j < c.right.size(); ++j)
      for (int ch = 0; ch < 3; ++ch) c.right[j].color[ch] = x[3 * (base_[2 * k + 1] + j) + ch];
  }
}

std::vector<double> ColorModel::influence() const {
  std::vector<double> d(3 * stops_, 0.0);
  for (std::size_t k = 0; k < work_.curves.size(); ++k) {
    const Curve& cv = work_.curves[k];
    for (const Source& src : kept_[k]) {
      std::size_t idx[2];
      double w[2];
      const int m = stop_weights(src.side == 0 ? cv.left : cv.right,
                                 sc_.curves[k].samples[src.sample].s, idx, w);
      for (int e = 0; e < m; ++e)
        for (int c = 0; c < 3; ++c)
          d[3 * (base_[2 * k + src.side] + idx[e]) + c] += w[e] / count_[src.q];
    }
  }
  return d;
}

void ColorModel::fill(const std::vector<double>& x) {
  set_colors(x);
  Grid& g = mg_.fine();
  const std::size_t N = g.size();
  for (int c = 0; c < 3; ++c) {
    std::fill(g.u[c].begin(), g.u[c].end(), 0.f);
    std::fill(g.b[c].begin(), g.b[c].end(), 0.f);
  }
  const std::ptrdiff_t nc = std::ptrdiff_t(work_.curves.size());
  // Sources: a pixel's samples all come from one curve and side (stencil).
  parallel_rows(nc, 8, N > kPar, [&](std::ptrdiff_t k) {
    const Curve& cv = work_.curves[k];
    for (const Source& src : kept_[k]) {
      const double sv = sc_.curves[k].samples[src.sample].s;
      const Rgb col = src.side == 0 ? cv.left_color(sv) : cv.right_color(sv);
      for (int c = 0; c < 3; ++c) g.u[c][src.q] += float(col[c]);
    }
  });
  parallel_rows(std::ptrdiff_t(N), 8192, N > kPar, [&](std::ptrdiff_t q) {
    if (count_[q] > 0)
      for (int c = 0; c < 3; ++c) g.u[c][q] /= count_[q];
  });
  // Jumps, summed in curve order as rasterize() does.
  jump_g_.resize(nc);
  parallel_rows(nc, 8, N > kPar, [&](std::ptrdiff_t k) {
    const Curve& cv = work_.curves[k];
    const CurveRaster& cr = sc_.curves[k];
    std::vector<float>& jg = jump_g_[k];
    jg.resize(3 * cr.jumps.size());
    for (std::size_t x = 0; x < cr.jumps.size(); ++x) {
      const JumpSource& js = cr.sources[x];
      const double sa = cr.samples[js.v - 1].s, sb = cr.samples[js.v].s;
      const Rgb ja = cv.left_color(sa) - cv.right_color(sa);
      const Rgb jb = cv.left_color(sb) - cv.right_color(sb);
      const Rgb v = (ja + (jb - ja) * double(js.t)) * double(js.sign);
      for (int c = 0; c < 3; ++c) jg[3 * x + c] = float(v[c]);
    }
  });
  for (std::ptrdiff_t k = 0; k < nc; ++k) {
    const CurveRaster& cr = sc_.curves[k];
    const std::vector<float>& jg = jump_g_[k];
    for (std::size_t x = 0; x < cr.jumps.size(); ++x)
      for (int c = 0; c < 3; ++c) {
        g.b[c][cr.jumps[x].p] += jg[3 * x + c];
        g.b[c][cr.jumps[x].q] -= jg[3 * x + c];
      }
  }
}

void ColorModel::antialias_jumps() {  // as antialias() (constraints.h)
  Grid& g = mg_.fine();
  for (std::size_t k = 0; k < work_.curves.size(); ++k) {
    const CurveRaster& cr = sc_.curves[k];
    const std::vector<float>& jg = jump_g_[k];
    for (std::size_t x = 0; x < cr.jumps.size(); ++x) {
      if (!cr.aa[x]) continue;
      const Crossing& j = cr.jumps[x];
      const float wp = std::max(0.f, 0.5f - j.t), wq = std::max(0.f, j.t - 0.5f);
      for (int c = 0; c < 3; ++c) {
        g.u[c][j.p] += wp * jg[3 * x + c];
        g.u[c][j.q] -= wq * jg[3 * x + c];
      }
    }
  }
}

void ColorModel::blur(Planes& p) {
  if (sigma_.empty()) return;
  const std::size_t N = std::size_t(W_) * H_;
  blur_work_.resize(6 * N);
  float* const planes[3] = {p[0].data(), p[1].data(), p[2].data()};
  float* const work[6] = {blur_work_.data(),         blur_work_.data() + N,
                          blur_work_.data() + 2 * N, blur_work_.data() + 3 * N,
                          blur_work_.data() + 4 * N, blur_work_.data() + 5 * N};
  variable_blur(W_, H_, planes, sigma_.data(), work, blur_scratch_);
}

void ColorModel::forward(const std::vector<double>& x, Planes& out, double tol) {
  fill(x);
  Grid& g = mg_.fine();
  mg_.build(true);
  mg_.solve(tol, true, false);
  antialias_jumps();
  for (int c = 0; c < 3; ++c) out[c].assign(g.u[c].begin(), g.u[c].end());  // keeps out's buffers
  blur(out);
}

void ColorModel::adjoint(const Planes& rho, std::vector<double>& grad, int cycles) {
  const std::size_t N = std::size_t(W_) * H_;
  Planes& pre = pre_;
  for (int c = 0; c < 3; ++c) pre[c].assign(rho[c].begin(), rho[c].end());
  blur(pre);  // Bᵀ ≈ B
  // The pattern (g.a) is the geometry's: the same after every rasterize().
  const Grid& g = mg_.fine();
  Grid& ga = ma_.fine();
  ga.resize(W_, H_, 3);
  ga.a = g.a;
  double scale = 0;
  for (int c = 0; c < 3; ++c) {
    std::fill(ga.u[c].begin(), ga.u[c].end(), 0.f);
    ga.b[c] = pre[c];
    for (float v : pre[c]) scale = std::max(scale, double(std::fabs(v)));
  }
  // λ = A_FF⁻¹ pre_F (A symmetric), 0 at the sources. With
  //   free p: Σ_q (u_q − u_p) = b_p,  source q: u_q = C_q,
  // u_F = A_FF⁻¹ (b_F − Σ_{source neighbours} C), so ∂E/∂b_p = λ_p and
  // ∂E/∂C_q = pre_q − Σ_{free neighbours p of q} λ_p.
  ma_.build(true);
  ma_.solve(std::max(1e-12, 1e-3 * scale), true, false, cycles);
  const float* a = g.a.data();
  Planes& gq = gq_;  // ∂E/∂C_q shared by the q's n samples (C_q is their mean)
  for (int c = 0; c < 3; ++c) gq[c].assign(N, 0.f);
  parallel_rows(H_, row_grain(W_), N > kPar, [&](int i) {
    for (int j = 0; j < W_; ++j) {
      const std::size_t q = std::size_t(i) * W_ + j;
      if (!(count_[q] > 0)) continue;
      for (int c = 0; c < 3; ++c) {
        const float* l = ga.u[c].data();
        double s = 0;
        if (i > 0 && a[q - W_] != 0.f) s += l[q - W_];
        if (i < H_ - 1 && a[q + W_] != 0.f) s += l[q + W_];
        if (j > 0 && a[q - 1] != 0.f) s += l[q - 1];
        if (j < W_ - 1 && a[q + 1] != 0.f) s += l[q + 1];
        gq[c][q] = float((pre[c][q] - s) / count_[q]);
      }
    }
  });
  grad.assign(3 * stops_, 0.0);
  const std::ptrdiff_t nc = std::ptrdiff_t(work_.curves.size());
  // Each curve writes only its own stops: curves in parallel.
  parallel_rows(nc, 8, N > kPar, [&](std::ptrdiff_t k) {
    const Curve& cv = work_.curves[k];
    const CurveRaster& cr = sc_.curves[k];
    double* gs[2] = {grad.data() + 3 * base_[2 * k], grad.data() + 3 * base_[2 * k + 1]};
    auto add = [&](int side, double s, const double v[3], double f) {
      std::size_t idx[2];
      double w[2];
      const int m = stop_weights(side == 0 ? cv.left : cv.right, s, idx, w);
      for (int e = 0; e < m; ++e)
        for (int c = 0; c < 3; ++c) gs[side][3 * idx[e] + c] += f * w[e] * v[c];
    };
    for (const Source& src : kept_[k]) {  // colour sources
      const double v[3] = {gq[0][src.q], gq[1][src.q], gq[2][src.q]};
      add(int(src.side), cr.samples[src.sample].s, v, 1.0);
    }
    // Jumps g = ((1−t)·J(s_A) + t·J(s_B))·sign, J = cl − cr: b_p += g,
    // b_q −= g gives ∂E/∂g = λ_p − λ_q; the anti-aliasing u_p += max(0, ½ −
    // τ)·g, u_q −= max(0, τ − ½)·g (τ the crossing) adds its own part.
    for (std::size_t x = 0; x < cr.jumps.size(); ++x) {
      const Crossing& jc = cr.jumps[x];
      const JumpSource& js = cr.sources[x];
      const float wp = cr.aa[x] ? std::max(0.f, 0.5f - jc.t) : 0.f;
      const float wq = cr.aa[x] ? std::max(0.f, jc.t - 0.5f) : 0.f;
      double v[3];
      for (int c = 0; c < 3; ++c)
        v[c] = double(ga.u[c][jc.p]) - ga.u[c][jc.q] + wp * pre[c][jc.p] - wq * pre[c][jc.q];
      const double sa = cr.samples[js.v - 1].s, sb = cr.samples[js.v].s;
      const double fa = (1.0 - js.t) * js.sign, fb = js.t * js.sign;
      add(0, sa, v, fa);
      add(0, sb, v, fb);
      add(1, sa, v, -fa);
      add(1, sb, v, -fb);
    }
  });
}

}  // namespace raster

Result<Document> fit_colors(const Document& doc, const Image& target, const ColorFitOptions& o,
                            ColorFitReport* report, const std::function<void(double)>& progress) {
  const std::size_t N = std::size_t(std::max(0, target.width)) * std::max(0, target.height);
  if (target.width <= 0 || target.height <= 0 || target.rgb.size() != 3 * N)
    return make_error(ErrorCode::Argument, "fit_colors: the target image is empty or malformed");
  if (o.iterations < 0 || o.iterations > 1000 || !(o.regularization >= 0) ||
      !std::isfinite(o.regularization) || !(o.offset >= 0) || o.offset > 1000 || o.threads < 0)
    return make_error(ErrorCode::Argument,
                      "fit_colors: iterations must be in [0, 1000], regularization and threads "
                      ">= 0, offset in [0, 1000] px");
  if (target.width > 65536 || target.height > 65536 || double(N) > 268435456.0)
    return make_error(ErrorCode::Limit,
                      "fit_colors: the target exceeds 65536 px per side or 2^28 pixels");
  if (Status v = validate(doc); !v) return v.error();
  raster::set_threads(o.threads);
  if (report) *report = ColorFitReport{};
  if (doc.curves.empty()) return doc;

  raster::ColorModel F(doc, target.width, target.height, o);
  if (F.sources() == 0) return doc;  // nothing anchors the colours
  raster::Planes y;
  for (int c = 0; c < 3; ++c) {
    y[c].resize(N);
    for (std::size_t q = 0; q < N; ++q) y[c][q] = target.rgb[3 * q + c];
  }
  const double mu = o.regularization;
  const std::vector<double> x0 = F.colors();
  std::vector<double> x = x0;
  const std::size_t M = x.size();

  auto img_dot = [&](const raster::Planes& u, const raster::Planes& v, int c) {
    double s = 0;
    for (std::size_t q = 0; q < N; ++q) s += double(u[c][q]) * v[c][q];
    return s;
  };
  auto stop_dot = [&](const std::vector<double>& u, const std::vector<double>& v, int c) {
    double s = 0;
    for (std::size_t i = c; i < M; i += 3) s += u[i] * v[i];
    return s;
  };
  auto energy = [&](const raster::Planes& r, const std::vector<double>& xs, int c) {
    double e = img_dot(r, r, c);
    for (std::size_t i = c; i < M; i += 3) e += mu * (xs[i] - x0[i]) * (xs[i] - x0[i]);
    return e;
  };
  auto residual = [&](const std::vector<double>& xs, raster::Planes& r) {  // r = y − R x
    F.forward(xs, r, 0.1 / 255);
    for (int c = 0; c < 3; ++c)
      for (std::size_t k = 0; k < N; ++k) r[c][k] = y[c][k] - r[c][k];
  };

  raster::Planes r, q;
  residual(x, r);
  double e0[3];
  for (int c = 0; c < 3; ++c) e0[c] = energy(r, x, c);

  // Preconditioned nonlinear-CG form of CG on the normal equations, per
  // channel: gradient s = Rᵀ r − μ(x − x0), z = M⁻¹ s with M = the stop's
  // influence + μ + 1, exact line search from q = R p, Polak–Ribière β ≥ 0.
  std::vector<double> minv = F.influence();
  for (double& v : minv) v = 1.0 / (v + mu + 1.0);
  std::vector<double> s, z(M), p, snew, znew(M);
  int it = 0;
  if (o.iterations > 0) {
    F.adjoint(r, s);
    for (std::size_t i = 0; i < M; ++i) z[i] = minv[i] * s[i];
    p = z;
  }
  double gamma[3];
  for (int c = 0; c < 3 && o.iterations > 0; ++c) gamma[c] = stop_dot(z, s, c);
  while (it < o.iterations) {
    double pmax = 0;
    for (double v : p) pmax = std::max(pmax, std::fabs(v));
    if (!(pmax > 0)) break;
    F.forward(p, q, std::max(1e-9, 1e-3 * pmax));
    for (int c = 0; c < 3; ++c) {
      double num = img_dot(r, q, c), den = img_dot(q, q, c);
      for (std::size_t i = c; i < M; i += 3) {
        num -= mu * (x[i] - x0[i]) * p[i];
        den += mu * p[i] * p[i];
      }
      const double alpha = den > 0 ? num / den : 0.0;
      for (std::size_t i = c; i < M; i += 3) x[i] += alpha * p[i];
      for (std::size_t k = 0; k < N; ++k) r[c][k] -= float(alpha * q[c][k]);
    }
    ++it;
    if (progress) progress(double(it) / o.iterations);
    if (it == o.iterations) break;
    F.adjoint(r, snew);
    for (std::size_t i = 0; i < M; ++i) {
      snew[i] -= mu * (x[i] - x0[i]);
      znew[i] = minv[i] * snew[i];
    }
    for (int c = 0; c < 3; ++c) {
      const double gn = stop_dot(znew, snew, c);
      const double beta = gamma[c] > 0 ? std::max(0.0, (gn - stop_dot(znew, s, c)) / gamma[c]) : 0.0;
      for (std::size_t i = c; i < M; i += 3) p[i] = znew[i] + beta * p[i];
      gamma[c] = gn;
    }
    s.swap(snew);
  }

  // Clamp to the format's range; a channel whose energy that makes larger
  // than the given colours' keeps the given colours.
  double after = 0;
  if (it > 0) {
    for (double& v : x) v = std::clamp(v, 0.0, 1.0);
    residual(x, q);
    bool reset = false;
    for (int c = 0; c < 3; ++c)
      if (energy(q, x, c) > e0[c]) {
        reset = true;
        for (std::size_t i = c; i < M; i += 3) x[i] = x0[i];
      }
    if (reset) residual(x, q);
    for (int c = 0; c < 3; ++c) after += img_dot(q, q, c);
  } else {
    for (int c = 0; c < 3; ++c) after += e0[c];
  }
  if (report) {
    report->iterations = it;
    report->rms_before = std::sqrt((e0[0] + e0[1] + e0[2]) / (3.0 * N));  // μ term is 0 at x0
    report->rms_after = std::sqrt(after / (3.0 * N));
  }
  F.set_colors(x);
  Document out = F.document();
  out.preview.reset();
  return out;
}

}  // namespace dcurves
