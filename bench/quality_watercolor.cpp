// SPDX-License-Identifier: GPL-3.0-or-later
// Not a Google Benchmark: the measures of the video watercolor (thesis Part
// III ch. 6) — motion following, texture distortion (everywhere and at
// disocclusions), contrast stability, speed and memory — for bidirectional
// advection against the baselines (Max & Becker's forward-only layers, the
// shower door, a new texture every frame). Figures in docs/WATERCOLOR.md
// and docs/PERFORMANCE.md (scripts/quality-watercolor).
//
//   quality_watercolor [VIDEO] [--frames N] [--strips DIR] [--animation ANIM.svg]
//   quality_watercolor --memory N      (stream N synthetic 640×480 frames; peak RSS)
//
// Synthetic clips (640×480, optical flow estimated by DIS, the true motion
// known): a pan of (1.5, 0.5) px a frame, a zoom of 1% a frame about the
// centre, and a square crossing a static background (disocclusions). A
// diffusion-curve animation (default samples/animation/sunrise.svg, 24 fps,
// twice its size) advected along its exact motion (convert/motion.h)
// against the optical flow of its rendered frames.
#include <dcurves/convert/motion.h>
#include <dcurves/convert/watercolor.h>
#include <dcurves/format/animation.h>
#include <dcurves/raster/render.h>

#include "synthetic_video.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

using namespace dcurves;

namespace {

using testing::spots_frame;

constexpr int W = 640, H = 480;

struct Scheme {
  const char* name;
  Advection a;
  bool normalize;
};
const Scheme kSchemes[] = {
    {"bidirectional", Advection::Bidirectional, true},
    {"bidirectional, plain", Advection::Bidirectional, false},
    {"Max & Becker", Advection::MaxBecker, true},
    {"shower door", Advection::ShowerDoor, true},
    {"every frame", Advection::EveryFrame, true},
};

struct Run {
  std::vector<WatercolorFrame> out;
  WatercolorStats stats;
};

Run run(const std::vector<Image>& clip, const Scheme& s) {
  WatercolorOptions o;
  o.advection = s.a;
  o.normalize_contrast = s.normalize;
  o.keep_layers = true;
  auto w = WatercolorVideo::create(clip[0].width, clip[0].height, o);
  Run r;
  for (const Image& f : clip)
    if (!w->push(f, &r.out)) std::abort();
  if (!w->finish(&r.out)) std::abort();
  r.stats = w->stats();
  return r;
}

using dcurves::testing::correlation;

float bilinear(const std::vector<float>& p, int w, int h, double x, double y) {
  x = std::clamp(x, 0.0, w - 1.001), y = std::clamp(y, 0.0, h - 1.001);
  const int x0 = int(x), y0 = int(y);
  const double fx = x - x0, fy = y - y0;
  auto v = [&](int i, int j) { return double(p[std::size_t(j) * w + i]); };
  return float((v(x0, y0) * (1 - fx) + v(x0 + 1, y0) * fx) * (1 - fy) +
               (v(x0, y0 + 1) * (1 - fx) + v(x0 + 1, y0 + 1) * fx) * fy);
}

double percentile(std::vector<float> v, double q) {
  if (v.empty()) return 0;
  const std::size_t k = std::min(v.size() - 1, std::size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// Where frame t's pixel (x, y) is in frame t−1 (the true backward motion).
using Back = std::function<void(double x, double y, double* px, double* py)>;

// Motion following: pigment B of frame t−1 warped by the true motion against
// frame t's, margin px inside; min and median over t.
using BackAt = std::function<void(std::size_t t, double x, double y, double* px, double* py)>;
void follow_at(const Run& r, int w, int h, const BackAt& back, int margin, double* lo, double* med) {
  std::vector<double> c;
  for (std::size_t t = 1; t < r.out.size(); ++t) {
    std::vector<float> a, b;
    for (int y = margin; y < h - margin; y += 2)
      for (int x = margin; x < w - margin; x += 2) {
        double px, py;
        back(t, x, y, &px, &py);
        a.push_back(bilinear(r.out[t - 1].pigment, w, h, px, py));
        b.push_back(r.out[t].pigment[std::size_t(y) * w + x]);
      }
    c.push_back(correlation(a, b));
  }
  *lo = *std::min_element(c.begin(), c.end());
  *med = median(c);
}
void follow(const Run& r, const Back& back, int margin, double* lo, double* med) {
  follow_at(r, W, H, [&](std::size_t, double x, double y, double* px, double* py) { back(x, y, px, py); }, margin,
            lo, med);
}

// RMS of B per frame: the largest deviation from the clip's mean, relative.
double contrast_swing(const Run& r, double* mean_out) {
  std::vector<double> c;
  for (const auto& f : r.out) {
    double s = 0;
    for (float v : f.pigment) s += double(v) * v;
    c.push_back(std::sqrt(s / double(f.pigment.size())));
  }
  double mean = 0;
  for (double v : c) mean += v;
  mean /= double(c.size());
  double dev = 0;
  for (double v : c) dev = std::max(dev, std::abs(v / mean - 1));
  *mean_out = mean;
  return dev;
}

void distortion_stats(const Run& r, const std::vector<char>* mask_of_frame, long frames_from, double* mean,
                      double* p95, const std::function<bool(long t, int x, int y)>& in = nullptr) {
  (void)mask_of_frame;
  std::vector<float> d;
  for (long t = frames_from; t < long(r.out.size()); ++t)
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        if (!in || in(t, x, y)) d.push_back(r.out[t].distortion[std::size_t(y) * W + x]);
  double s = 0;
  for (float v : d) s += v;
  *mean = d.empty() ? 0 : s / double(d.size());
  *p95 = percentile(d, 0.95);
}

cv::Mat to_mat(const Image& im) {
  cv::Mat m(im.height, im.width, CV_8UC3);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const float* p = im.pixel(y, x);
      for (int c = 0; c < 3; ++c)
        m.at<cv::Vec3b>(y, x)[2 - c] = cv::saturate_cast<uchar>(std::lround(std::clamp(p[c], 0.f, 1.f) * 255));
    }
  return m;
}

cv::Mat pigment_mat(const std::vector<float>& b, int w, int h) {
  cv::Mat m(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const uchar v = cv::saturate_cast<uchar>(std::lround(128 + 40 * b[std::size_t(y) * w + x]));
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(v, v, v);
    }
  return m;
}

long peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

Image resized(const cv::Mat& bgr, int w, int h) {
  cv::Mat m;
  cv::resize(bgr, m, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  Image im{w, h, std::vector<float>(std::size_t(w) * h * 3)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) im.pixel(y, x)[c] = m.at<cv::Vec3b>(y, x)[2 - c] / 255.f;
  return im;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::string video, strips, animation = std::string(DCURVES_SOURCE_DIR) + "/samples/animation/sunrise.svg";
  int nframes = 60;
  long memory = 0;
  bool animation_only = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) nframes = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--strips") && i + 1 < argc) strips = argv[++i];
    else if (!std::strcmp(argv[i], "--memory") && i + 1 < argc) memory = std::atol(argv[++i]);
    else if (!std::strcmp(argv[i], "--animation") && i + 1 < argc) animation = argv[++i];
    else if (!std::strcmp(argv[i], "--animation-only")) animation_only = true;
    else video = argv[i];
  }

  if (memory > 0) {
    // Frames made one at a time and dropped once written: what is held is
    // the filter's own.
    auto w = WatercolorVideo::create(W, H, {});
    std::vector<WatercolorFrame> out;
    long most = 0, n_out = 0;
    for (long t = 0; t < memory; ++t) {
      const Image f = spots_frame(W, H, int(t), [](double x, double y, int k, double* u, double* v) {
        *u = x - 1.5 * k, *v = y - 0.5 * k;
      }, 0);
      if (!w->push(f, &out)) return 1;
      most = std::max(most, w->fields_held());
      n_out += long(out.size());
      out.clear();
    }
    if (!w->finish(&out)) return 1;
    n_out += long(out.size());
    std::printf("Memory: %ld frames of %dx%d streamed (tau 15,30), %ld out; at most %ld frame-sized buffers held; "
                "peak RSS %ld MB\n", memory, W, H, n_out, most, peak_rss_mb());
    return 0;
  }

  if (video.empty()) {
    const char* d = std::getenv("DCURVES_DATA");
    const char* home = std::getenv("HOME");
    video = (d ? std::string(d) : std::string(home ? home : ".") + "/.cache/dcurves") + "/opencv/vtest.avi";
  }
  const double vx = 1.5, vy = 0.5, z = 1.01, cx = W / 2.0, cy = H / 2.0;
  if (animation_only) nframes = 0;
  std::vector<Image> pan, zoom, occ;
  for (int t = 0; t < nframes; ++t) {
    pan.push_back(spots_frame(W, H, t, [&](double x, double y, int k, double* u, double* v) {
      *u = x - vx * k, *v = y - vy * k;
    }, 0));
    zoom.push_back(spots_frame(W, H, t, [&](double x, double y, int k, double* u, double* v) {
      const double s = std::pow(z, -k);
      *u = cx + (x - cx) * s, *v = cy + (y - cy) * s;
    }, 0));
    occ.push_back(testing::occluder_frame(W, H, t, 120, 4, 20));
  }
  const Back pan_back = [&](double x, double y, double* px, double* py) { *px = x - vx, *py = y - vy; };
  const Back zoom_back = [&](double x, double y, double* px, double* py) {
    *px = cx + (x - cx) / z, *py = cy + (y - cy) / z;
  };

  if (!animation_only)
  std::printf("Synthetic %dx%d, %d frames, DIS optical flow; tau 15,30; pigment texture B (RMS 1)\n", W, H, nframes);
  if (!animation_only)
  std::printf("  %-22s | follow pan     | follow zoom    | xi pan        | xi zoom       | xi uncovered  | contrast swing\n",
              "scheme");
  if (!animation_only)
  std::printf("  %-22s | min    median  | min    median  | mean   p95    | mean   p95    | mean   p95    | pan    zoom\n", "");
  std::vector<double> adv_ms, flow_ms;
  for (const Scheme& s : kSchemes) {
    if (animation_only) break;
    const Run rp = run(pan, s), rz = run(zoom, s), ro = run(occ, s);
    double pl, pm, zl, zm, xpm, xpp, xzm, xzp, xom, xop, cpm, czm;
    follow(rp, pan_back, 8, &pl, &pm);
    follow(rz, zoom_back, 8, &zl, &zm);
    distortion_stats(rp, nullptr, 0, &xpm, &xpp);
    distortion_stats(rz, nullptr, 0, &xzm, &xzp);
    // The background uncovered within the last 15 frames.
    distortion_stats(ro, nullptr, 15, &xom, &xop, [&](long t, int x, int y) {
      return testing::uncovered(W, H, t, 120, 4, 20, 15, x, y);
    });
    const double sp = contrast_swing(rp, &cpm), sz = contrast_swing(rz, &czm);
    std::printf("  %-22s | %.3f  %.3f   | %.3f  %.3f   | %.3f  %.3f  | %.3f  %.3f  | %.3f  %.3f  | %4.1f%%  %4.1f%%\n",
                s.name, pl, pm, zl, zm, xpm, xpp, xzm, xzp, xom, xop, 100 * sp, 100 * sz);
    if (s.a == Advection::Bidirectional && s.normalize) {
      for (const Run* r : {&rp, &rz, &ro}) {
        adv_ms.push_back(1e3 * r->stats.advection_seconds / double(r->stats.frames_out));
        flow_ms.push_back(1e3 * r->stats.flow_seconds / double(r->stats.frames_in));
      }
    }
    if (!strips.empty() && (s.a == Advection::Bidirectional || s.a == Advection::MaxBecker) && s.normalize) {
      // The pigment texture behind the crossing square, frames 20, 35, 50.
      std::vector<cv::Mat> row;
      for (int t : {20, 35, 50})
        if (t < nframes) row.push_back(pigment_mat(ro.out[t].pigment, W, H)(cv::Rect(0, 120, W, 240)));
      cv::Mat strip;
      cv::vconcat(row, strip);
      cv::resize(strip, strip, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
      cv::imwrite(strips + (s.a == Advection::Bidirectional ? "/occluder-bidirectional.jpg" : "/occluder-max-becker.jpg"),
                  strip, {cv::IMWRITE_JPEG_QUALITY, 88});
    }
  }
  if (!animation_only)
  std::printf("Speed (bidirectional, %dx%d, 2 pairs): advection + compositing %.1f ms/frame (median of the 3 clips), "
              "flow %.1f ms/frame\n", W, H, median(adv_ms), median(flow_ms));

  // A real clip: vtest.avi (static camera, walking people).
  cv::VideoCapture cap(video, cv::CAP_FFMPEG);
  std::vector<Image> real;
  cv::Mat f;
  while (int(real.size()) < nframes && cap.read(f)) real.push_back(resized(f, W, H));
  if (real.size() >= 2 && !animation_only) {
    for (const Scheme& s : kSchemes) {
      if (s.a == Advection::EveryFrame) continue;
      const Run r = run(real, s);
      double m, xm, xp;
      const double sw = contrast_swing(r, &m);
      distortion_stats(r, nullptr, 0, &xm, &xp);
      std::printf("  %s, %zu frames: %-22s xi mean %.3f p95 %.3f, contrast swing %.1f%%, advection %.1f ms/frame\n",
                  video.substr(video.rfind('/') + 1).c_str(), real.size(), s.name, xm, xp, 100 * sw,
                  1e3 * r.stats.advection_seconds / double(r.stats.frames_out));
      if (!strips.empty() && s.a == Advection::Bidirectional && s.normalize) {
        std::vector<cv::Mat> row;
        for (int t : {10, 30, 50})
          if (t < int(r.out.size())) {
            cv::Mat a = to_mat(real[t]), b = to_mat(r.out[t].image), ab;
            cv::hconcat(a, b, ab);
            row.push_back(ab);
          }
        cv::Mat strip;
        cv::vconcat(row, strip);
        cv::resize(strip, strip, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
        cv::imwrite(strips + "/vtest-watercolor.jpg", strip, {cv::IMWRITE_JPEG_QUALITY, 88});
      }
    }
  }

  // A diffusion-curve animation: exact motion against optical flow.
  if (auto anim = read_animation_file(animation)) {
    const double fps = 24, t0 = anim->keyframes.front().time, t1 = anim->keyframes.back().time;
    const int n = int(std::floor((t1 - t0) * fps + 1e-9)) + 1;
    RenderOptions ro;
    ro.scale = 2;
    Renderer rr;
    MotionRenderer mr;
    std::vector<Image> frames;
    std::vector<MotionField> bwd, fwd;
    std::vector<Document> docs;
    for (int k = 0; k < n; ++k) docs.push_back(frame_at(*anim, t0 + k / fps));
    for (int k = 0; k < n; ++k) {
      frames.push_back(*rr.render(docs[k], ro));
      bwd.push_back(k > 0 ? *mr.render(docs[k], docs[k - 1], ro) : MotionField{});
      fwd.push_back(k + 1 < n ? *mr.render(docs[k], docs[k + 1], ro) : MotionField{});
    }
    const int aw = frames[0].width, ah = frames[0].height;
    WatercolorOptions o;
    o.keep_layers = true;
    Run exact, flow;
    auto we = WatercolorVideo::create(aw, ah, o);
    for (int k = 0; k < n; ++k)
      if (!we->push(frames[k], bwd[k], fwd[k], &exact.out)) std::abort();
    if (!we->finish(&exact.out)) std::abort();
    flow = run(frames, kSchemes[0]);
    const BackAt truth = [&](std::size_t t, double x, double y, double* px, double* py) {
      const float* m = bwd[t].uv.data() + 2 * (std::size_t(y) * aw + std::size_t(x));
      *px = x + m[0], *py = y + m[1];
    };
    double el, em, fl, fm, exm, exp95, fxm, fxp95;
    follow_at(exact, aw, ah, truth, 4, &el, &em);
    follow_at(flow, aw, ah, truth, 4, &fl, &fm);
    auto xi = [&](const Run& r, double* mean, double* p95) {
      std::vector<float> d;
      for (const auto& f : r.out) d.insert(d.end(), f.distortion.begin(), f.distortion.end());
      double s = 0;
      for (float v : d) s += v;
      *mean = s / double(d.size());
      *p95 = percentile(d, 0.95);
    };
    xi(exact, &exm, &exp95);
    xi(flow, &fxm, &fxp95);
    std::printf("Animation %s, %d frames of %dx%d at %g fps; pigment B of frame t-1 moved by the exact motion "
                "against frame t:\n", animation.substr(animation.rfind('/') + 1).c_str(), n, aw, ah, fps);
    std::printf("  exact motion (diffused curve displacements): correlation min %.3f median %.3f; xi mean %.3f p95 %.3f\n",
                el, em, exm, exp95);
    std::printf("  optical flow (DIS on the rendered frames):   correlation min %.3f median %.3f; xi mean %.3f p95 %.3f\n",
                fl, fm, fxm, fxp95);
    if (!strips.empty()) {
      std::vector<cv::Mat> rows;
      for (int t : {n / 4, n / 2, 3 * n / 4}) {
        cv::Mat a = to_mat(exact.out[t].image), b = to_mat(flow.out[t].image), ab;
        cv::hconcat(a, b, ab);
        rows.push_back(ab);
      }
      cv::Mat strip;
      cv::vconcat(rows, strip);
      cv::imwrite(strips + "/sunrise-exact-vs-flow.jpg", strip, {cv::IMWRITE_JPEG_QUALITY, 90});
    }
  } else {
    std::printf("Animation %s: %s\n", animation.c_str(), anim.error().message.c_str());
  }
  return 0;
}
