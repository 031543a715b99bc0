// SPDX-License-Identifier: GPL-3.0-or-later
// The functions dcurves.wasm exports (web/dcurves.mjs calls them; docs/WEB.md
// is the user's API). A plain C interface over numbers and UTF-8 strings in
// the module's memory: no embind, so the module stays small.
//
// Documents live in a table of handles (> 0) until dcw_free(); each keeps a
// Renderer, so a re-render (pan, zoom, resize) reuses its buffers and its
// warm start. Calls come from one thread (the module's) and each returns
// before the next starts; dcurves-mt.wasm renders on its worker threads
// meanwhile. Errors are values: a call that fails returns 0
// and dcw_error() describes it; nothing throws across this boundary.
#include <dcurves/core/parallel.h>
#include <dcurves/core/result.h>
#include <dcurves/format/document.h>
#include <dcurves/format/io.h>
#include <dcurves/format/memory.h>
#include <dcurves/format/svg.h>
#include <dcurves/raster/render.h>

#include <emscripten/emscripten.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace dcurves;

struct Entry {
  Document doc;
  Renderer renderer;
};

std::map<int, std::unique_ptr<Entry>> g_docs;
int g_next = 1;
std::string g_error_json = "null";  // the last failure
std::string g_text;                 // the last string result (info, SVG, ...)
std::vector<std::uint8_t> g_rgba;   // the last RGBA8 render
Image g_image;                      // the last float render
std::string g_warnings = "[]";      // the last load's warnings

// The largest output the web build renders, pixels: about 1.9 GB of the
// module's 4 GB at the blur's 120 bytes a pixel (format/memory.h); the
// memory check of render() still applies below it.
constexpr long long kMaxWebPixels = 16LL << 20;

void json_string(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          out += b;
        } else {
          out += char(c);
        }
    }
  }
  out += '"';
}

void json_number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  out += b;
}

// ,"file":…,"line":…,"column":…,"message":…,"text":…} (closes the object).
void json_located(std::string& out, const std::string& file, int line, int column, const std::string& message,
                  const std::string& text) {
  out += ",\"file\":";
  json_string(out, file);
  out += ",\"line\":" + std::to_string(line) + ",\"column\":" + std::to_string(column) + ",\"message\":";
  json_string(out, message);
  out += ",\"text\":";
  json_string(out, text);
  out += '}';
}

void set_error(const Error& e) {
  std::string j = "{\"code\":";
  j += std::to_string(int(e.code));
  j += ",\"codeName\":";
  json_string(j, error_code_name(e.code));
  json_located(j, e.file, e.line, e.column, e.message, e.to_string());
  g_error_json = std::move(j);
}

Entry* find(int h) {
  const auto it = g_docs.find(h);
  if (it == g_docs.end()) {
    set_error(make_error(ErrorCode::Argument, "no document " + std::to_string(h) + " (freed?)"));
    return nullptr;
  }
  return it->second.get();
}

// The option block of dcw_render / dcw_output_size, in this order (JS:
// dcurves.mjs packOptions):
//   0 width  1 height  2 scale  3 has_viewport  4-7 viewport x y w h
//   8 blur   9 tolerance  10 offset  11-13 background r g b  14 preview
//   15 warm start (from the previous render of the same size)
//   16 threads (0: all the module has; the image does not depend on it)
constexpr int kOptionCount = 17;

Result<RenderOptions> unpack(const double* o, int n) {
  if (n != kOptionCount) return make_error(ErrorCode::Internal, "option block of the wrong size");
  RenderOptions r;
  const auto whole = [](double v, const char* what) -> Result<int> {
    if (!(v >= 0) || v > 1e6 || v != std::floor(v))
      return make_error(ErrorCode::Argument, std::string(what) + " must be a whole number in [0, 1000000]");
    return int(v);
  };
  auto w = whole(o[0], "width");
  if (!w) return w.error();
  auto h = whole(o[1], "height");
  if (!h) return h.error();
  r.width = *w;
  r.height = *h;
  if (!(o[2] >= 0) || !std::isfinite(o[2])) return make_error(ErrorCode::Argument, "scale must be >= 0");
  r.scale = o[2];
  if (o[3] != 0) {
    for (int k = 4; k < 8; ++k)
      if (!std::isfinite(o[k])) return make_error(ErrorCode::Argument, "viewport values must be finite");
    if (!(o[6] > 0) || !(o[7] > 0)) return make_error(ErrorCode::Argument, "viewport width and height must be > 0");
    r.viewport = Viewport{o[4], o[5], o[6], o[7]};
  }
  r.blur = o[8] != 0;
  if (!(o[9] > 0) || !std::isfinite(o[9])) return make_error(ErrorCode::Argument, "tolerance must be > 0");
  r.tolerance = o[9];
  r.offset = o[10];
  for (int k = 0; k < 3; ++k) {
    if (!(o[11 + k] >= 0 && o[11 + k] <= 1)) return make_error(ErrorCode::Argument, "background values must be in [0, 1]");
  }
  r.background = Rgb{float(o[11]), float(o[12]), float(o[13])};
  r.preview = o[14] != 0;
  if (!(o[16] >= 0 && o[16] <= 1024) || o[16] != std::floor(o[16]))
    return make_error(ErrorCode::Argument, "threads must be a whole number in [0, 1024]");
  r.threads = int(o[16]);
  return r;
}

Result<OutputSize> checked_size(const Document& doc, const RenderOptions& ro) {
  auto sz = output_size(doc, ro);
  if (!sz) return sz.error();
  if (static_cast<long long>(sz->width) * sz->height > kMaxWebPixels)
    return make_error(ErrorCode::Limit, std::to_string(sz->width) + "x" + std::to_string(sz->height) +
                                            " is beyond the browser build's limit of " +
                                            std::to_string(kMaxWebPixels) + " pixels");
  return *sz;
}

}  // namespace

extern "C" {

// "0.1.0"
EMSCRIPTEN_KEEPALIVE const char* dcw_version() { return DCURVES_WEB_VERSION; }

// The threads a render may use: 1 in the single-thread module, min(cores,
// 8) in dcurves-mt.wasm.
EMSCRIPTEN_KEEPALIVE int dcw_max_threads() { return default_threads(); }

// JSON of the last failure: {code, codeName, file, line, column, message,
// text} ("file:line:column: error: message"), or null.
EMSCRIPTEN_KEEPALIVE const char* dcw_error() { return g_error_json.c_str(); }

// JSON array of the last load's warnings: [{kind, file, line, column, message, text}].
EMSCRIPTEN_KEEPALIVE const char* dcw_warnings() { return g_warnings.c_str(); }

// Parses n bytes (SVG, gzip-compressed SVG or the 2008 XML; sniffed) named
// `name` in messages. A handle > 0, or 0 (dcw_error()).
EMSCRIPTEN_KEEPALIVE int dcw_load(const char* bytes, int n, const char* name) {
  std::vector<ReadWarning> warnings;
  auto doc = parse_document(std::string(bytes, std::size_t(std::max(n, 0))), FileFormat::Unknown,
                            name && *name ? name : "<memory>", Limits{}, &warnings);
  g_warnings = "[";
  for (std::size_t i = 0; i < warnings.size(); ++i) {
    const ReadWarning& w = warnings[i];
    if (i) g_warnings += ',';
    g_warnings += "{\"kind\":\"warning\"";
    json_located(g_warnings, w.file, w.line, w.column, w.message, w.to_string());
  }
  g_warnings += ']';
  if (!doc) {
    set_error(doc.error());
    return 0;
  }
  const int h = g_next++;
  auto e = std::make_unique<Entry>();
  e->doc = std::move(*doc);
  g_docs.emplace(h, std::move(e));
  return h;
}

EMSCRIPTEN_KEEPALIVE void dcw_free(int h) { g_docs.erase(h); }

// JSON: {width, height, space, curves, hasPreview, points, blurred}.
EMSCRIPTEN_KEEPALIVE const char* dcw_info(int h) {
  Entry* e = find(h);
  if (!e) return nullptr;
  const Document& d = e->doc;
  std::size_t segments = 0;
  bool blurred = false;
  for (const Curve& c : d.curves) {
    segments += c.segment_count();
    for (const BlurStop& b : c.blur) blurred |= b.sigma > 0;
  }
  g_text = "{\"width\":";
  json_number(g_text, d.canvas.width);
  g_text += ",\"height\":";
  json_number(g_text, d.canvas.height);
  g_text += ",\"space\":";
  json_string(g_text, diffusion_space_name(d.space));
  g_text += ",\"curves\":" + std::to_string(d.curves.size()) + ",\"segments\":" + std::to_string(segments) +
            ",\"blurred\":" + (blurred ? "true" : "false") +
            ",\"hasPreview\":" + (d.preview ? "true" : "false") + "}";
  return g_text.c_str();
}

// The document in our SVG (spec/format.md), as the native writer gives it.
EMSCRIPTEN_KEEPALIVE const char* dcw_to_svg(int h) {
  Entry* e = find(h);
  if (!e) return nullptr;
  g_text = write_svg(e->doc);
  return g_text.c_str();
}

// The output size for the options (kOptionCount doubles): 1 and *w, *h, or 0.
EMSCRIPTEN_KEEPALIVE int dcw_output_size(int h, const double* opts, int n, int* w, int* hh) {
  Entry* e = find(h);
  if (!e) return 0;
  auto ro = unpack(opts, n);
  if (!ro) return set_error(ro.error()), 0;
  auto sz = checked_size(e->doc, *ro);
  if (!sz) return set_error(sz.error()), 0;
  *w = sz->width;
  *hh = sz->height;
  return 1;
}

// Renders; format 0: RGBA8 (alpha 255; each channel quantized as the PNG
// writer does, round(clamp(v,0,1)·255)), 1: float32 RGB, sRGB-encoded, as
// the renderer gives it. Returns the pixels' address (valid until the next
// render) and sets *w, *h; 0 on failure.
EMSCRIPTEN_KEEPALIVE void* dcw_render(int h, const double* opts, int n, int format, int* w, int* hh) {
  Entry* e = find(h);
  if (!e) return nullptr;
  auto ro = unpack(opts, n);
  if (!ro) return set_error(ro.error()), nullptr;
  if (auto sz = checked_size(e->doc, *ro); !sz) return set_error(sz.error()), nullptr;
  e->renderer.warm_start = opts[15] != 0;
  auto img = e->renderer.render(e->doc, *ro);
  if (!img) return set_error(img.error()), nullptr;
  *w = img->width;
  *hh = img->height;
  if (format == 1) {
    g_rgba = {};
    g_image = std::move(*img);
    return g_image.rgb.data();
  }
  g_image = {};
  const std::size_t px = std::size_t(img->width) * std::size_t(img->height);
  g_rgba.resize(4 * px);
  const float* s = img->rgb.data();
  std::uint8_t* d = g_rgba.data();
  for (std::size_t i = 0; i < px; ++i, s += 3, d += 4) {
    for (int c = 0; c < 3; ++c) {
      const float v = std::min(std::max(0.f, s[c]), 1.f);
      d[c] = std::uint8_t(int(double(v) * 255.0 + 0.5));  // image/codecs.h to_u8
    }
    d[3] = 255;
  }
  return g_rgba.data();
}

// JSON of the last render of document h: {cycles, errorEstimate, converged,
// blurCycles, sources, secondsRaster, secondsSolve, secondsBlur}.
EMSCRIPTEN_KEEPALIVE const char* dcw_stats(int h) {
  Entry* e = find(h);
  if (!e) return nullptr;
  const RenderStats& s = e->renderer.stats();
  g_text = "{\"cycles\":" + std::to_string(s.cycles) + ",\"errorEstimate\":";
  json_number(g_text, s.error_estimate);
  g_text += std::string(",\"converged\":") + (s.converged ? "true" : "false") +
            ",\"blurCycles\":" + std::to_string(s.blur_cycles) + ",\"sources\":" + std::to_string(s.sources) +
            ",\"secondsRaster\":";
  json_number(g_text, s.seconds_raster);
  g_text += ",\"secondsSolve\":";
  json_number(g_text, s.seconds_solve);
  g_text += ",\"secondsBlur\":";
  json_number(g_text, s.seconds_blur);
  g_text += '}';
  return g_text.c_str();
}

}  // extern "C"
