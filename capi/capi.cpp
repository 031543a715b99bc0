// SPDX-License-Identifier: GPL-3.0-or-later
// The C API (include/dcurves/dcurves.h) over the C++ modules. Every entry
// point catches everything: no exception crosses into C; the message of the
// last failure is kept per thread.
#include <dcurves/core/plugin.h>
#include <dcurves/dcurves.h>

#include <dcurves/format/io.h>
#include <dcurves/format/memory.h>
#include <dcurves/format/orzan2008.h>
#include <dcurves/format/svg.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>
#include <dcurves/vectorize/vectorize.h>
#include <dcurves/vectorize/vision_plugin.h>
#ifdef DCURVES_HAVE_mesh
#include <dcurves/mesh/mesh.h>
#include <dcurves/mesh/outputs.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <optional>
#include <string>
#include <string_view>

struct dcv_document {
  dcurves::Document doc;
};

namespace {

using namespace dcurves;

const PluginInfo kVision{"vision", "the dcurves vision plugin (built with OpenCV)"};

Result<Document> vectorize_in_plugin(const Image& img, const VectorizeOptions& v) {
  auto h = load_plugin(kVision);
  if (!h) return h.error();
  auto f = plugin_symbol(*h, "dcurves_vision_vectorize", kVision);
  if (!f) return f.error();
  std::optional<Result<Document>> out;
  reinterpret_cast<DcurvesVisionVectorizeFn>(*f)(img, v, out);
  if (!out) return make_error(ErrorCode::Internal, "the vision plugin returned nothing");
  return std::move(*out);
}


thread_local std::string last_error;

dcv_status fail(const Error& e) {
  last_error = e.to_string();
  return static_cast<dcv_status>(e.code);
}
dcv_status fail(dcv_status code, const std::string& message) {
  last_error = message;
  return code;
}
dcv_status ok() {
  last_error.clear();
  return DCV_OK;
}

// Runs f, turning exceptions into DCV_ERROR_MEMORY (failed allocation, also
// OpenCV's) or DCV_ERROR_INTERNAL.
template <class F>
dcv_status guard(F&& f) noexcept {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return fail(DCV_ERROR_MEMORY, out_of_memory_message());
  } catch (const std::exception& e) {
    const char* what = e.what();
    if (std::strstr(what, "nsufficient memory") || std::strstr(what, "ailed to allocate"))
      return fail(DCV_ERROR_MEMORY, out_of_memory_message());
    return fail(DCV_ERROR_INTERNAL, std::string("internal error: ") + what);
  } catch (...) {
    return fail(DCV_ERROR_INTERNAL, "internal error");
  }
}

Result<RenderOptions> to_cpp(const dcv_render_options* o) {
  dcv_render_options d;
  dcv_render_options_init(&d);
  if (!o) o = &d;
  if (o->width < 0 || o->height < 0)
    return make_error(ErrorCode::Argument, "width and height must be >= 0");
  if (o->renderer != DCV_RENDERER_MULTIGRID && o->renderer != DCV_RENDERER_DIRECT &&
      o->renderer != DCV_RENDERER_FEM)
    return make_error(ErrorCode::Argument, "unknown renderer " + std::to_string(int(o->renderer)));
  if (!(o->tolerance > 0)) return make_error(ErrorCode::Argument, "tolerance must be > 0");
  RenderOptions r;
  r.width = o->width;
  r.height = o->height;
  if (o->use_viewport) r.viewport = Viewport{o->viewport_x, o->viewport_y, o->viewport_width, o->viewport_height};
  r.blur = o->blur != 0;
  r.solver = o->renderer == DCV_RENDERER_DIRECT ? Solver::Direct : Solver::Multigrid;
  r.tolerance = o->tolerance;
  r.threads = o->threads;
  return r;
}

Result<Image> render_any(const Document& doc, const dcv_render_options* o) {
  auto ro = to_cpp(o);
  if (!ro) return ro.error();
  if (o && o->renderer == DCV_RENDERER_FEM) {
#ifdef DCURVES_HAVE_mesh
    auto mesh = build_mesh(doc);
    if (!mesh) return mesh.error();
    return render_mesh(*mesh, *ro);
#else
    return make_error(ErrorCode::Unsupported, "this build has no finite-element renderer");
#endif
  }
  return render(doc, *ro);
}

Result<Document> parse(std::string_view text, dcv_format f) {
  if (f == DCV_FORMAT_AUTO) {
    // The 2008 files are XML whose root is not <svg>.
    const std::size_t lt = text.find("<svg");
    f = lt != std::string_view::npos ? DCV_FORMAT_SVG : DCV_FORMAT_XML;
  }
  if (f == DCV_FORMAT_SVG) return read_svg(text);
  if (f == DCV_FORMAT_XML) return read_orzan2008(text);
  return make_error(ErrorCode::Argument, "unknown format " + std::to_string(int(f)));
}

}  // namespace

extern "C" {

// The header's version must be the project's (CMakeLists.txt project()).
static_assert(DCV_VERSION_NUMBER == (DCURVES_VERSION_NUMBER_BUILD),
              "include/dcurves/dcurves.h DCV_VERSION_* differ from the project version");

const char* dcv_version(void) { return DCURVES_VERSION; }
int dcv_version_number(void) { return DCV_VERSION_NUMBER; }
const char* dcv_last_error(void) { return last_error.c_str(); }

const char* dcv_status_name(dcv_status s) {
  if (s < DCV_OK || s > DCV_ERROR_MEMORY) return "unknown";
  return error_code_name(static_cast<ErrorCode>(s));
}

dcv_status dcv_document_load_file(const char* path, dcv_document** out) {
  return guard([&] {
    if (out) *out = nullptr;
    if (!path || !out) return fail(DCV_ERROR_ARGUMENT, "dcv_document_load_file: NULL argument");
    auto doc = load_document(path);
    if (!doc) return fail(doc.error());
    *out = new dcv_document{std::move(*doc)};
    return ok();
  });
}

dcv_status dcv_document_load_memory(const void* data, size_t size, dcv_format format,
                                    dcv_document** out) {
  return guard([&] {
    if (out) *out = nullptr;
    if (!out || (!data && size)) return fail(DCV_ERROR_ARGUMENT, "dcv_document_load_memory: NULL argument");
    if (size > Limits{}.max_file_bytes) return fail(DCV_ERROR_LIMIT, "the document is larger than 256 MiB");
    auto doc = parse(std::string_view(static_cast<const char*>(data), size), format);
    if (!doc) return fail(doc.error());
    *out = new dcv_document{std::move(*doc)};
    return ok();
  });
}

dcv_status dcv_document_save_file(const dcv_document* doc, const char* path) {
  return guard([&] {
    if (!doc || !path) return fail(DCV_ERROR_ARGUMENT, "dcv_document_save_file: NULL argument");
    if (Status s = save_document(doc->doc, path); !s) return fail(s.error());
    return ok();
  });
}

dcv_status dcv_document_save_memory(const dcv_document* doc, dcv_format format, char** data, size_t* size) {
  return guard([&] {
    if (data) *data = nullptr;
    if (size) *size = 0;
    if (!doc || !data || !size) return fail(DCV_ERROR_ARGUMENT, "dcv_document_save_memory: NULL argument");
    std::string text;
    if (format == DCV_FORMAT_SVG || format == DCV_FORMAT_AUTO) text = write_svg(doc->doc);
    else if (format == DCV_FORMAT_XML) text = write_orzan2008(doc->doc);
    else return fail(DCV_ERROR_ARGUMENT, "unknown format " + std::to_string(int(format)));
    char* buf = static_cast<char*>(std::malloc(text.size() + 1));
    if (!buf) return fail(DCV_ERROR_INTERNAL, "out of memory");
    std::memcpy(buf, text.data(), text.size());
    buf[text.size()] = '\0';
    *data = buf;
    *size = text.size();
    return ok();
  });
}

void dcv_document_destroy(dcv_document* doc) { delete doc; }
void dcv_free(void* p) { std::free(p); }

dcv_status dcv_document_canvas(const dcv_document* doc, double* width, double* height) {
  if (!doc || !width || !height) return fail(DCV_ERROR_ARGUMENT, "dcv_document_canvas: NULL argument");
  *width = doc->doc.canvas.width;
  *height = doc->doc.canvas.height;
  return ok();
}

size_t dcv_document_curve_count(const dcv_document* doc) { return doc ? doc->doc.curves.size() : 0; }

dcv_status dcv_document_curve(const dcv_document* doc, size_t index, dcv_curve_info* info) {
  if (!doc || !info) return fail(DCV_ERROR_ARGUMENT, "dcv_document_curve: NULL argument");
  if (index >= doc->doc.curves.size())
    return fail(DCV_ERROR_ARGUMENT, "curve index " + std::to_string(index) + " out of range (" +
                                        std::to_string(doc->doc.curves.size()) + " curves)");
  const Curve& c = doc->doc.curves[index];
  info->id = c.id.c_str();
  info->segments = c.segment_count();
  info->closed = c.closed ? 1 : 0;
  info->left_stops = c.left.size();
  info->right_stops = c.right.size();
  info->blur_stops = c.blur.size();
  info->lifetime = c.lifetime ? *c.lifetime : -1.0;
  return ok();
}

dcv_status dcv_document_curve_points(const dcv_document* doc, size_t index, double* xy, size_t capacity,
                                     size_t* count) {
  if (!doc || !count) return fail(DCV_ERROR_ARGUMENT, "dcv_document_curve_points: NULL argument");
  if (index >= doc->doc.curves.size()) return fail(DCV_ERROR_ARGUMENT, "curve index out of range");
  const Curve& c = doc->doc.curves[index];
  *count = c.points.size();
  if (!xy || capacity < 2 * c.points.size())
    return fail(DCV_ERROR_ARGUMENT, "the buffer holds " + std::to_string(capacity) + " doubles; " +
                                        std::to_string(2 * c.points.size()) + " are needed");
  for (std::size_t k = 0; k < c.points.size(); ++k) xy[2 * k] = c.points[k].x, xy[2 * k + 1] = c.points[k].y;
  return ok();
}

void dcv_render_options_init(dcv_render_options* o) {
  if (!o) return;
  *o = dcv_render_options{};
  o->blur = 1;
  o->renderer = DCV_RENDERER_MULTIGRID;
  o->tolerance = RenderOptions{}.tolerance;
}

dcv_status dcv_render_size(const dcv_document* doc, const dcv_render_options* options, int* width, int* height) {
  return guard([&] {
    if (!doc || !width || !height) return fail(DCV_ERROR_ARGUMENT, "dcv_render_size: NULL argument");
    auto ro = to_cpp(options);
    if (!ro) return fail(ro.error());
    auto sz = output_size(doc->doc, *ro);
    if (!sz) return fail(sz.error());
    *width = sz->width;
    *height = sz->height;
    return ok();
  });
}

dcv_status dcv_render_rgba8(const dcv_document* doc, const dcv_render_options* options, uint8_t* pixels,
                            size_t stride) {
  return guard([&] {
    if (!doc || !pixels) return fail(DCV_ERROR_ARGUMENT, "dcv_render_rgba8: NULL argument");
    auto img = render_any(doc->doc, options);
    if (!img) return fail(img.error());
    if (stride < std::size_t(img->width) * 4)
      return fail(DCV_ERROR_ARGUMENT, "stride " + std::to_string(stride) + " is less than 4·width = " +
                                          std::to_string(4 * img->width));
    for (int i = 0; i < img->height; ++i) {
      uint8_t* row = pixels + std::size_t(i) * stride;
      for (int j = 0; j < img->width; ++j) {
        const float* p = img->pixel(i, j);
        for (int c = 0; c < 3; ++c)
          row[4 * j + c] = static_cast<uint8_t>(std::lround(std::clamp(p[c], 0.f, 1.f) * 255.f));
        row[4 * j + 3] = 255;
      }
    }
    return ok();
  });
}

dcv_status dcv_render_rgb_float(const dcv_document* doc, const dcv_render_options* options, float* pixels,
                                size_t stride) {
  return guard([&] {
    if (!doc || !pixels) return fail(DCV_ERROR_ARGUMENT, "dcv_render_rgb_float: NULL argument");
    auto img = render_any(doc->doc, options);
    if (!img) return fail(img.error());
    if (stride < std::size_t(img->width) * 12 || stride % 4)
      return fail(DCV_ERROR_ARGUMENT, "stride must be >= 12·width and a multiple of 4");
    for (int i = 0; i < img->height; ++i)
      std::memcpy(reinterpret_cast<char*>(pixels) + std::size_t(i) * stride, img->pixel(i, 0),
                  std::size_t(img->width) * 12);
    return ok();
  });
}

void dcv_vectorize_options_init(dcv_vectorize_options* o) {
  if (!o) return;
  const VectorizeOptions d;
  o->scales = d.structure.scales;
  o->min_lifetime = d.min_lifetime;
  o->despeckle = d.despeckle;
  o->blur = d.blur ? 1 : 0;
  o->threads = 0;
  o->color_fit = d.color_fit.iterations;
}

dcv_status dcv_vectorize_rgba8(const uint8_t* pixels, int width, int height, size_t stride,
                               const dcv_vectorize_options* options, dcv_document** out) {
  return guard([&] {
    if (out) *out = nullptr;
    if (!pixels || !out) return fail(DCV_ERROR_ARGUMENT, "dcv_vectorize_rgba8: NULL argument");
    if (width <= 0 || height <= 0) return fail(DCV_ERROR_ARGUMENT, "width and height must be > 0");
    const ImageReadOptions lim;
    if (width > lim.max_side || height > lim.max_side || (long long)width * height > lim.max_pixels)
      return fail(DCV_ERROR_LIMIT, "the image is beyond the limit (" + std::to_string(lim.max_side) +
                                       " px a side, " + std::to_string(lim.max_pixels) + " px in all)");
    if (stride < std::size_t(width) * 4) return fail(DCV_ERROR_ARGUMENT, "stride is less than 4·width");
    dcv_vectorize_options d;
    dcv_vectorize_options_init(&d);
    if (!options) options = &d;
    VectorizeOptions v;
    v.structure.scales = options->scales;
    v.structure.threads = options->threads;
    v.min_lifetime = options->min_lifetime;
    v.despeckle = options->despeckle;
    v.blur = options->blur != 0;
    v.color_fit.iterations = options->color_fit;
    v.color_fit.threads = options->threads;
    Image img;
    img.width = width;
    img.height = height;
    img.rgb.resize(std::size_t(width) * height * 3);
    for (int i = 0; i < height; ++i) {
      const uint8_t* row = pixels + std::size_t(i) * stride;
      for (int j = 0; j < width; ++j) {
        const float a = row[4 * j + 3] / 255.f;
        for (int c = 0; c < 3; ++c) img.pixel(i, j)[c] = row[4 * j + c] / 255.f * a + (1 - a);
      }
    }
    // The vectorizer (OpenCV) runs in the vision plugin, loaded on first use,
    // so a program that only renders never loads OpenCV.
    auto doc = vectorize_in_plugin(img, v);
    if (!doc) return fail(doc.error());
    *out = new dcv_document{std::move(*doc)};
    return ok();
  });
}

}  // extern "C"
