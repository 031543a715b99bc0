// SPDX-License-Identifier: GPL-3.0-or-later
// The intrinsic-image solver (thesis Part IV ch. 7) against a second,
// literal implementation of its energy (dense Eigen: N_k built as in eqs.
// 7.8–7.9, the stroke energies 7.13–7.15 summed pair by pair, the
// constrained minimum of 7.16 by LDLT), and against analytic cases.
#include <dcurves/convert/intrinsic.h>

#include "intrinsic_parts.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

namespace dcurves {
namespace {

// A linear image w×h: reflectance from a few colourful pieces (or a given
// function) times a smooth illumination.
struct Scene {
  int w = 0, h = 0;
  std::vector<double> R, s;  // R: 3 per pixel
  Image image;               // I = s·R, linear values
};

Scene make_scene(int w, int h, unsigned seed, int pieces = 4) {
  Scene sc;
  sc.w = w;
  sc.h = h;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.15, 0.95);
  std::vector<std::array<double, 3>> col(pieces);
  for (auto& c : col) c = {U(rng), U(rng), U(rng)};
  std::vector<std::array<double, 2>> centre(pieces);
  for (auto& c : centre) c = {U(rng) * w, U(rng) * h};
  sc.R.resize(3 * std::size_t(w) * h);
  sc.s.resize(std::size_t(w) * h);
  sc.image.width = w;
  sc.image.height = h;
  sc.image.rgb.resize(3 * std::size_t(w) * h);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      int best = 0;
      double bd = 1e30;
      for (int k = 0; k < pieces; ++k) {
        const double d = std::hypot(j - centre[k][0], i - centre[k][1]);
        if (d < bd) bd = d, best = k;
      }
      const std::size_t p = std::size_t(i) * w + j;
      sc.s[p] = 0.35 + 0.6 * (0.5 + 0.5 * std::sin(0.21 * j + 0.13 * i)) * (0.6 + 0.4 * double(i) / h);
      for (int c = 0; c < 3; ++c) {
        sc.R[3 * p + c] = col[best][c];
        sc.image.rgb[3 * p + c] = float(sc.s[p] * col[best][c]);
      }
    }
  return sc;
}

std::vector<double> as_double(const Image& im) { return {im.rgb.begin(), im.rgb.end()}; }

// L from its definition: N_k = Id − M_k(M_kᵀM_k)⁻¹M_kᵀ with M_k the window's
// colours over √ε·Id (eq. 7.8), N_kᵀN_k's pixel block scattered (eq. 7.11).
Eigen::MatrixXd literal_L(const std::vector<double>& I, int w, int h, int r, double eps) {
  const int n = w * h, m = (2 * r + 1) * (2 * r + 1);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (int ci = r; ci < h - r; ++ci)
    for (int cj = r; cj < w - r; ++cj) {
      Eigen::MatrixXd M = Eigen::MatrixXd::Zero(m + 3, 3);
      std::vector<int> idx;
      for (int qi = ci - r; qi <= ci + r; ++qi)
        for (int qj = cj - r; qj <= cj + r; ++qj) {
          const int q = qi * w + qj;
          for (int c = 0; c < 3; ++c) M(int(idx.size()), c) = I[3 * q + c];
          idx.push_back(q);
        }
      for (int c = 0; c < 3; ++c) M(m + c, c) = std::sqrt(eps);
      const Eigen::MatrixXd N =
          Eigen::MatrixXd::Identity(m + 3, m + 3) - M * (M.transpose() * M).inverse() * M.transpose();
      const Eigen::MatrixXd NN = N.transpose() * N;
      for (int a = 0; a < m; ++a)
        for (int b = 0; b < m; ++b) L(idx[a], idx[b]) += NN(a, b);
    }
  return L;
}

struct Constraint {
  StrokeKind kind;
  std::vector<std::uint32_t> px;
  std::array<float, 3> value{1, 1, 1};
};

// The constrained minimum of F + w(U^R + U^S) for channel ch (−1: mono),
// with the stroke energies summed pair by pair (eqs. 7.13–7.15).
Eigen::VectorXd literal_solve(const std::vector<double>& I, int w, int h, int r, double eps, double weight,
                              const std::vector<Constraint>& cons, int ch) {
  const int n = w * h;
  Eigen::MatrixXd A = literal_L(I, w, h, r, eps);
  std::vector<int> fixed(n, 0);
  Eigen::VectorXd t = Eigen::VectorXd::Zero(n);
  for (const Constraint& c : cons) {
    const double z = 1.0 / double(c.px.size());
    if (c.kind == StrokeKind::FixedIllumination) {
      for (auto p : c.px) fixed[p] = 1, t[p] = c.value[ch < 0 ? 0 : ch];
      continue;
    }
    for (auto i : c.px)
      for (auto j : c.px) {
        if (c.kind == StrokeKind::ConstantIllumination) {
          // z (s_i − s_j)²
          A(i, i) += weight * z, A(j, j) += weight * z, A(i, j) -= weight * z, A(j, i) -= weight * z;
          continue;
        }
        for (int k = 0; k < 3; ++k) {
          if (ch >= 0 && k != ch) continue;
          // z (s_i I_j − s_j I_i)²
          const double a = I[3 * j + k], b = I[3 * i + k];
          A(i, i) += weight * z * a * a, A(j, j) += weight * z * b * b;
          A(i, j) -= weight * z * a * b, A(j, i) -= weight * z * a * b;
        }
      }
  }
  std::vector<int> free;
  for (int p = 0; p < n; ++p)
    if (!fixed[p]) free.push_back(p);
  const int nf = int(free.size());
  Eigen::MatrixXd AFF(nf, nf);
  Eigen::VectorXd b(nf);
  const Eigen::VectorXd At = A * t;
  for (int a = 0; a < nf; ++a) {
    b[a] = -At[free[a]];
    for (int c = 0; c < nf; ++c) AFF(a, c) = A(free[a], free[c]);
  }
  const Eigen::VectorXd xf = AFF.ldlt().solve(b);
  Eigen::VectorXd s = t;
  for (int a = 0; a < nf; ++a) s[free[a]] = xf[a];
  return s;
}

// The solver's own fixes of parts with no fixed pixel (s = 1 at one pixel),
// as constraints for the literal solve.
void add_fixes(const Intrinsic& d, std::vector<Constraint>& cons) {
  for (const auto& [pixel, size] : d.stats.unconstrained)
    cons.push_back({StrokeKind::FixedIllumination, {std::uint32_t(pixel)}, {1, 1, 1}});
}

// The largest difference between channel ch of the solver's s and a literal
// solve (clamped at 0 as the solver's output).
double worst_difference(const Intrinsic& d, const Eigen::VectorXd& ref, int ch = 0) {
  double worst = 0;
  for (Eigen::Index p = 0; p < ref.size(); ++p)
    worst = std::max(worst, std::fabs(double(d.illumination[std::size_t(p) * std::size_t(d.channels) + std::size_t(ch)]) -
                                      std::max(0.0, ref[p])));
  return worst;
}

// StrokeSet + coverage for a list of constraints (one group each).
std::pair<StrokeSet, StrokeCoverage> strokes_of(const std::vector<Constraint>& cons, int w, int h) {
  StrokeSet set;
  set.width = w;
  set.height = h;
  StrokeCoverage cov;
  for (const Constraint& c : cons) {
    StrokeGroup g;
    g.kind = c.kind;
    g.value = c.value;
    set.groups.push_back(g);
    cov.pixels.push_back(c.px);
  }
  return {set, cov};
}

std::vector<std::uint32_t> box(int w, int i0, int j0, int i1, int j1) {
  std::vector<std::uint32_t> px;
  for (int i = i0; i <= i1; ++i)
    for (int j = j0; j <= j1; ++j) px.push_back(std::uint32_t(i * w + j));
  return px;
}

// The solver with coverage given by the test (the stroke files' own
// coverage is tested in test_strokes.cpp).
Result<Intrinsic> run(const Image& im, const StrokeSet& set, const StrokeCoverage& cov, const IntrinsicOptions& o) {
  IntrinsicSolver solver;
  if (Status st = solver.set_image(im, o); !st) return st.error();
  return solver.solve(set, cov);
}

IntrinsicOptions exact_options() {
  IntrinsicOptions o;
  o.linear_input = true;
  o.trim_reflectance = false;  // the literal solve takes every stroke pixel
  o.levels = 1;
  o.tolerance = 1e-12;
  o.max_iterations = 100000;
  return o;
}

TEST(Intrinsic, MatrixEqualsTheLiteralDefinition) {
  const Scene sc = make_scene(11, 9, 1);
  const auto I = as_double(sc.image);
  for (int r : {1, 2}) {
    const std::vector<double> ours = detail::dense_matting_matrix(I, sc.w, sc.h, r, 1e-6);
    const Eigen::MatrixXd ref = literal_L(I, sc.w, sc.h, r, 1e-6);
    const int n = sc.w * sc.h;
    double worst = 0;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) worst = std::max(worst, std::fabs(ours[std::size_t(a) * n + b] - ref(a, b)));
    EXPECT_LT(worst, 1e-7) << "window radius " << r;
    // 3×3 windows: 25 non-zeros per interior row (eq. 7.16's remark).
    if (r == 1) {
      int nz = 0;
      const int p = 4 * sc.w + 5;
      for (int b = 0; b < n; ++b) nz += ours[std::size_t(p) * n + b] != 0.0;
      EXPECT_EQ(nz, 25);
    }
  }
}

// The solver applies L without writing it out (box sums): the same product
// as the literal matrix, for several window sizes, and the same diagonal.
TEST(Intrinsic, MatrixFreeProductEqualsTheMatrix) {
  const Scene sc = make_scene(23, 17, 12);
  const auto I = as_double(sc.image);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> x(23 * 17);
  for (double& v : x) v = U(rng);
  for (int r : {1, 2, 3}) {
    const Eigen::MatrixXd L = literal_L(I, 23, 17, r, 1e-6);
    const Eigen::VectorXd ref = L * Eigen::Map<const Eigen::VectorXd>(x.data(), Eigen::Index(x.size()));
    const std::vector<double> y = detail::matting_apply(I, 23, 17, r, 1e-6, x);
    const std::vector<double> d = detail::matting_diagonal(I, 23, 17, r, 1e-6);
    double worst = 0, worstd = 0;
    for (std::size_t p = 0; p < x.size(); ++p) {
      worst = std::max(worst, std::fabs(y[p] - ref[Eigen::Index(p)]));
      worstd = std::max(worstd, std::fabs(d[p] - L(Eigen::Index(p), Eigen::Index(p))));
    }
    EXPECT_LT(worst, 1e-7) << "window radius " << r;
    EXPECT_LT(worstd, 1e-7) << "window radius " << r;
  }
}

TEST(Intrinsic, MonochromeSolveEqualsADirectSolve) {
  const Scene sc = make_scene(20, 16, 2);
  const int w = sc.w, h = sc.h;
  std::vector<Constraint> cons = {
      {StrokeKind::FixedIllumination, box(w, 2, 2, 3, 4), {0.9f, 0.9f, 0.9f}},
      {StrokeKind::FixedIllumination, box(w, 12, 15, 13, 16), {0.6f, 0.6f, 0.6f}},
      {StrokeKind::ConstantReflectance, box(w, 5, 3, 5, 12)},
      {StrokeKind::ConstantIllumination, box(w, 9, 6, 11, 7)},
  };
  const auto [set, cov] = strokes_of(cons, w, h);
  IntrinsicOptions o = exact_options();
  o.weight = 0.7;
  IntrinsicSolver solver;
  ASSERT_TRUE(solver.set_image(sc.image, o));
  auto d = solver.solve(set, cov);
  ASSERT_TRUE(d) << d.error().to_string();
  const Eigen::VectorXd ref = literal_solve(as_double(sc.image), w, h, 1, 1e-6, 0.7, cons, -1);
  ASSERT_EQ(d.value().channels, 1);
  EXPECT_LT(worst_difference(d.value(), ref), 1e-5);
  EXPECT_LT(d.value().stats.residual, 1e-10);
  EXPECT_EQ(d.value().stats.fixed_pixels, 10u);
  EXPECT_TRUE(d.value().stats.unconstrained.empty());
}

TEST(Intrinsic, ColouredSolveEqualsADirectSolvePerChannel) {
  const Scene sc = make_scene(18, 14, 3);
  const int w = sc.w, h = sc.h;
  std::vector<Constraint> cons = {
      {StrokeKind::FixedIllumination, box(w, 2, 2, 3, 3), {0.9f, 0.8f, 0.7f}},
      {StrokeKind::FixedIllumination, box(w, 11, 13, 12, 14), {0.5f, 0.6f, 0.4f}},
      {StrokeKind::ConstantReflectance, box(w, 6, 2, 6, 14)},
      {StrokeKind::ConstantIllumination, box(w, 3, 8, 9, 8)},
  };
  const auto [set, cov] = strokes_of(cons, w, h);
  IntrinsicOptions o = exact_options();
  o.colored = true;
  auto d = run(sc.image, set, cov, o);
  ASSERT_TRUE(d) << d.error().to_string();
  ASSERT_EQ(d.value().channels, 3);
  add_fixes(d.value(), cons);
  for (int c = 0; c < 3; ++c) {
    const Eigen::VectorXd ref = literal_solve(as_double(sc.image), w, h, 1, 1e-6, 1.0, cons, c);
    EXPECT_LT(worst_difference(d.value(), ref, c), 1e-5) << "channel " << c;
  }
}

TEST(Intrinsic, LargerWindowEqualsADirectSolve) {
  const Scene sc = make_scene(16, 14, 4);
  const int w = sc.w, h = sc.h;
  std::vector<Constraint> cons = {{StrokeKind::FixedIllumination, box(w, 3, 3, 4, 4), {0.8f, 0.8f, 0.8f}},
                                  {StrokeKind::FixedIllumination, box(w, 10, 11, 10, 12), {0.5f, 0.5f, 0.5f}}};
  const auto [set, cov] = strokes_of(cons, w, h);
  IntrinsicOptions o = exact_options();
  o.window = 5;
  auto d = run(sc.image, set, cov, o);
  ASSERT_TRUE(d) << d.error().to_string();
  add_fixes(d.value(), cons);
  const Eigen::VectorXd ref = literal_solve(as_double(sc.image), w, h, 2, 1e-6, 1.0, cons, -1);
  EXPECT_LT(worst_difference(d.value(), ref), 1e-5);
}

// One reflectance everywhere: I = s·R0 satisfies the model (a·R0 = 1 in every
// window), so one fixed pixel at the true value gives back s (up to ε).
TEST(Intrinsic, ConstantReflectanceRecoversTheIllumination) {
  Scene sc = make_scene(40, 30, 5, 1);
  std::vector<Constraint> cons = {{StrokeKind::FixedIllumination, {std::uint32_t(5 * 40 + 7)}, {}}};
  const float truth = float(sc.s[5 * 40 + 7]);
  cons[0].value = {truth, truth, truth};
  const auto [set, cov] = strokes_of(cons, 40, 30);
  IntrinsicOptions o = exact_options();
  o.tolerance = 1e-10;
  auto d = run(sc.image, set, cov, o);
  ASSERT_TRUE(d) << d.error().to_string();
  double worst = 0, worstR = 0;
  for (int p = 0; p < 40 * 30; ++p) {
    worst = std::max(worst, std::fabs(double(d.value().illumination[p]) - sc.s[p]));
    for (int c = 0; c < 3; ++c)
      worstR = std::max(worstR, std::fabs(double(d.value().reflectance.rgb[3 * p + c]) - sc.R[3 * p + c]));
  }
  EXPECT_LT(worst, 2e-3);
  EXPECT_LT(worstR, 5e-3);
}

// The thesis' Fig. 7.8: blocks of two colours in fine stripes keep both
// colours after downsampling (a linear filter would give their mean), and
// a block of four quadrants keeps its layout.
TEST(Intrinsic, DownsamplingKeepsTheColoursOfEachBlock) {
  const int w = 16, h = 12;
  std::vector<double> I(3 * w * h);
  const double blue[3] = {0.1, 0.2, 0.9}, yellow[3] = {0.9, 0.8, 0.1};
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j)
      for (int c = 0; c < 3; ++c) I[3 * (i * w + j) + c] = (j % 2 ? blue : yellow)[c];
  // Block (0,0): four quadrants of four colours.
  const double q[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int c = 0; c < 3; ++c) I[3 * (i * w + j) + c] = q[2 * (i / 2) + j / 2][c];
  std::vector<double> C;
  int cw = 0, ch = 0;
  std::vector<std::uint32_t> up;
  detail::distribution_downsample(I, w, h, C, cw, ch, up);
  ASSERT_EQ(cw, 8);
  ASSERT_EQ(ch, 6);
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(C[3 * ((k / 2) * cw + k % 2) + c], q[k][c], 1e-6) << k;
  for (int bi = 0; bi < 3; ++bi)
    for (int bj = (bi == 0 ? 1 : 0); bj < 4; ++bj) {
      int nblue = 0, nyellow = 0;
      for (int u = 0; u < 2; ++u)
        for (int v = 0; v < 2; ++v) {
          const double* px = &C[3 * ((2 * bi + u) * cw + 2 * bj + v)];
          nblue += std::fabs(px[0] - blue[0]) + std::fabs(px[2] - blue[2]) < 1e-6;
          nyellow += std::fabs(px[0] - yellow[0]) + std::fabs(px[2] - yellow[2]) < 1e-6;
        }
      EXPECT_EQ(nblue + nyellow, 4) << bi << "," << bj;
      EXPECT_GE(nblue, 1);
      EXPECT_GE(nyellow, 1);
    }
  // Every fine pixel maps into its own block, to a representative of its colour.
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      const std::uint32_t c = up[i * w + j];
      EXPECT_EQ(int(c) / cw / 2, i / 4);
      EXPECT_EQ(int(c) % cw / 2, j / 4);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(C[3 * c + k], I[3 * (i * w + j) + k], 1e-6);
    }
}

// Refined to convergence, the coarse-to-fine solve reaches the single-level
// (direct) solution: the a-vector upsampling and the constraints moved down
// the pyramid change the start, not the problem.
TEST(Intrinsic, PyramidConvergesToTheSameSolution) {
  const Scene sc = make_scene(128, 96, 6, 6);
  const int w = sc.w;
  std::vector<Constraint> cons;
  for (int k = 0; k < 6; ++k) {
    const int i = 10 + 14 * k, j = 8 + 19 * k;
    const float v = float(sc.s[i * w + j]);
    cons.push_back({StrokeKind::FixedIllumination, box(w, i, j, i + 1, j + 2), {v, v, v}});
  }
  cons.push_back({StrokeKind::ConstantIllumination, box(w, 40, 10, 41, 110)});
  const auto [set, cov] = strokes_of(cons, 128, 96);
  IntrinsicOptions one = exact_options();
  one.tolerance = 1e-9;
  IntrinsicOptions pyr = one;
  pyr.levels = 3;
  pyr.refine_iterations = 100000;
  auto a = run(sc.image, set, cov, one);
  auto b = run(sc.image, set, cov, pyr);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(b.value().stats.levels, 3);
  double worst = 0;
  for (std::size_t p = 0; p < a.value().illumination.size(); ++p)
    worst = std::max(worst, double(std::fabs(a.value().illumination[p] - b.value().illumination[p])));
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(a.value().stats.iterations[0], 0);  // factored
  EXPECT_GT(b.value().stats.iterations[0], 0);
}

TEST(Intrinsic, ResultDoesNotDependOnTheThreadCount) {
  const Scene sc = make_scene(96, 80, 7, 5);
  std::vector<Constraint> cons = {{StrokeKind::FixedIllumination, box(96, 10, 10, 12, 12), {}},
                                  {StrokeKind::ConstantReflectance, box(96, 30, 5, 31, 90)}};
  const auto [set, cov] = strokes_of(cons, 96, 80);
  IntrinsicOptions o;
  o.levels = 2;
  o.threads = 1;
  auto a = run(sc.image, set, cov, o);
  o.threads = 2;
  auto b = run(sc.image, set, cov, o);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a.value().illumination, b.value().illumination);
  EXPECT_EQ(a.value().reflectance.rgb, b.value().reflectance.rgb);
}

// Two parts separated by black (where L carries nothing): the one with no
// fixed stroke is reported, and fixed at its brightest pixel. A reflectance
// edge alone does not separate parts.
TEST(Intrinsic, UnconstrainedPartIsReported) {
  const int w = 40, h = 20;
  Image im;
  im.width = w;
  im.height = h;
  im.rgb.resize(3 * w * h);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      const float s = 0.4f + 0.5f * float(j % 20) / 19.0f;
      const float R[3] = {j < 20 ? 0.8f : 0.1f, j < 20 ? 0.2f : 0.7f, 0.3f};
      const bool gap = j >= 17 && j < 20;  // black, between the halves
      for (int c = 0; c < 3; ++c) im.rgb[3 * (i * w + j) + c] = gap ? 0.0f : s * R[c];
    }
  std::vector<Constraint> cons = {{StrokeKind::FixedIllumination, box(w, 5, 15, 6, 16), {0.9f, 0.9f, 0.9f}}};
  const auto [set, cov] = strokes_of(cons, w, h);
  IntrinsicOptions o = exact_options();
  o.tolerance = 1e-9;
  // Without the gap: one part, nothing reported.
  Image joined = im;
  for (int i = 0; i < h; ++i)
    for (int j = 17; j < 20; ++j)
      for (int c = 0; c < 3; ++c) joined.rgb[3 * (i * w + j) + c] = 0.5f * im.rgb[3 * (i * w + 16) + c];
  auto one = run(joined, set, cov, o);
  ASSERT_TRUE(one);
  EXPECT_TRUE(one.value().stats.unconstrained.empty());
  auto d = run(im, set, cov, o);
  ASSERT_TRUE(d) << d.error().to_string();
  ASSERT_EQ(d.value().stats.unconstrained.size(), 1u);
  EXPECT_EQ(d.value().stats.unconstrained[0].second, std::size_t(20 * h));
  const std::size_t b = d.value().stats.unconstrained[0].first;
  EXPECT_EQ(b % w, 39u);  // the brightest column of the right half
  EXPECT_NEAR(d.value().illumination[b], 1.0, 1e-6);
  for (float v : d.value().illumination) EXPECT_TRUE(std::isfinite(v));
  // Joined to the left half by a constant-illumination stroke across the
  // gap, the right half is constrained.
  cons.push_back({StrokeKind::ConstantIllumination, box(w, 10, 15, 10, 22)});
  const auto [set2, cov2] = strokes_of(cons, w, h);
  auto e = run(im, set2, cov2, o);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e.value().stats.unconstrained.empty());
}

TEST(Intrinsic, BlackPixelsHaveNoReflectance) {
  Scene sc = make_scene(30, 24, 8, 3);
  for (int i = 8; i < 14; ++i)
    for (int j = 10; j < 18; ++j)
      for (int c = 0; c < 3; ++c) sc.image.rgb[3 * (i * 30 + j) + c] = 0.0f;
  std::vector<Constraint> cons = {{StrokeKind::FixedIllumination, box(30, 2, 2, 3, 3), {}}};
  const auto [set, cov] = strokes_of(cons, 30, 24);
  auto d = run(sc.image, set, cov, exact_options());
  ASSERT_TRUE(d) << d.error().to_string();
  for (float v : d.value().illumination) EXPECT_TRUE(std::isfinite(v) && v >= 0);
  for (float v : d.value().reflectance.rgb) EXPECT_TRUE(std::isfinite(v) && v >= 0);
  EXPECT_EQ(d.value().reflectance.rgb[3 * (10 * 30 + 12)], 0.0f);
}

// sRGB input: the model runs on linear values, so a photo encoded in sRGB
// gives the same illumination as its linear version with linear_input.
TEST(Intrinsic, SrgbInputIsLinearised) {
  const Scene sc = make_scene(32, 24, 9, 3);
  Image enc = sc.image;
  for (float& v : enc.rgb) v = linear_to_srgb(v);
  std::vector<Constraint> cons = {{StrokeKind::FixedIllumination, box(32, 4, 4, 5, 5), {0.8f, 0.8f, 0.8f}}};
  const auto [set, cov] = strokes_of(cons, 32, 24);
  IntrinsicOptions lin = exact_options();
  IntrinsicOptions srgb = lin;
  srgb.linear_input = false;
  auto a = run(sc.image, set, cov, lin);
  auto b = run(enc, set, cov, srgb);
  ASSERT_TRUE(a && b);
  for (std::size_t p = 0; p < a.value().illumination.size(); ++p)
    ASSERT_NEAR(a.value().illumination[p], b.value().illumination[p], 1e-4);
  for (std::size_t k = 0; k < enc.rgb.size(); ++k)
    ASSERT_NEAR(linear_to_srgb(a.value().reflectance.rgb[k]), b.value().reflectance.rgb[k], 1e-4);
  // The illumination image is sRGB-encoded unless asked for linear values.
  const Image il = illumination_image(b.value());
  const Image ll = illumination_image(b.value(), true);
  EXPECT_NEAR(il.rgb[0], linear_to_srgb(b.value().illumination[0]), 1e-6);
  EXPECT_EQ(ll.rgb[0], b.value().illumination[0]);
}

// relight: R·(1 − s), and R·s gives the photo back.
TEST(Intrinsic, RelightComposesReflectanceAndIllumination) {
  const Scene sc = make_scene(24, 20, 10, 3);
  Image enc = sc.image;
  for (float& v : enc.rgb) v = linear_to_srgb(v);
  std::vector<Constraint> cons = {{StrokeKind::FixedIllumination, box(24, 4, 4, 5, 5), {0.8f, 0.8f, 0.8f}}};
  const auto [set, cov] = strokes_of(cons, 24, 20);
  IntrinsicOptions o = exact_options();
  o.linear_input = false;
  auto d = run(enc, set, cov, o);
  ASSERT_TRUE(d);
  const Image same = relight(d.value());
  for (std::size_t k = 0; k < enc.rgb.size(); ++k) ASSERT_NEAR(same.rgb[k], enc.rgb[k], 2e-4) << k;
  RelightOptions inv;
  inv.invert = true;
  inv.tint = {1.0f, 0.5f, 0.25f};
  const Image night = relight(d.value(), inv);
  for (std::size_t p = 0; p < 24 * 20; ++p)
    for (int c = 0; c < 3; ++c) {
      const double R = srgb_to_linear(d.value().reflectance.rgb[3 * p + c]);
      const double s = std::max(0.0, 1.0 - d.value().illumination[p]) * inv.tint[c];
      ASSERT_NEAR(srgb_to_linear(night.rgb[3 * p + c]), R * s, 1e-4);
    }
}

// A constant-reflectance stroke that strays over a material edge keeps only
// its pixels of the stroke's own material (the median chromaticity): the
// result equals the literal solve of the stroke cut at the edge.
TEST(Intrinsic, ReflectanceStrokeKeepsItsMaterial) {
  const int w = 30, h = 20;
  Image im;
  im.width = w;
  im.height = h;
  im.rgb.resize(3 * w * h);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      const float s = 0.3f + 0.6f * float(i) / float(h - 1);
      const float R[3] = {j < 20 ? 0.8f : 0.2f, j < 20 ? 0.4f : 0.3f, j < 20 ? 0.2f : 0.9f};
      for (int c = 0; c < 3; ++c) im.rgb[3 * (i * w + j) + c] = s * R[c];
    }
  // Rows 2-17 of column 5 (orange) and 3 stray pixels of column 22 (blue).
  std::vector<std::uint32_t> stroke = box(w, 2, 5, 17, 5);
  for (int i : {4, 9, 14}) stroke.push_back(std::uint32_t(i * w + 22));
  std::sort(stroke.begin(), stroke.end());
  std::vector<Constraint> cons = {{StrokeKind::FixedIllumination, box(w, 19, 8, 19, 9), {0.9f, 0.9f, 0.9f}},
                                  {StrokeKind::FixedIllumination, box(w, 19, 26, 19, 27), {0.9f, 0.9f, 0.9f}},
                                  {StrokeKind::ConstantReflectance, stroke}};
  const auto [set, cov] = strokes_of(cons, w, h);
  IntrinsicOptions o = exact_options();
  o.trim_reflectance = true;
  auto d = run(im, set, cov, o);
  ASSERT_TRUE(d) << d.error().to_string();
  EXPECT_EQ(d.value().stats.reflectance_pixels, 16u);
  cons[2].px = box(w, 2, 5, 17, 5);
  std::vector<double> I(im.rgb.begin(), im.rgb.end());
  const Eigen::VectorXd ref = literal_solve(I, w, h, 1, 1e-6, 1.0, cons, -1);
  EXPECT_LT(worst_difference(d.value(), ref), 1e-5);
}

TEST(Intrinsic, BadArgumentsAreErrors) {
  IntrinsicSolver s;
  Image empty;
  EXPECT_EQ(s.set_image(empty).error().code, ErrorCode::Argument);
  const Scene sc = make_scene(8, 8, 11, 2);
  IntrinsicOptions o;
  o.window = 4;
  EXPECT_EQ(s.set_image(sc.image, o).error().code, ErrorCode::Argument);
  o.window = 3;
  o.epsilon = 0;
  EXPECT_EQ(s.set_image(sc.image, o).error().code, ErrorCode::Argument);
  Image bad = sc.image;
  bad.rgb[5] = std::nanf("");
  EXPECT_EQ(s.set_image(bad).error().code, ErrorCode::Invalid);
  bad.rgb[5] = -0.5f;
  EXPECT_EQ(s.set_image(bad).error().code, ErrorCode::Invalid);
  Image tiny = sc.image;
  tiny.width = 2;
  tiny.height = 2;
  tiny.rgb.resize(12);
  EXPECT_EQ(s.set_image(tiny).error().code, ErrorCode::Argument);
  // No image set.
  IntrinsicSolver none;
  StrokeSet set;
  EXPECT_EQ(none.solve(set, StrokeCoverage{}).error().code, ErrorCode::Argument);
  // Coverage for another image.
  ASSERT_TRUE(s.set_image(sc.image));
  auto [set2, cov2] = strokes_of({{StrokeKind::FixedIllumination, {1000u}, {}}}, 8, 8);
  EXPECT_EQ(s.solve(set2, cov2).error().code, ErrorCode::Argument);
}

}  // namespace
}  // namespace dcurves
