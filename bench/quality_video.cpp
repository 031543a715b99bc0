// SPDX-License-Identifier: GPL-3.0-or-later
// Not a Google Benchmark: the measures of the video simplification (thesis
// Part II ch. 1) — flicker, popping, motion following, occlusion ghosts and
// speed — for the tapered 3D element against the per-frame 2D filter and the
// constant-width 3D element. Figures in docs/PERFORMANCE.md (scripts/quality).
//
//   quality_video [VIDEO] [--frames N] [--width W --height H]
//
// VIDEO (default: opencv-doc's vtest.avi, a static camera) is resized to
// W×H (default 640×480). Synthetic clips: a textured pan with a known flow
// and sensor noise, and an occluder crossing a static background.
#include <dcurves/convert/video.h>

#include "synthetic_video.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace dcurves;

namespace {

using testing::bilinear;
using testing::spots_frame;

template <class Where>
Image synth(int w, int h, int t, Where where, double noise) {
  return spots_frame(w, h, t, where, noise);
}

// Content moving by (vx, vy) px a frame.
Image pan_frame(int w, int h, int t, double vx, double vy, double noise) {
  return synth(w, h, t, [&](double x, double y, int k, double* u, double* v) { *u = x - k * vx, *v = y - k * vy; }, noise);
}

struct Change {
  double mse = 0;   // mean squared frame-to-frame change (0–1 values)
  double p99 = 0;   // 99th percentile of the per-pixel change (max over channels), in 1/255
  double psnr = 0;  // of frame t+1 (moved back) against frame t
};

// Frame-to-frame change of a clip whose content at (x, y) in frame t is at
// next(x, y) in frame t+1, on the pixels where mask (W·H) is true (all if
// empty), margin px from the borders.
using Next = std::function<void(double x, double y, double* nx, double* ny)>;
Change change(const std::vector<Image>& v, const Next& next, const std::vector<char>& mask, int margin) {
  std::vector<float> d;
  double s = 0;
  long n = 0;
  for (std::size_t t = 0; t + 1 < v.size(); ++t)
    for (int y = margin; y < v[t].height - margin; ++y)
      for (int x = margin; x < v[t].width - margin; ++x) {
        if (!mask.empty() && !mask[std::size_t(y) * v[t].width + x]) continue;
        float worst = 0;
        double nx, ny;
        next(x, y, &nx, &ny);
        for (int c = 0; c < 3; ++c) {
          const double e = bilinear(v[t + 1], nx, ny, c) - v[t].pixel(y, x)[c];
          s += e * e, ++n;
          worst = std::max(worst, float(std::abs(e)));
        }
        d.push_back(worst * 255);
      }
  Change c;
  c.mse = n ? s / n : 0;
  if (!d.empty()) {
    std::nth_element(d.begin(), d.begin() + long(d.size() * 0.99), d.end());
    c.p99 = d[std::size_t(d.size() * 0.99)];
  }
  c.psnr = c.mse > 0 ? 10 * std::log10(1 / c.mse) : 99;
  return c;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Filter {
  const char* name;
  VideoSimplifyOptions o;
};

std::vector<Filter> filters() {
  VideoSimplifyOptions f2d, flat, cone, taper, still;
  f2d.frames = 1;
  flat.taper = Taper::None;
  cone.taper = Taper::Linear;
  still.follow_flow = false;
  return {{"per-frame 2D", f2d},
          {"3D constant width", flat},
          {"3D linear taper", cone},
          {"3D round (default)", taper},
          {"3D, flow ignored", still}};
}

std::vector<Image> run(const std::vector<Image>& clip, const VideoSimplifyOptions& o, std::vector<double>* flow_s,
                       std::vector<double>* filter_s) {
  auto s = VideoSimplifier::create(clip[0].width, clip[0].height, o);
  if (!s) {
    std::fprintf(stderr, "quality_video: %s\n", s.error().message.c_str());
    std::exit(1);
  }
  std::vector<Image> out;
  double fl = 0, fi = 0;
  for (const Image& f : clip) {
    (void)s->push(f, &out);
    if (flow_s) flow_s->push_back(s->stats().flow_seconds - fl);
    if (filter_s) filter_s->push_back(s->stats().filter_seconds - fi);
    fl = s->stats().flow_seconds, fi = s->stats().filter_seconds;
  }
  (void)s->finish(&out);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::string video, strips;
  int nframes = 60, W = 640, H = 480;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) nframes = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--width") && i + 1 < argc) W = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--height") && i + 1 < argc) H = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--strips") && i + 1 < argc) strips = argv[++i];
    else video = argv[i];
  }
  if (video.empty()) {
    const char* d = std::getenv("DCURVES_DATA");
    const char* home = std::getenv("HOME");
    video = (d ? std::string(d) : std::string(home ? home : ".") + "/.cache/dcurves") + "/opencv/vtest.avi";
  }

  // 1. Synthetic motion with a known flow, noise σ = 2/255: the
  // motion-compensated frame-to-frame change, skipping the first and last
  // k frames (the element is cut there). A pan (which any time-invariant
  // filter follows, flow or not) and a zoom about the centre (which only a
  // flow-following one does).
  {
    const double vx = 1.5, vy = 0.5, z = 1.01;
    const int w = 256, h = 192;
    const double cx = w / 2.0, cy = h / 2.0;
    std::vector<Image> pan, zoom;
    for (int t = 0; t < 40; ++t) {
      pan.push_back(pan_frame(w, h, t, vx, vy, 2 / 255.0));
      zoom.push_back(synth(w, h, t, [&](double x, double y, int k, double* u, double* v) {
        const double s = std::pow(z, -k);
        *u = cx + (x - cx) * s, *v = cy + (y - cy) * s;
      }, 2 / 255.0));
    }
    const Next pan_next = [&](double x, double y, double* nx, double* ny) { *nx = x + vx, *ny = y + vy; };
    const Next zoom_next = [&](double x, double y, double* nx, double* ny) {
      *nx = cx + (x - cx) * z, *ny = cy + (y - cy) * z;
    };
    std::printf("Synthetic %dx%d, 40 frames, noise 2/255: pan (%.1f, %.1f) px/frame; zoom x%.2f/frame\n", w, h, vx, vy, z);
    std::printf("  %-20s %12s %9s %10s | %12s %9s %10s\n", "filter", "pan flicker", "p99/255", "follow dB",
                "zoom flicker", "p99/255", "follow dB");
    for (const Filter& f : filters()) {
      const auto po = run(pan, f.o, nullptr, nullptr), zo = run(zoom, f.o, nullptr, nullptr);
      const Change a = change(std::vector<Image>(po.begin() + 9, po.end() - 9), pan_next, {}, 16);
      const Change b = change(std::vector<Image>(zo.begin() + 9, zo.end() - 9), zoom_next, {}, 24);
      std::printf("  %-20s %12.3g %9.2f %10.2f | %12.3g %9.2f %10.2f\n", f.name, a.mse, a.p99, a.psnr, b.mse, b.p99,
                  b.psnr);
    }
  }

  // 2. Occluder: a 40×40 dark square crossing a static background at 3
  // px/frame. Ghost: the revealed pixels against the background's own
  // simplification, once uncovered for ≥ 2(k−1) frames and farther than
  // 4·size from the square.
  {
    const int w = 256, h = 128, n = 60, side = 40;
    std::vector<Image> bg, occ;
    for (int t = 0; t < n; ++t) {
      bg.push_back(pan_frame(w, h, 0, 0, 0, 0));
      Image f = bg.back();
      const int x0 = 10 + 3 * t, y0 = 44;
      for (int y = y0; y < y0 + side; ++y)
        for (int x = std::max(0, x0); x < std::min(w, x0 + side); ++x)
          for (int c = 0; c < 3; ++c) f.pixel(y, x)[c] = 0.05f;
      occ.push_back(f);
    }
    const VideoSimplifyOptions o;
    const auto ref = run(bg, o, nullptr, nullptr), got = run(occ, o, nullptr, nullptr);
    if (!strips.empty()) {
      // Rows: frames 6, 12, 20, 30; columns: input, output, the background's
      // output, 10 × |difference|.
      const int rows[] = {6, 12, 20, 30};
      cv::Mat strip(4 * h, 4 * w, CV_8UC3);
      for (int r = 0; r < 4; ++r) {
        const int t = rows[r];
        const Image* col[3] = {&occ[t], &got[t], &ref[t]};
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
              for (int k = 0; k < 3; ++k)
                strip.at<cv::Vec3b>(r * h + y, k * w + x)[2 - c] =
                    cv::saturate_cast<uchar>(std::lround(255 * col[k]->pixel(y, x)[c]));
              strip.at<cv::Vec3b>(r * h + y, 3 * w + x)[2 - c] = cv::saturate_cast<uchar>(
                  std::lround(2550 * std::abs(got[t].pixel(y, x)[c] - ref[t].pixel(y, x)[c])));
            }
      }
      cv::imwrite(strips + "/video-occluder.jpg", strip, {cv::IMWRITE_JPEG_QUALITY, 88});
    }
    // The largest difference by the number of frames since the pixel was
    // last covered, at least `margin` px from the square now; for the
    // default filter and for one that never truncates (threshold 100).
    const int ages[] = {1, 3, 5, 9, 17};
    auto ghost = [&](const std::vector<Image>& out, int margin, double* worst) {
      std::vector<int> last(std::size_t(w) * h, -1000);  // last frame that covered each pixel
      for (int t = 0; t < n; ++t) {
        const int x0 = 10 + 3 * t, y0 = 44;
        for (int y = y0; y < y0 + side; ++y)
          for (int x = std::max(0, x0); x < std::min(w, x0 + side); ++x) last[std::size_t(y) * w + x] = t;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            const int l = last[std::size_t(y) * w + x];
            const int dx = std::max({x0 - x, x - (x0 + side - 1), 0}), dy = std::max({y0 - y, y - (y0 + side - 1), 0});
            if (l < 0 || std::max(dx, dy) < margin) continue;
            int a = 4;
            while (a > 0 && t - l < ages[a]) --a;
            if (t - l < ages[0]) continue;
            for (int c = 0; c < 3; ++c)
              worst[a] = std::max(worst[a], double(std::abs(out[t].pixel(y, x)[c] - ref[t].pixel(y, x)[c])) * 255);
          }
      }
    };
    VideoSimplifyOptions trusting;
    trusting.threshold = 100;
    const auto blind = run(occ, trusting, nullptr, nullptr);
    std::printf("Occluder 40x40 at 3 px/frame over a static texture: largest difference (/255) of the revealed\n"
                "pixels from the background's own simplification, by frames since uncovered\n");
    for (int margin : {12, 28})
      for (int k = 0; k < 2; ++k) {
        double worst[5] = {0};
        ghost(k == 0 ? got : blind, margin, worst);
        std::printf("  %-28s %2d px from the square:", k == 0 ? "default (truncated)" : "never truncated (threshold 100)",
                    margin);
        const char* label[] = {"1-2", "3-4", "5-8", "9-16", "17+"};
        for (int a = 0; a < 5; ++a) std::printf("  %s: %.1f", label[a], worst[a]);
        std::printf("\n");
      }
  }

  // 3. A real clip: static regions, speed.
  cv::VideoCapture cap(video);
  if (!cap.isOpened()) {
    std::printf("%s: cannot open (run scripts/setup); no real-clip figures\n", video.c_str());
    return 0;
  }
  std::vector<Image> clip;
  cv::Mat m, r;
  while ((int)clip.size() < nframes && cap.read(m)) {
    cv::resize(m, r, cv::Size(W, H), 0, 0, cv::INTER_AREA);
    Image im;
    im.width = W, im.height = H;
    im.rgb.resize(std::size_t(W) * H * 3);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        for (int c = 0; c < 3; ++c) im.pixel(y, x)[c] = r.at<cv::Vec3b>(y, x)[2 - c] / 255.f;
    clip.push_back(std::move(im));
  }
  // Static: the input changes by less than 8/255 (every channel) between
  // every pair of consecutive frames.
  std::vector<char> still(std::size_t(W) * H, 1);
  for (std::size_t t = 0; t + 1 < clip.size(); ++t)
    for (std::size_t k = 0; k < still.size(); ++k)
      for (int c = 0; c < 3; ++c)
        if (std::abs(clip[t + 1].rgb[3 * k + c] - clip[t].rgb[3 * k + c]) > 8 / 255.f) still[k] = 0;
  long nstill = std::count(still.begin(), still.end(), 1);
  std::printf("%s: %zu frames at %dx%d, static pixels %.1f%%\n", video.c_str(), clip.size(), W, H,
              100.0 * nstill / still.size());
  std::printf("  %-20s %12s %10s %10s %10s\n", "filter", "flicker MSE", "p99 /255", "flow s/f", "filter s/f");
  std::vector<std::vector<Image>> outs;
  for (const Filter& f : filters()) {
    std::vector<double> fl, fi;
    const auto out = run(clip, f.o, &fl, &fi);
    const std::size_t skip = std::min<std::size_t>(9, out.size() / 2), warm = std::min<std::size_t>(17, fl.size() - 1);
    std::vector<Image> mid(out.begin() + long(skip), out.end() - long(skip));
    const Change c = change(mid, [](double x, double y, double* nx, double* ny) { *nx = x, *ny = y; }, still, 4);
    // Per frame: the median over the frames pushed after the window filled.
    std::vector<double> flm(fl.begin() + long(warm), fl.end()), fim(fi.begin() + long(warm), fi.end());
    std::printf("  %-20s %12.3g %10.2f %10.3f %10.3f\n", f.name, c.mse, c.p99, median(flm), median(fim));
    outs.push_back(out);
  }
  if (!strips.empty() && clip.size() >= 30) {
    auto put = [](cv::Mat& m, int y0, int x0, const Image& im, int sx, int sy, int w, int h) {
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          for (int c = 0; c < 3; ++c)
            m.at<cv::Vec3b>(y0 + y, x0 + x)[2 - c] =
                cv::saturate_cast<uchar>(std::lround(255 * im.pixel(sy + y, sx + x)[c]));
    };
    // Frames 24-26 (columns), a 200×200 crop around the walkers: input,
    // per-frame 2D, 3D round.
    const int cw = 200, ch = 200, sx = std::min(W - cw, W * 3 / 8), sy = std::min(H - ch, H / 3);
    cv::Mat m(3 * ch, 3 * cw, CV_8UC3);
    for (int k = 0; k < 3; ++k) {
      put(m, 0, k * cw, clip[24 + k], sx, sy, cw, ch);
      put(m, ch, k * cw, outs[0][24 + k], sx, sy, cw, ch);
      put(m, 2 * ch, k * cw, outs[3][24 + k], sx, sy, cw, ch);
    }
    cv::imwrite(strips + "/video-frames.jpg", m, {cv::IMWRITE_JPEG_QUALITY, 88});
    // Fig. 1.4: one scanline (the crop's middle row) against time (down),
    // for the input, per-frame 2D, 3D constant width, 3D round.
    const int row = sy + ch / 2, T = int(clip.size());
    const std::vector<Image>* src[4] = {&clip, &outs[0], &outs[1], &outs[3]};
    cv::Mat sl(4 * (2 * T + 4), W, CV_8UC3, cv::Scalar(255, 255, 255));
    for (int k = 0; k < 4; ++k)
      for (int t = 0; t < T; ++t)
        for (int rep = 0; rep < 2; ++rep) put(sl, k * (2 * T + 4) + 2 * t + rep, 0, (*src[k])[t], 0, row, W, 1);
    cv::imwrite(strips + "/video-scanline.jpg", sl, {cv::IMWRITE_JPEG_QUALITY, 88});
  }
  return 0;
}
