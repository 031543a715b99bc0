// SPDX-License-Identifier: GPL-3.0-or-later
// The C API (include/dcurves/dcurves.h) over the C++ modules. Every entry
// point catches everything: no exception crosses into C; the message and
// location of the last failure are kept per thread. The sized structs of
// ABI 1 come through the *_v1 symbols; the 0.1.0 names keep their unsized
// structs (tests/abi/dcurves_0_1_0.h) and convert them (spec/capi.md).
#include <dcurves/core/plugin.h>
#include <dcurves/dcurves.h>

// Here the plain names are the 0.1.0 entry points (defined at the end); the
// header maps them to the *_v1 symbols for its callers.
#undef dcv_document_curve
#undef dcv_render_options_init
#undef dcv_render_size
#undef dcv_render_rgba8
#undef dcv_render_rgb_float
#undef dcv_vectorize_options_init
#undef dcv_vectorize_rgba8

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
#include <cstddef>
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

// The 0.1.0 structs, without a size: their layout is fixed for good.
struct dcv_render_options_0_1 {
  int width, height;
  int use_viewport;
  double viewport_x, viewport_y, viewport_width, viewport_height;
  int blur;
  dcv_renderer renderer;
  double tolerance;
  int threads;
};
struct dcv_vectorize_options_0_1 {
  int scales;
  double min_lifetime;
  int despeckle;
  int blur;
  int threads;
  int color_fit;
};
struct dcv_curve_info_0_1 {
  const char* id;
  size_t segments;
  int closed;
  size_t left_stops, right_stops, blur_stops;
  double lifetime;
};

#if defined(__x86_64__) || defined(__aarch64__)
// The LP64 layouts of 0.1.0, as its header compiled.
static_assert(sizeof(dcv_render_options_0_1) == 72 && offsetof(dcv_render_options_0_1, blur) == 48 &&
              offsetof(dcv_render_options_0_1, tolerance) == 56 &&
              offsetof(dcv_render_options_0_1, threads) == 64);
static_assert(sizeof(dcv_vectorize_options_0_1) == 32 &&
              offsetof(dcv_vectorize_options_0_1, color_fit) == 28);
static_assert(sizeof(dcv_curve_info_0_1) == 56 && offsetof(dcv_curve_info_0_1, lifetime) == 48);
#endif

// A field appended to a sized struct must grow its sizeof: no struct ends in
// padding that a new field could take without changing the size.
static_assert(sizeof(dcv_render_options) == offsetof(dcv_render_options, tolerance) + sizeof(double));
static_assert(sizeof(dcv_vectorize_options) == offsetof(dcv_vectorize_options, color_fit) + sizeof(int));
static_assert(sizeof(dcv_curve_info) == offsetof(dcv_curve_info, lifetime) + sizeof(double));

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


// The last failure on this thread: its message and, apart, its location
// (file empty, line and column 0 where unknown). fallback replaces the
// message when keeping it failed for want of memory.
struct LastError {
  std::string message, file;
  int line = 0, column = 0;
  const char* fallback = nullptr;
};
thread_local LastError last_error;

void set_error(const std::string& message, const std::string& file, int line, int column) noexcept {
  LastError& l = last_error;
  try {
    l.message = message;
    l.file = file;
    l.fallback = nullptr;
  } catch (...) {
    l.message.clear();
    l.file.clear();
    l.fallback = "not enough memory";
  }
  l.line = line;
  l.column = column;
}

dcv_status fail(const Error& e) noexcept {
  try {
    set_error(e.to_string(), e.file, e.line, e.column);
  } catch (...) {
    set_error({}, {}, 0, 0);
    last_error.fallback = "not enough memory";
  }
  return static_cast<dcv_status>(e.code);
}
dcv_status fail(dcv_status code, const std::string& message) noexcept {
  set_error(message, {}, 0, 0);
  return code;
}
dcv_status ok() noexcept {
  set_error({}, {}, 0, 0);
  return DCV_OK;
}

// Runs f, turning exceptions into DCV_ERROR_MEMORY (failed allocation, also
// OpenCV's) or DCV_ERROR_INTERNAL.
template <class F>
dcv_status guard(F&& f) noexcept {
  try {
    try {
      return f();
    } catch (const std::bad_alloc&) {
      return fail(DCV_ERROR_MEMORY, out_of_memory_message());
    } catch (const std::exception& e) {
      const char* what = e.what();
      if (std::strstr(what, "nsufficient memory") || std::strstr(what, "ailed to allocate"))
        return fail(DCV_ERROR_MEMORY, out_of_memory_message());
      return fail(DCV_ERROR_INTERNAL, std::string("internal error: ") + what);
    }
  } catch (...) {  // also a message that could not be built
    set_error({}, {}, 0, 0);
    last_error.fallback = "internal error";
    return DCV_ERROR_INTERNAL;
  }
}

// ---- Sized structs (ABI 1) ------------------------------------------------

// Bytes of the first sized version of each struct: a smaller size is refused.
constexpr std::size_t kRenderOptionsV1 = offsetof(dcv_render_options, tolerance) + sizeof(double);
constexpr std::size_t kVectorizeOptionsV1 = offsetof(dcv_vectorize_options, color_fit) + sizeof(int);
constexpr std::size_t kCurveInfoV1 = offsetof(dcv_curve_info, lifetime) + sizeof(double);

Status check_size(std::size_t size, std::size_t first, const char* name) {
  if (size < first)
    return make_error(ErrorCode::Argument, std::string(name) + ": struct_size " + std::to_string(size) +
                                               " is less than " + std::to_string(first) +
                                               ", the first version's (not initialized?)");
  if (size > DCV_STRUCT_SIZE_MAX)
    return make_error(ErrorCode::Argument, std::string(name) + ": struct_size " + std::to_string(size) +
                                               " is more than DCV_STRUCT_SIZE_MAX (" +
                                               std::to_string(DCV_STRUCT_SIZE_MAX) + ")");
  return Ok{};
}

// An options struct from a caller: the fields within its struct_size over
// defaults; a non-zero byte beyond the fields this library knows is an
// option it cannot honour. Reads no byte beyond the caller's struct_size.
template <class T>
Result<T> read_sized(const T* in, T defaults, std::size_t first, const char* name) {
  if (!in) return defaults;
  std::size_t size;
  std::memcpy(&size, in, sizeof size);  // struct_size, the first member
  if (Status s = check_size(size, first, name); !s) return s.error();
  std::memcpy(&defaults, in, std::min(size, sizeof(T)));
  defaults.struct_size = sizeof(T);
  const unsigned char* bytes = reinterpret_cast<const unsigned char*>(in);
  for (std::size_t k = sizeof(T); k < size; ++k)
    if (bytes[k])
      return make_error(ErrorCode::Unsupported,
                        std::string(name) + ": byte " + std::to_string(k) + " is set, a field this library (" +
                            DCURVES_VERSION + ", " + std::to_string(sizeof(T)) + " bytes) does not know");
  return defaults;
}

// A struct for a caller of size bytes: value's first size bytes, zeros
// beyond this library's fields; struct_size the bytes filled from value.
template <class T>
Status write_sized(T* out, T value, std::size_t size, std::size_t first, const char* name) {
  if (Status s = check_size(size, first, name); !s) return s;
  value.struct_size = std::min(size, sizeof(T));
  std::memcpy(out, &value, std::min(size, sizeof(T)));
  if (size > sizeof(T)) std::memset(reinterpret_cast<unsigned char*>(out) + sizeof(T), 0, size - sizeof(T));
  return Ok{};
}

dcv_render_options render_defaults() {
  dcv_render_options d{};
  d.struct_size = sizeof d;
  d.blur = 1;
  d.renderer = DCV_RENDERER_MULTIGRID;
  d.tolerance = RenderOptions{}.tolerance;
  return d;
}

dcv_vectorize_options vectorize_defaults() {
  const VectorizeOptions v;
  dcv_vectorize_options d{};
  d.struct_size = sizeof d;
  d.scales = v.structure.scales;
  d.min_lifetime = v.min_lifetime;
  d.despeckle = v.despeckle;
  d.blur = v.blur ? 1 : 0;
  d.threads = 0;
  d.color_fit = v.color_fit.iterations;
  return d;
}

Result<dcv_render_options> read_render(const dcv_render_options* o) {
  return read_sized(o, render_defaults(), kRenderOptionsV1, "dcv_render_options");
}

// Validated C options to C++ ones.
Result<RenderOptions> to_cpp(const dcv_render_options& o) {
  if (o.width < 0 || o.height < 0)
    return make_error(ErrorCode::Argument, "width and height must be >= 0");
  if (o.renderer != DCV_RENDERER_MULTIGRID && o.renderer != DCV_RENDERER_DIRECT &&
      o.renderer != DCV_RENDERER_FEM)
    return make_error(ErrorCode::Argument, "unknown renderer " + std::to_string(int(o.renderer)));
  if (!(o.tolerance > 0)) return make_error(ErrorCode::Argument, "tolerance must be > 0");
  RenderOptions r;
  r.width = o.width;
  r.height = o.height;
  if (o.use_viewport) r.viewport = Viewport{o.viewport_x, o.viewport_y, o.viewport_width, o.viewport_height};
  r.blur = o.blur != 0;
  r.solver = o.renderer == DCV_RENDERER_DIRECT ? Solver::Direct : Solver::Multigrid;
  r.tolerance = o.tolerance;
  r.threads = o.threads;
  return r;
}

Result<Image> render_any(const Document& doc, const dcv_render_options* options) {
  auto o = read_render(options);
  if (!o) return o.error();
  auto ro = to_cpp(*o);
  if (!ro) return ro.error();
  if (o->renderer == DCV_RENDERER_FEM) {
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

// The 0.1.0 structs as sized ones.
dcv_render_options from_0_1(const dcv_render_options_0_1& o) {
  dcv_render_options n = render_defaults();
  n.width = o.width;
  n.height = o.height;
  n.use_viewport = o.use_viewport;
  n.viewport_x = o.viewport_x;
  n.viewport_y = o.viewport_y;
  n.viewport_width = o.viewport_width;
  n.viewport_height = o.viewport_height;
  n.blur = o.blur;
  n.renderer = o.renderer;
  n.tolerance = o.tolerance;
  n.threads = o.threads;
  return n;
}

dcv_vectorize_options from_0_1(const dcv_vectorize_options_0_1& o) {
  dcv_vectorize_options n = vectorize_defaults();
  n.scales = o.scales;
  n.min_lifetime = o.min_lifetime;
  n.despeckle = o.despeckle;
  n.blur = o.blur;
  n.threads = o.threads;
  n.color_fit = o.color_fit;
  return n;
}

}  // namespace

extern "C" {

// The 0.1.0 entry points: in no header of this version (their 0.1.0
// declarations are in tests/abi/dcurves_0_1_0.h), exported for the programs
// built against it.
DCURVES_API dcv_status dcv_document_curve(const dcv_document* doc, size_t index, dcv_curve_info_0_1* info);
DCURVES_API void dcv_render_options_init(dcv_render_options_0_1* options);
DCURVES_API dcv_status dcv_render_size(const dcv_document* doc, const dcv_render_options_0_1* options,
                                       int* width, int* height);
DCURVES_API dcv_status dcv_render_rgba8(const dcv_document* doc, const dcv_render_options_0_1* options,
                                        uint8_t* pixels, size_t stride);
DCURVES_API dcv_status dcv_render_rgb_float(const dcv_document* doc, const dcv_render_options_0_1* options,
                                            float* pixels, size_t stride);
DCURVES_API void dcv_vectorize_options_init(dcv_vectorize_options_0_1* options);
DCURVES_API dcv_status dcv_vectorize_rgba8(const uint8_t* pixels, int width, int height, size_t stride,
                                           const dcv_vectorize_options_0_1* options, dcv_document** out);

// The header's version must be the project's (CMakeLists.txt project()).
static_assert(DCV_VERSION_NUMBER == (DCURVES_VERSION_NUMBER_BUILD),
              "include/dcurves/dcurves.h DCV_VERSION_* differ from the project version");

const char* dcv_version(void) { return DCURVES_VERSION; }
int dcv_version_number(void) { return DCV_VERSION_NUMBER; }
const char* dcv_last_error(void) {
  return last_error.fallback ? last_error.fallback : last_error.message.c_str();
}

void dcv_last_error_location(const char** file, int* line, int* column) {
  if (file) *file = last_error.file.empty() ? nullptr : last_error.file.c_str();
  if (line) *line = last_error.line;
  if (column) *column = last_error.column;
}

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
  return guard([&] {
    if (!doc || !width || !height) return fail(DCV_ERROR_ARGUMENT, "dcv_document_canvas: NULL argument");
    *width = doc->doc.canvas.width;
    *height = doc->doc.canvas.height;
    return ok();
  });
}

size_t dcv_document_curve_count(const dcv_document* doc) { return doc ? doc->doc.curves.size() : 0; }

dcv_status dcv_document_curve_v1(const dcv_document* doc, size_t index, dcv_curve_info* info, size_t size) {
  return guard([&] {
    if (!doc || !info) return fail(DCV_ERROR_ARGUMENT, "dcv_document_curve: NULL argument");
    if (index >= doc->doc.curves.size())
      return fail(DCV_ERROR_ARGUMENT, "curve index " + std::to_string(index) + " out of range (" +
                                          std::to_string(doc->doc.curves.size()) + " curves)");
    const Curve& c = doc->doc.curves[index];
    dcv_curve_info v{};
    v.id = c.id.c_str();
    v.segments = c.segment_count();
    v.closed = c.closed ? 1 : 0;
    v.left_stops = c.left.size();
    v.right_stops = c.right.size();
    v.blur_stops = c.blur.size();
    v.lifetime = c.lifetime ? *c.lifetime : -1.0;
    if (Status s = write_sized(info, v, size, kCurveInfoV1, "dcv_curve_info"); !s) return fail(s.error());
    return ok();
  });
}

dcv_status dcv_document_curve_points(const dcv_document* doc, size_t index, double* xy, size_t capacity,
                                     size_t* count) {
  return guard([&] {
    if (!doc || !count) return fail(DCV_ERROR_ARGUMENT, "dcv_document_curve_points: NULL argument");
    if (index >= doc->doc.curves.size()) return fail(DCV_ERROR_ARGUMENT, "curve index out of range");
    const Curve& c = doc->doc.curves[index];
    *count = c.points.size();
    if (!xy || capacity < 2 * c.points.size())
      return fail(DCV_ERROR_ARGUMENT, "the buffer holds " + std::to_string(capacity) + " doubles; " +
                                          std::to_string(2 * c.points.size()) + " are needed");
    for (std::size_t k = 0; k < c.points.size(); ++k) xy[2 * k] = c.points[k].x, xy[2 * k + 1] = c.points[k].y;
    return ok();
  });
}

dcv_status dcv_render_options_init_v1(dcv_render_options* o, size_t size) {
  return guard([&] {
    if (!o) return fail(DCV_ERROR_ARGUMENT, "dcv_render_options_init: NULL argument");
    if (Status s = write_sized(o, render_defaults(), size, kRenderOptionsV1, "dcv_render_options"); !s)
      return fail(s.error());
    o->struct_size = size;
    return ok();
  });
}

dcv_status dcv_render_size_v1(const dcv_document* doc, const dcv_render_options* options, int* width,
                              int* height) {
  return guard([&] {
    if (!doc || !width || !height) return fail(DCV_ERROR_ARGUMENT, "dcv_render_size: NULL argument");
    auto o = read_render(options);
    if (!o) return fail(o.error());
    auto ro = to_cpp(*o);
    if (!ro) return fail(ro.error());
    auto sz = output_size(doc->doc, *ro);
    if (!sz) return fail(sz.error());
    *width = sz->width;
    *height = sz->height;
    return ok();
  });
}

dcv_status dcv_render_rgba8_v1(const dcv_document* doc, const dcv_render_options* options, uint8_t* pixels,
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

dcv_status dcv_render_rgb_float_v1(const dcv_document* doc, const dcv_render_options* options, float* pixels,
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

dcv_status dcv_vectorize_options_init_v1(dcv_vectorize_options* o, size_t size) {
  return guard([&] {
    if (!o) return fail(DCV_ERROR_ARGUMENT, "dcv_vectorize_options_init: NULL argument");
    if (Status s = write_sized(o, vectorize_defaults(), size, kVectorizeOptionsV1, "dcv_vectorize_options");
        !s)
      return fail(s.error());
    o->struct_size = size;
    return ok();
  });
}

dcv_status dcv_vectorize_rgba8_v1(const uint8_t* pixels, int width, int height, size_t stride,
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
    auto o = read_sized(options, vectorize_defaults(), kVectorizeOptionsV1, "dcv_vectorize_options");
    if (!o) return fail(o.error());
    VectorizeOptions v;
    v.structure.scales = o->scales;
    v.structure.threads = o->threads;
    v.min_lifetime = o->min_lifetime;
    v.despeckle = o->despeckle;
    v.blur = o->blur != 0;
    v.color_fit.iterations = o->color_fit;
    v.color_fit.threads = o->threads;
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

// ---- 0.1.0 entry points: the unsized structs, converted --------------------

dcv_status dcv_document_curve(const dcv_document* doc, size_t index, dcv_curve_info_0_1* info) {
  if (!info) return dcv_document_curve_v1(doc, index, nullptr, sizeof(dcv_curve_info));
  dcv_curve_info n{};
  const dcv_status s = dcv_document_curve_v1(doc, index, &n, sizeof n);
  if (s != DCV_OK) return s;
  info->id = n.id;
  info->segments = n.segments;
  info->closed = n.closed;
  info->left_stops = n.left_stops;
  info->right_stops = n.right_stops;
  info->blur_stops = n.blur_stops;
  info->lifetime = n.lifetime;
  return s;
}

void dcv_render_options_init(dcv_render_options_0_1* o) {
  if (!o) return;
  *o = dcv_render_options_0_1{};
  guard([&] {
    const dcv_render_options d = render_defaults();
    o->blur = d.blur;
    o->renderer = d.renderer;
    o->tolerance = d.tolerance;
    return DCV_OK;
  });
}

dcv_status dcv_render_size(const dcv_document* doc, const dcv_render_options_0_1* options, int* width,
                           int* height) {
  return guard([&] {
    const dcv_render_options n = options ? from_0_1(*options) : render_defaults();
    return dcv_render_size_v1(doc, &n, width, height);
  });
}

dcv_status dcv_render_rgba8(const dcv_document* doc, const dcv_render_options_0_1* options, uint8_t* pixels,
                            size_t stride) {
  return guard([&] {
    const dcv_render_options n = options ? from_0_1(*options) : render_defaults();
    return dcv_render_rgba8_v1(doc, &n, pixels, stride);
  });
}

dcv_status dcv_render_rgb_float(const dcv_document* doc, const dcv_render_options_0_1* options, float* pixels,
                                size_t stride) {
  return guard([&] {
    const dcv_render_options n = options ? from_0_1(*options) : render_defaults();
    return dcv_render_rgb_float_v1(doc, &n, pixels, stride);
  });
}

void dcv_vectorize_options_init(dcv_vectorize_options_0_1* o) {
  if (!o) return;
  *o = dcv_vectorize_options_0_1{};
  guard([&] {
    const dcv_vectorize_options d = vectorize_defaults();
    o->scales = d.scales;
    o->min_lifetime = d.min_lifetime;
    o->despeckle = d.despeckle;
    o->blur = d.blur;
    o->threads = d.threads;
    o->color_fit = d.color_fit;
    return DCV_OK;
  });
}

dcv_status dcv_vectorize_rgba8(const uint8_t* pixels, int width, int height, size_t stride,
                               const dcv_vectorize_options_0_1* options, dcv_document** out) {
  return guard([&] {
    const dcv_vectorize_options n = options ? from_0_1(*options) : vectorize_defaults();
    return dcv_vectorize_rgba8_v1(pixels, width, height, stride, &n, out);
  });
}

}  // extern "C"
