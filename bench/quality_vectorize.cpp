// SPDX-License-Identifier: GPL-3.0-or-later
// Vectorizer quality and speed over real photos (issue: photo → diffusion
// curves). For each photo: resize to --width px wide (area filter), then
// vectorize with the defaults, render at the same size, and report PSNR
// against the resized photo, curves, control points and times; then the
// PSNR / curve-count trade-off as --min-lifetime grows, as a Markdown table
// and a plot (PNG). Run by scripts/quality; figures go to docs/PERFORMANCE.md.
//
//   quality_vectorize [--width 512] [--out DIR] [--lifetimes 0,2,4,...]
//                     [--despeckle N] [--offset-factor F] [--min-offset D]
//                     [--color-tolerance E] [--canny-high H] [--canny-low L] [--no-blur]
//                     [--render-offset D] [--analyze] [--fit-tolerance T]
//                     [--opttolerance T] [--sharp-blur S] [--color-fit N]
//                     [--color-fit-mu M] PHOTO...
#include <dcurves/format/geometry.h>
#include <dcurves/format/io.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>
#include <dcurves/vectorize/vectorize.h>

#include "bench_photos.h"

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace dcurves;

namespace {

double psnr(const Image& a, const Image& b) {
  double se = 0;
  for (std::size_t k = 0; k < a.rgb.size(); ++k) {
    const double d = std::clamp(a.rgb[k], 0.f, 1.f) - std::clamp(b.rgb[k], 0.f, 1.f);
    se += d * d;
  }
  const double mse = se / a.rgb.size();
  return mse > 0 ? 10 * std::log10(1 / mse) : 99;
}

using bench::resized;

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Row {
  std::string name;
  double lifetime, psnr, seconds_vectorize, seconds_render;
  std::size_t curves, points;
};

// A line plot of PSNR against curve count, one polyline per photo.
void plot(const std::vector<Row>& rows, const std::vector<std::string>& names, const std::string& path) {
  const int W = 900, H = 560, L = 80, R = 200, T = 40, B = 70;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  double maxc = 1, minp = 99, maxp = 0;
  for (const Row& r : rows) {
    maxc = std::max(maxc, double(r.curves));
    minp = std::min(minp, r.psnr);
    maxp = std::max(maxp, r.psnr);
  }
  minp = std::floor(minp - 1), maxp = std::ceil(maxp + 1);
  auto X = [&](double c) { return L + (W - L - R) * c / maxc; };
  auto Y = [&](double p) { return H - B - (H - T - B) * (p - minp) / (maxp - minp); };
  cv::rectangle(img, {L, T}, {W - R, H - B}, {0, 0, 0}, 1);
  for (double p = minp; p <= maxp; p += 1) {
    cv::line(img, {L - 4, int(Y(p))}, {L, int(Y(p))}, {0, 0, 0});
    if (int(p) % 2 == 0)
      cv::putText(img, std::to_string(int(p)), {L - 36, int(Y(p)) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0});
  }
  const double step = std::pow(10, std::floor(std::log10(maxc / 2)));
  for (double c = 0; c <= maxc; c += step) {
    cv::line(img, {int(X(c)), H - B}, {int(X(c)), H - B + 4}, {0, 0, 0});
    cv::putText(img, std::to_string(int(c)), {int(X(c)) - 14, H - B + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0});
  }
  cv::putText(img, "curves", {(W - R) / 2, H - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0});
  cv::putText(img, "PSNR dB", {8, T - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0});
  cv::putText(img, "render(vectorize(photo)) vs photo as --min-lifetime grows (right to left)",
              {L + 60, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0});
  const cv::Scalar colours[] = {{200, 60, 30}, {40, 140, 40}, {30, 60, 200}, {150, 50, 150}, {20, 150, 170}, {100, 100, 100}};
  for (std::size_t n = 0; n < names.size(); ++n) {
    const cv::Scalar col = colours[n % 6];
    std::vector<cv::Point> pts;
    for (const Row& r : rows)
      if (r.name == names[n]) pts.emplace_back(int(X(double(r.curves))), int(Y(r.psnr)));
    for (std::size_t k = 0; k < pts.size(); ++k) {
      cv::circle(img, pts[k], 3, col, cv::FILLED, cv::LINE_AA);
      if (k) cv::line(img, pts[k - 1], pts[k], col, 2, cv::LINE_AA);
    }
    cv::line(img, {W - R + 15, T + 20 + 22 * int(n)}, {W - R + 40, T + 20 + 22 * int(n)}, col, 2);
    cv::putText(img, names[n], {W - R + 48, T + 25 + 22 * int(n)}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0});
  }
  Image out;
  out.width = W;
  out.height = H;
  out.rgb.resize(std::size_t(W) * H * 3);
  for (int i = 0; i < H; ++i)
    for (int j = 0; j < W; ++j) {
      const cv::Vec3b p = img.at<cv::Vec3b>(i, j);  // BGR
      for (int k = 0; k < 3; ++k) out.pixel(i, j)[k] = p[2 - k] / 255.f;
    }
  if (Status s = write_image(out, path); !s) std::fprintf(stderr, "%s\n", s.error().to_string().c_str());
}


// Where the error is: the squared error split by distance to the nearest
// curve (curves drawn into a mask by dense sampling, then a distance
// transform). Prints, per band, the share of pixels and of squared error.
void error_bands(const Document& doc, const Image& a, const Image& b, const std::string& name) {
  cv::Mat mask(a.height, a.width, CV_8U, cv::Scalar(255));
  for (const Curve& c : doc.curves) {
    const ArcLength arc(c);
    const int n = std::max(2, int(std::ceil(arc.total() * 3)) + 1);
    for (int k = 0; k < n; ++k) {
      const CurveParam p = arc.param(double(k) / (n - 1));
      const Vec2 q = bezier_point(c.segment(p.segment), p.t);
      const int x = int(std::floor(q.x)), y = int(std::floor(q.y));
      if (x >= 0 && y >= 0 && x < a.width && y < a.height) mask.at<std::uint8_t>(y, x) = 0;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_5);
  const double edges[] = {0, 1.5, 3.5, 6.5, 1e9};
  double px[4] = {0}, se[4] = {0}, total = 0;
  for (int i = 0; i < a.height; ++i)
    for (int j = 0; j < a.width; ++j) {
      const float d = dist.at<float>(i, j);
      int band = 0;
      while (band < 3 && d >= edges[band + 1]) ++band;
      double e = 0;
      for (int c = 0; c < 3; ++c) {
        const double v = std::clamp(a.pixel(i, j)[c], 0.f, 1.f) - std::clamp(b.pixel(i, j)[c], 0.f, 1.f);
        e += v * v;
      }
      px[band] += 1;
      se[band] += e;
      total += e;
    }
  const double npx = double(a.width) * a.height;
  std::printf("%s error by distance to a curve: ", name.c_str());
  const char* label[] = {"<1.5px", "1.5-3.5", "3.5-6.5", ">6.5"};
  for (int k = 0; k < 4; ++k)
    std::printf("%s: %.0f%% px %.0f%% err; ", label[k], 100 * px[k] / npx, 100 * se[k] / total);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  int width = 512;
  fs::path out_dir;
  std::vector<double> lifetimes{0, 2, 4, 6, 8, 12, 16, 22};
  std::vector<std::string> photos;
  VectorizeOptions base;  // the defaults, unless changed below (for experiments)
  double render_offset = RenderOptions{}.offset;
  bool analyze = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--width" && i + 1 < argc) width = std::atoi(argv[++i]);
    else if (a == "--despeckle" && i + 1 < argc) base.despeckle = std::atoi(argv[++i]);
    else if (a == "--offset-factor" && i + 1 < argc) base.sample.offset_factor = std::atof(argv[++i]);
    else if (a == "--min-offset" && i + 1 < argc) base.sample.min_offset = std::atof(argv[++i]);
    else if (a == "--color-tolerance" && i + 1 < argc) base.sample.color_tolerance = std::atof(argv[++i]);
    else if (a == "--outlier-window" && i + 1 < argc) base.sample.outlier_window = std::atoi(argv[++i]);
    else if (a == "--spacing" && i + 1 < argc) base.sample.spacing = std::atof(argv[++i]);
    else if (a == "--canny-high" && i + 1 < argc) base.structure.canny_high = std::atof(argv[++i]);
    else if (a == "--canny-low" && i + 1 < argc) base.structure.canny_low = std::atof(argv[++i]);
    else if (a == "--no-blur") base.blur = false;
    else if (a == "--analyze") analyze = true;
    else if (a == "--fit-tolerance" && i + 1 < argc) base.fit.tolerance = std::atof(argv[++i]);
    else if (a == "--opttolerance" && i + 1 < argc) base.fit.opttolerance = std::atof(argv[++i]);
    else if (a == "--sharp-blur" && i + 1 < argc) base.sharp_blur = std::atof(argv[++i]);
    else if (a == "--render-offset" && i + 1 < argc) render_offset = std::atof(argv[++i]);
    else if (a == "--out" && i + 1 < argc) out_dir = argv[++i];
    else if (a == "--color-fit" && i + 1 < argc) base.color_fit.iterations = std::atoi(argv[++i]);
    else if (a == "--color-fit-mu" && i + 1 < argc) base.color_fit.regularization = std::atof(argv[++i]);
    else if (a == "--lifetimes" && i + 1 < argc) {
      lifetimes.clear();
      std::stringstream ss(argv[++i]);
      std::string v;
      while (std::getline(ss, v, ',')) lifetimes.push_back(std::stod(v));
    } else photos.push_back(a);
  }
  if (photos.empty()) {
    std::fprintf(stderr, "usage: quality_vectorize [--width W] [--out DIR] [--lifetimes a,b,..] PHOTO...\n");
    return 2;
  }
  if (!out_dir.empty()) fs::create_directories(out_dir);
  std::vector<Row> rows;
  std::vector<std::string> names;
  std::printf("| photo | size | curves | control points | PSNR dB | vectorize s | render s |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  double sum_psnr = 0;
  for (const std::string& path : photos) {
    auto full = read_image(path);
    if (!full) {
      std::fprintf(stderr, "%s\n", full.error().to_string().c_str());
      return 1;
    }
    const Image img = resized(*full, width);
    const std::string name = fs::path(path).stem().string();
    names.push_back(name);
    for (double L : lifetimes) {
      VectorizeOptions o = base;
      o.min_lifetime = L;
      o.color_fit.offset = render_offset;  // fit for the render measured below
      const double t0 = now();
      VectorizeStats st;
      auto doc = vectorize(img, o, {}, &st);
      const double t1 = now();
      if (!doc) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), doc.error().to_string().c_str());
        return 1;
      }
      RenderOptions ro;
      ro.offset = render_offset;
      auto back = render(*doc, ro);
      const double t2 = now();
      if (!back) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), back.error().to_string().c_str());
        return 1;
      }
      const Row r{name, L, psnr(*back, img), t1 - t0, t2 - t1, st.curves, st.control_points};
      rows.push_back(r);
      if (!out_dir.empty() && L == 12)  // a simplified level (thesis Fig. 3.11c)
        (void)write_image(*back, (out_dir / (name + "-lifetime12-render.png")).string());
      if (L == lifetimes.front()) {
        sum_psnr += r.psnr;
        std::printf("| %s | %dx%d | %zu | %zu | %.2f | %.2f | %.2f |\n", name.c_str(), img.width, img.height,
                    r.curves, r.points, r.psnr, r.seconds_vectorize, r.seconds_render);
        std::fflush(stdout);
        if (analyze) error_bands(*doc, *back, img, name);
        if (!out_dir.empty()) {
          // Renders go to DIR (docs); the resized photo, the document and a
          // diff image (|render − photo| × 4) to DIR/local, for looking at
          // (not committed: the photos are opencv-doc's).
          const fs::path local = out_dir / "local";
          fs::create_directories(local);
          (void)write_image(img, (local / (name + "-photo.png")).string());
          (void)write_image(*back, (out_dir / (name + "-render.png")).string());
          Image diff = *back;  // |render − photo| × 4
          for (std::size_t k = 0; k < diff.rgb.size(); ++k)
            diff.rgb[k] = std::min(1.f, 4 * std::fabs(back->rgb[k] - img.rgb[k]));
          (void)write_image(diff, (local / (name + "-diff.png")).string());
          (void)save_document(*doc, (local / (name + ".svg")).string());
        }
      }
    }
  }
  std::printf("\nmean PSNR at full detail: %.2f dB over %zu photos\n\n", sum_psnr / photos.size(), photos.size());
  std::printf("| photo | --min-lifetime | curves | control points | PSNR dB |\n|---|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf("| %s | %g | %zu | %zu | %.2f |\n", r.name.c_str(), r.lifetime, r.curves, r.points, r.psnr);
  if (!out_dir.empty()) plot(rows, names, (out_dir / "lifetime-tradeoff.png").string());
  return 0;
}
