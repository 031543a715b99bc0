// SPDX-License-Identifier: GPL-3.0-or-later
// dcurves._dcurves: the Python module over the C++ API (pybind11). The pure
// Python package python/dcurves/ re-exports it and holds the exception
// classes (_errors.py); docs/PYTHON.md is the user's guide.
//
// Contracts kept here:
//  - errors are values in C++; a failed Result becomes, at this boundary
//    only, the dcurves.Error subclass of its ErrorCode (_errors._from_parts);
//  - images cross without copies where a buffer can be shared: a render is
//    returned as an ndarray over the Image's own buffer (a capsule owns it),
//    and such an array is written by write_image() without conversion;
//    other input arrays are read once, through their strides;
//  - the GIL is released while rendering, vectorizing and converting pixels;
//    the C++ calls then touch no Python object (they get a snapshot of the
//    document: edits made meanwhile copy it first, copy-on-write).
#include <dcurves/core/result.h>
#include <dcurves/format/animation.h>
#include <dcurves/format/document.h>
#include <dcurves/format/io.h>
#include <dcurves/format/memory.h>
#include <dcurves/format/orzan2008.h>
#include <dcurves/format/svg.h>
#include <dcurves/image/image_io.h>
#include <dcurves/raster/render.h>
#include <dcurves/vectorize/vectorize.h>
#ifdef DCURVES_HAVE_mesh
#include <dcurves/mesh/mesh.h>
#include <dcurves/mesh/outputs.h>
#endif

#include "codecs.h"  // private header of the image module: store_rgb(), read_image()'s pixel rule

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace dcurves;

namespace {

// ---------------------------------------------------------------- errors

// A library error on its way to Python (the translator below raises it).
struct LibraryError {
  Error error;
};

[[noreturn]] void raise(Error e) { throw LibraryError{std::move(e)}; }
[[noreturn]] void raise(ErrorCode code, std::string message) { raise(make_error(code, std::move(message))); }

template <class T>
T unwrap(Result<T>&& r) {
  if (!r) raise(r.error());
  return std::move(r).value();
}
void check(const Status& s) {
  if (!s) raise(s.error());
}

// Runs f (a C++ call made without the GIL), turning the exceptions that the
// library may still throw into Memory or Internal errors, as the CLI and the
// C API do (OpenCV reports a failed allocation as a cv::Exception).
template <class F>
auto guarded(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const LibraryError&) {
    throw;
  } catch (const std::bad_alloc&) {
    raise(ErrorCode::Memory, out_of_memory_message());
  } catch (const std::exception& e) {
    const char* what = e.what();
    if (std::strstr(what, "nsufficient memory") || std::strstr(what, "ailed to allocate"))
      raise(ErrorCode::Memory, out_of_memory_message());
    raise(ErrorCode::Internal, std::string("internal error: ") + what);
  }
}

// ---------------------------------------------------------------- images

constexpr const char* kImageCapsule = "dcurves.Image";

// The image as a float32 (H, W, 3) ndarray over its own buffer: the Image
// moves into a capsule that the array keeps alive.
py::array image_to_array(Image&& img) {
  auto* owner = new Image(std::move(img));
  py::capsule cap(owner, kImageCapsule, [](PyObject* o) {
    delete static_cast<Image*>(PyCapsule_GetPointer(o, kImageCapsule));
  });
  const py::ssize_t h = owner->height, w = owner->width, f = sizeof(float);
  return py::array(py::dtype::of<float>(), {h, w, py::ssize_t(3)}, {w * 3 * f, 3 * f, f}, owner->rgb.data(), cap);
}

// The Image under an array made by image_to_array() when the array is all of
// it, unchanged in layout (no copy needed); nullptr otherwise.
const Image* shared_image(const py::array& a) {
  py::handle base = a.base();
  if (!base || !PyCapsule_CheckExact(base.ptr()) || !PyCapsule_IsValid(base.ptr(), kImageCapsule)) return nullptr;
  const auto* img = static_cast<const Image*>(PyCapsule_GetPointer(base.ptr(), kImageCapsule));
  if (a.data() != img->rgb.data() || !a.dtype().is(py::dtype::of<float>()) || a.ndim() != 3 ||
      a.shape(0) != img->height || a.shape(1) != img->width || a.shape(2) != 3 ||
      !(a.flags() & py::array::c_style))
    return nullptr;
  return img;
}

// The pixels of an array of T, read through its strides, divided by
// `unit` (255 for uint8: the value read_image() gives for the same level).
template <class T>
void convert_pixels(const char* data, const py::ssize_t* strides, int h, int w, int n, float unit,
                    const float* background, Image& out) {
  for (int i = 0; i < h; ++i) {
    const char* row = data + i * strides[0];
    for (int j = 0; j < w; ++j) {
      const char* px = row + j * strides[1];
      float s[4];
      for (int c = 0; c < n; ++c) {
        T v;
        std::memcpy(&v, px + c * strides[2], sizeof v);  // strides need not be aligned
        s[c] = static_cast<float>(v) / unit;
      }
      // read_image()'s rule: grey replicated, alpha over the background,
      // clamped to [0,1], non-finite values 0.
      image_detail::store_rgb(s, n, out.pixel(i, j), background);
    }
  }
}

// An (H, W), (H, W, 1..4) array of uint8 (/255), uint16 (/65535), float32 or
// float64 (as they are), any strides, to an Image. Without the GIL (the
// caller keeps `a` alive).
Image array_to_image(const py::array& a, const float background[3], const char* what) {
  if (a.ndim() != 2 && a.ndim() != 3)
    raise(ErrorCode::Argument, std::string(what) + ": expected an (H, W, 3) or (H, W, 4) array, got " +
                                   std::to_string(a.ndim()) + " dimensions");
  const py::ssize_t h = a.shape(0), w = a.shape(1), n = a.ndim() == 3 ? a.shape(2) : 1;
  if (n < 1 || n > 4)
    raise(ErrorCode::Argument, std::string(what) + ": expected 1 to 4 channels (grey, grey+alpha, RGB, RGBA), got " +
                                   std::to_string(n));
  if (h <= 0 || w <= 0) raise(ErrorCode::Argument, std::string(what) + ": the image is empty");
  const ImageReadOptions lim;
  if (w > lim.max_side || h > lim.max_side || (long long)w * h > lim.max_pixels)
    raise(ErrorCode::Limit, std::string(what) + ": the image is beyond the limit (" + std::to_string(lim.max_side) +
                                " px a side, " + std::to_string(lim.max_pixels) + " px in all)");
  const char kind = a.dtype().kind();
  const py::ssize_t size = a.itemsize();
  using Convert = void (*)(const char*, const py::ssize_t*, int, int, int, float, const float*, Image&);
  Convert convert = nullptr;
  float unit = 1;
  if (kind == 'u' && size == 1) convert = convert_pixels<std::uint8_t>, unit = 255.0f;
  else if (kind == 'u' && size == 2) convert = convert_pixels<std::uint16_t>, unit = 65535.0f;
  else if (kind == 'f' && size == 4) convert = convert_pixels<float>;
  else if (kind == 'f' && size == 8) convert = convert_pixels<double>;
  else
    raise(ErrorCode::Argument, std::string(what) + ": expected uint8, uint16, float32 or float64 pixels, got " +
                                   std::string(py::str(a.dtype())));
  const py::ssize_t strides[3] = {a.strides(0), a.strides(1), a.ndim() == 3 ? a.strides(2) : 0};
  const char* data = static_cast<const char*>(a.data());
  Image img;
  img.width = int(w);
  img.height = int(h);
  {
    py::gil_scoped_release unlocked;
    guarded([&] {
      img.rgb.resize(std::size_t(w) * h * 3);
      convert(data, strides, int(h), int(w), int(n), unit, background, img);
    });
  }
  return img;
}

}  // namespace

namespace {

// ---------------------------------------------------------------- documents

// A Python Document: the C++ Document behind a shared pointer. Readers
// under the GIL use it in place; a render or save takes a snapshot (another
// reference) and releases the GIL; an edit first copies a document that a
// snapshot still holds (copy-on-write), so a C++ call never sees it change.
// References are taken and edits are made only with the GIL held.
struct DocHolder {
  std::shared_ptr<Document> doc = std::make_shared<Document>();
  // Bumped when curves are inserted or removed: Curve views (index based)
  // made before then are stale.
  std::uint64_t generation = 0;
  bool validated = false;  // validate() passed since the last edit
  bool detached = false;   // the one-curve holder of a Curve made in Python

  const Document& view() const { return *doc; }
  Document& edit() {
    if (doc.use_count() > 1) doc = std::make_shared<Document>(*doc);
    validated = false;
    return *doc;
  }
  // The document for a C++ call without the GIL; validated (edits may have
  // broken an invariant) once per edit.
  std::shared_ptr<const Document> snapshot() {
    if (!validated) {
      check(validate(*doc));
      validated = true;
    }
    return doc;
  }
};
using Holder = std::shared_ptr<DocHolder>;

Holder make_holder(Document&& d, bool valid) {
  auto h = std::make_shared<DocHolder>();
  *h->doc = std::move(d);
  h->validated = valid;
  return h;
}

// A view of curve `index` of a document (or of a detached curve).
struct CurveRef {
  Holder h;
  std::size_t index = 0;
  std::uint64_t generation = 0;

  void check_fresh() const {
    if (generation != h->generation || index >= h->view().curves.size())
      throw py::index_error(
          "this Curve view is stale: curves were inserted into or removed from its document since it was "
          "taken; take it again from doc.curves");
  }
  const Curve& get() const {
    check_fresh();
    return h->view().curves[index];
  }
  Curve& edit() const {
    check_fresh();
    return h->edit().curves[index];
  }
};

CurveRef detached(Curve c) {
  Document d;
  d.curves.push_back(std::move(c));
  auto h = make_holder(std::move(d), false);
  h->detached = true;
  return CurveRef{h, 0, 0};
}

// A read-only float64 array of `rows` x `cols`, filled by fill(row pointer, k).
template <class F>
py::array_t<double> table(std::size_t rows, std::size_t cols, F&& fill) {
  py::array_t<double> a({py::ssize_t(rows), py::ssize_t(cols)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < rows; ++k) fill(&m(py::ssize_t(k), 0), k);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// An array-like of shape (K, cols), any K >= min_rows, as float64.
py::array_t<double, py::array::c_style | py::array::forcecast> rows_of(py::handle v, std::size_t cols,
                                                                       std::size_t min_rows, const char* what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
  if (!a) throw py::type_error(std::string(what) + ": expected an array of numbers");
  if (a.ndim() == 1 && a.shape(0) == 0 && min_rows == 0) return a.reshape({py::ssize_t(0), py::ssize_t(cols)});
  if (a.ndim() != 2 || a.shape(1) != py::ssize_t(cols) || a.shape(0) < py::ssize_t(min_rows))
    throw py::value_error(std::string(what) + ": expected shape (K, " + std::to_string(cols) + ")" +
                          (min_rows ? " with K >= " + std::to_string(min_rows) : std::string()) + ", got " +
                          std::string(py::str(a.attr("shape"))));
  return a;
}

py::array_t<double> points_array(const Curve& c) {
  return table(c.points.size(), 2, [&](double* r, std::size_t k) { r[0] = c.points[k].x, r[1] = c.points[k].y; });
}
std::vector<Vec2> points_from(py::handle v) {
  auto a = rows_of(v, 2, 4, "points");
  if ((a.shape(0) - 1) % 3)
    throw py::value_error("points: a cubic Bezier chain has 3n+1 control points, got " +
                          std::to_string(a.shape(0)));
  std::vector<Vec2> p(a.shape(0));
  auto r = a.unchecked<2>();
  for (py::ssize_t k = 0; k < a.shape(0); ++k) p[k] = Vec2(r(k, 0), r(k, 1));
  return p;
}
py::array_t<double> colors_array(const std::vector<ColorStop>& s) {
  return table(s.size(), 4, [&](double* r, std::size_t k) {
    r[0] = s[k].pos, r[1] = s[k].color.r, r[2] = s[k].color.g, r[3] = s[k].color.b;
  });
}
std::vector<ColorStop> colors_from(py::handle v, const char* what) {
  auto a = rows_of(v, 4, 1, what);
  std::vector<ColorStop> s(a.shape(0));
  auto r = a.unchecked<2>();
  for (py::ssize_t k = 0; k < a.shape(0); ++k) s[k] = {r(k, 0), Rgb(r(k, 1), r(k, 2), r(k, 3))};
  return s;
}
py::array_t<double> blur_array(const std::vector<BlurStop>& s) {
  return table(s.size(), 2, [&](double* r, std::size_t k) { r[0] = s[k].pos, r[1] = s[k].sigma; });
}
std::vector<BlurStop> blur_from(py::handle v) {
  if (v.is_none()) return {};
  auto a = rows_of(v, 2, 0, "blur");
  std::vector<BlurStop> s(a.shape(0));
  auto r = a.unchecked<2>();
  for (py::ssize_t k = 0; k < a.shape(0); ++k) s[k] = {r(k, 0), r(k, 1)};
  return s;
}

// The document's curves as a live sequence.
struct CurveList {
  Holder h;
  std::size_t size() const { return h->view().curves.size(); }
  std::size_t position(py::ssize_t i, bool end_ok = false) const {
    const py::ssize_t n = py::ssize_t(size());
    if (i < 0) i += n;
    if (i < 0 || i > n || (i == n && !end_ok)) throw py::index_error("curve index out of range");
    return std::size_t(i);
  }
  CurveRef at(py::ssize_t i) const { return CurveRef{h, position(i), h->generation}; }
};

// ---------------------------------------------------------------- rendering

struct RenderArgs {
  std::optional<int> width, height;
  std::optional<double> scale;
  bool blur = true;
  std::optional<std::array<double, 4>> viewport;
  std::string renderer = "multigrid";
  double tolerance = RenderOptions{}.tolerance;
  double offset = RenderOptions{}.offset;
  int threads = 0;
  bool fast = false;
  std::array<double, 3> background{0, 0, 0};
  std::optional<std::array<int, 4>> tile;    // (col, row, cols, rows)
  std::shared_ptr<const RenderPlan> plan;    // may be null
};

// A plan of a tiled render (make_plan()), immutable once made: tiles of any
// thread share it.
struct PyPlan {
  std::shared_ptr<const RenderPlan> plan;
};

Tile tile_of(const std::array<int, 4>& t) { return Tile{t[0], t[1], t[2], t[3]}; }

RenderOptions render_options(const RenderArgs& a) {
  RenderOptions o;
  o.width = a.width.value_or(0);
  o.height = a.height.value_or(0);
  o.scale = a.scale.value_or(0);
  if (o.width < 0 || o.height < 0 || !(o.scale >= 0))
    raise(ErrorCode::Argument, "width, height and scale must be >= 0");
  if (a.viewport) {
    const auto& v = *a.viewport;
    if (!(v[2] > 0) || !(v[3] > 0) || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) ||
        !std::isfinite(v[3]))
      raise(ErrorCode::Argument, "viewport takes (x, y, width, height), finite, with width and height > 0");
    o.viewport = Viewport{v[0], v[1], v[2], v[3]};
  }
  o.blur = a.blur;
  if (a.renderer == "direct") o.solver = Solver::Direct;
  else if (a.renderer != "multigrid" && a.renderer != "fem")
    raise(ErrorCode::Argument, "renderer must be 'multigrid', 'direct' or 'fem', not '" + a.renderer + "'");
#ifndef DCURVES_HAVE_mesh
  if (a.renderer == "fem") raise(ErrorCode::Unsupported, "this build has no finite-element renderer");
#endif
  if (!(a.tolerance > 0)) raise(ErrorCode::Argument, "tolerance must be > 0");
  o.tolerance = a.tolerance;
  o.offset = a.offset;
  if (a.threads < 0) raise(ErrorCode::Argument, "threads must be >= 0");
  o.threads = a.threads;
  o.preview = a.fast;
  o.background = Rgb(a.background[0], a.background[1], a.background[2]);
  if (a.tile) {
    if (o.viewport) raise(ErrorCode::Argument, "tile and viewport cannot be combined");
    o.tile = tile_of(*a.tile);
  }
  if (a.plan && !a.tile) raise(ErrorCode::Argument, "plan is used only with tile=(col, row, cols, rows)");
  o.plan = a.plan;
  if (a.tile && a.renderer == "fem") raise(ErrorCode::Argument, "the 'fem' renderer does not render tiles");
  return o;
}

// The render of a snapshot, without the GIL. `renderer` (may be null) is
// reused for the multigrid and direct solvers.
py::array render_snapshot(const std::shared_ptr<const Document>& doc, const RenderArgs& a, Renderer* renderer) {
  const RenderOptions o = render_options(a);
  Result<Image> img = Image{};
  {
    py::gil_scoped_release unlocked;
    img = guarded([&]() -> Result<Image> {
#ifdef DCURVES_HAVE_mesh
      if (a.renderer == "fem") {
        auto mesh = build_mesh(*doc);
        if (!mesh) return mesh.error();
        return render_mesh(*mesh, o);
      }
#endif
      if (renderer) return renderer->render(*doc, o);
      return render(*doc, o);
    });
  }
  return image_to_array(unwrap(std::move(img)));
}

// A reusable renderer; one render at a time (a second thread waits).
struct PyRenderer {
  Renderer r;
  std::mutex busy;
  // The lock, waited for without the GIL (the thread that holds it needs
  // the GIL to finish).
  std::unique_lock<std::mutex> lock() {
    std::unique_lock<std::mutex> l(busy, std::try_to_lock);
    if (!l.owns_lock()) {
      py::gil_scoped_release unlocked;
      l.lock();
    }
    return l;
  }
};

// The embedded preview of spec §10 as the CLI makes it (cli/common.cpp
// make_preview(): the render at most `size` px on its longest side, never
// upscaled beyond the canvas, PNG at zlib level 6). Without the GIL.
Result<Preview> make_preview(const Document& doc, int size) {
  RenderOptions ro;
  ro.scale = std::min(1.0, size / std::max(doc.canvas.width, doc.canvas.height));
  auto img = render(doc, ro);
  if (!img) return img.error();
  auto png = encode_png(*img, 8, 6);
  if (!png) return png.error();
  return Preview{"image/png", std::move(*png)};
}

// The document to write: the snapshot, with a fresh preview when asked and
// without the one read from a file otherwise (it may no longer match).
Document document_to_write(DocHolder& h, bool preview, int preview_size) {
  if (preview_size < 1) raise(ErrorCode::Argument, "preview_size must be >= 1");
  auto snap = h.snapshot();
  py::gil_scoped_release unlocked;
  return guarded([&] {
    Document d = *snap;
    d.preview.reset();
    if (preview) d.preview = unwrap(make_preview(d, preview_size));
    return d;
  });
}

// ---------------------------------------------------------------- vectorizing

// vectorize()'s keywords: the CLI's options (`dcurves vectorize --help`,
// cli/cmd_vectorize.cpp) with '-' spelled '_' and the --no-X flags as X=False.
struct VectorizeKeyword {
  const char* name;
  std::function<void(VectorizeOptions&, py::handle)> set;
  std::function<py::object(const VectorizeOptions&)> get;
};

template <class T, class Field>
VectorizeKeyword keyword(const char* name, Field field) {
  return {name,
          [name, field](VectorizeOptions& o, py::handle v) {
            if constexpr (std::is_same_v<T, int>) {
              if (PyFloat_Check(v.ptr()) || PyBool_Check(v.ptr()))
                throw py::type_error(std::string("vectorize(): ") + name + " must be an int");
            }
            if constexpr (std::is_same_v<T, bool>) {
              if (!PyBool_Check(v.ptr()) && !py::isinstance(v, py::module_::import("numpy").attr("bool_")))
                throw py::type_error(std::string("vectorize(): ") + name + " must be a bool");
            }
            try {
              field(o) = py::cast<T>(v);
            } catch (const py::cast_error&) {
              throw py::type_error(std::string("vectorize(): ") + name + " must be " +
                                   (std::is_same_v<T, int> ? "an int" : "a number") + ", not " +
                                   std::string(py::str(v.get_type().attr("__name__"))));
            }
          },
          [field](const VectorizeOptions& o) { return py::cast(field(const_cast<VectorizeOptions&>(o))); }};
}

#define DCV_KW(T, name, member) \
  keyword<T>(name, [](VectorizeOptions & o) -> auto& { return o.member; })

const std::vector<VectorizeKeyword>& vectorize_keywords() {
  static const std::vector<VectorizeKeyword> k = {
      DCV_KW(int, "scales", structure.scales),
      DCV_KW(double, "sigma0", structure.sigma0),
      DCV_KW(double, "delta_sigma", structure.delta_sigma),
      DCV_KW(double, "canny_high", structure.canny_high),
      DCV_KW(double, "canny_low", structure.canny_low),
      DCV_KW(double, "canny_gamma", structure.canny_gamma),
      DCV_KW(int, "birth_distance", structure.birth_distance),
      DCV_KW(double, "link_step", structure.link_step),
      DCV_KW(int, "despeckle", despeckle),
      DCV_KW(double, "alphamax", fit.alphamax),
      DCV_KW(double, "opttolerance", fit.opttolerance),
      DCV_KW(bool, "opticurve", fit.opticurve),
      DCV_KW(double, "fit_tolerance", fit.tolerance),
      DCV_KW(bool, "subpixel", subpixel),
      DCV_KW(double, "sharp_blur", sharp_blur),
      DCV_KW(double, "offset_factor", sample.offset_factor),
      DCV_KW(double, "min_offset", sample.min_offset),
      DCV_KW(double, "spacing", sample.spacing),
      DCV_KW(int, "outlier_window", sample.outlier_window),
      DCV_KW(double, "outlier_sigmas", sample.outlier_sigmas),
      DCV_KW(double, "outlier_floor", sample.outlier_floor),
      DCV_KW(double, "color_tolerance", sample.color_tolerance),
      DCV_KW(double, "blur_tolerance", sample.blur_tolerance),
      DCV_KW(int, "color_fit", color_fit.iterations),
      DCV_KW(double, "color_fit_mu", color_fit.regularization),
      DCV_KW(double, "color_fit_offset", color_fit.offset),
      DCV_KW(double, "min_lifetime", min_lifetime),
      DCV_KW(bool, "blur", blur),
      // threads: both the structure's and the colour fit's (as the CLI).
      DCV_KW(int, "threads", structure.threads),
  };
  return k;
}
#undef DCV_KW

std::array<float, 3> rgb_from(py::handle v, const char* what) {
  auto t = py::cast<std::vector<double>>(v);
  if (t.size() != 3) throw py::value_error(std::string(what) + ": expected (r, g, b)");
  return {float(t[0]), float(t[1]), float(t[2])};
}

Holder vectorize_array(const py::array& image, const py::kwargs& kw) {
  VectorizeOptions v;
  std::array<float, 3> background{1, 1, 1};
  for (auto item : kw) {
    const std::string name = py::cast<std::string>(item.first);
    if (name == "background") {
      background = rgb_from(item.second, "background");
      continue;
    }
    const auto& all = vectorize_keywords();
    auto it = std::find_if(all.begin(), all.end(), [&](const VectorizeKeyword& k) { return name == k.name; });
    if (it == all.end()) throw py::type_error("vectorize() got an unexpected keyword argument '" + name + "'");
    it->set(v, item.second);
  }
  v.color_fit.threads = v.structure.threads;
  if (v.structure.threads < 0) raise(ErrorCode::Argument, "threads must be >= 0");
  Image img = array_to_image(image, background.data(), "vectorize");
  Result<Document> doc = Document{};
  {
    py::gil_scoped_release unlocked;
    doc = guarded([&] { return vectorize(img, v); });
  }
  return make_holder(unwrap(std::move(doc)), true);
}

// ---------------------------------------------------------------- loading

// The bytes of a bytes-like object (bytes, bytearray, a contiguous
// memoryview), copied; BufferError for a non-contiguous one.
bool is_bytes_like(const py::handle& o) {
  return PyBytes_Check(o.ptr()) || PyByteArray_Check(o.ptr()) || PyMemoryView_Check(o.ptr());
}
std::string bytes_of(const py::handle& o) {
  Py_buffer view;
  if (PyObject_GetBuffer(o.ptr(), &view, PyBUF_SIMPLE) != 0) throw py::error_already_set();
  std::string out(static_cast<const char*>(view.buf), std::size_t(view.len));
  PyBuffer_Release(&view);
  return out;
}

FileFormat format_named(const std::optional<std::string>& f) {
  if (!f) return FileFormat::Unknown;
  if (*f == "svg") return FileFormat::Svg;
  if (*f == "xml" || *f == "orzan2008") return FileFormat::Orzan2008;
  raise(ErrorCode::Argument, "format must be 'svg', 'xml' (the 2008 format) or None, not '" + *f + "'");
}

// The reader's warnings (spec §5.6: a repair made) as Python warnings.
void warn_all(const std::vector<ReadWarning>& warnings) {
  if (warnings.empty()) return;
  py::object category = py::module_::import("dcurves._errors").attr("ReadWarning");
  for (const ReadWarning& w : warnings)
    if (PyErr_WarnEx(category.ptr(), w.to_string().c_str(), 2) < 0) throw py::error_already_set();
}

Holder load(py::object source, const std::optional<std::string>& format) {
  const FileFormat f = format_named(format);
  std::vector<ReadWarning> warnings;
  Result<Document> doc = Document{};
  if (is_bytes_like(source)) {
    std::string text = bytes_of(source);
    py::gil_scoped_release unlocked;
    doc = guarded([&] { return parse_document(std::move(text), f, "<memory>", {}, &warnings); });
  } else if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    const std::string path = py::cast<std::string>(py::module_::import("os").attr("fsdecode")(source));
    py::gil_scoped_release unlocked;
    doc = guarded([&]() -> Result<Document> {
      if (f == FileFormat::Unknown) return load_document(path, {}, &warnings);
      auto text = read_document_text(path);
      if (!text) return text.error();
      return parse_document(std::move(*text), f, path, {}, &warnings);
    });
  } else {
    throw py::type_error("load(): expected a path (str or os.PathLike) or the document's bytes, not " +
                         std::string(py::str(source.get_type().attr("__name__"))));
  }
  Holder h = make_holder(unwrap(std::move(doc)), true);
  warn_all(warnings);
  return h;
}

std::string path_of(const py::object& p) {
  return py::cast<std::string>(py::module_::import("os").attr("fsdecode")(p));
}

// ---------------------------------------------------------------- docstrings

constexpr const char* kModuleDoc = R"(Diffusion curves: load, edit, render, vectorize and save.

The compiled part of the dcurves package (import dcurves, not this module).
)";

constexpr const char* kRenderDoc = R"(Renders the document (thesis ch. 3 §2.2): colour sources and gradient
constraints rasterized at the output resolution, Poisson diffusion solved by
multigrid (or an exact sparse solve), then the blur.

Returns a float32 ndarray (H, W, 3), row-major, top row first, sRGB-encoded
(the values a viewer shows), not clamped; it wraps the renderer's own buffer
(no copy).

Output size: at most one of width, height, scale is used (first given in
that order); the other side keeps the aspect of the rendered rectangle. None
of them: the canvas's pixel size (or the viewport's size in canvas px).
Sizes from scale and from the canvas are rounded up, those from the aspect
ratio to the nearest.

viewport: (x, y, width, height), a rectangle of the canvas in canvas pixels
  (y down): render only this window; boundary values come from a coarse
  solve of the whole canvas.
blur: apply the curves' blur.
renderer: 'multigrid' (default, iterative to the tolerance), 'direct'
  (exact sparse solve, at most 2^20 output pixels) or 'fem' (finite
  elements on a triangle mesh; tolerance, offset and fast do not apply).
tolerance: multigrid stops when its estimated max error (every channel,
  every pixel) is below this (default 0.5/255).
offset: colour-source distance from the curve, output px, in [0, 1000].
threads: 0 = all cores (or $DCURVES_THREADS); the image does not depend on it.
fast: full-multigrid start + 2 steps, no convergence test.
background: the colour (sRGB-encoded, [0,1]) of an image no curve reaches.
tile: (col, row, cols, rows): render only that tile of the full image cut
  into cols x rows parts (multigrid; not with a viewport); width, height or
  scale give the full image's size, the result is the tile's pixels
  (dcurves.tile_rect gives its rectangle). Tiles rendered alone, anywhere,
  stitch into the untiled render within the tolerance, blur included.
plan: a dcurves.Plan (Document.make_plan) made with the same options: the
  coarse solve the tiles share, made once instead of per tile. One made for
  another document or other options raises ArgumentError.

The GIL is released while rendering. Errors: dcurves.Error subclasses.
)";

constexpr const char* kVectorizeDoc = R"(Photo to diffusion curves (thesis ch. 3 §3.3).

Scale-space structure -> pixel chains of the finest-scale edges, split at
junctions, short ones dropped -> Potrace-style cubic fit of each chain ->
colours sampled on both sides along the fitted curve's normal at 3 sigma of
the best scale, outliers rejected in CIE L*a*b*, stops by Douglas-Peucker ->
a Document on a canvas of the photo's size (1 canvas px = 1 photo px) -> the
stops' colours fitted by least squares to the photo through the renderer.

image: an (H, W, 3) or (H, W, 4) array (also (H, W) grey or (H, W, 2)
  grey+alpha), uint8 (/255), uint16 (/65535) or float32/float64 in [0, 1],
  sRGB-encoded, any strides (a slice works); alpha is composited over
  `background` (default white), values are clamped to [0, 1] (read_image's
  rule). The pixels are read once into the vectorizer's buffer.

Keywords (the options of `dcurves vectorize`, '-' spelled '_', the --no-X
flags as X=False; unknown ones raise TypeError):
  scales (30), sigma0 (1), delta_sigma (0.4), canny_high (0.06),
  canny_low (0.025), canny_gamma (1), birth_distance (2), link_step (2):
    the scale space and its Canny edges;
  despeckle (5): drop pixel chains with fewer pixels;
  alphamax (1), opttolerance (0.2), opticurve (True), fit_tolerance (0.1),
  subpixel (True): the curve fit;
  sharp_blur (0.5): blur sigma of edges sharper than the finest scale;
  offset_factor (3), min_offset (2), spacing (1), outlier_window (9),
  outlier_sigmas (2), outlier_floor (4), color_tolerance (1),
  blur_tolerance (0.8): colour and blur sampling;
  color_fit (16), color_fit_mu (0.5), color_fit_offset (3): the
    least-squares colour fit (0 steps keeps the sampled colours);
  min_lifetime (0): drop curves whose lifetime (scales) is below;
  blur (True): write blur stops; threads (0: all cores);
  background ((1, 1, 1)): the colour under transparent pixels.

The GIL is released while vectorizing. Errors: dcurves.Error subclasses.
)";

// ---------------------------------------------------------------- animation

// An animation file read once; immutable (frames are made from it without
// the GIL).
struct PyAnimation {
  std::shared_ptr<const Animation> anim;
};

// The CLI's frame rule (cli/cmd_animate.cpp): frame k at t0 + k/fps, from
// the first keyframe to the last inclusive.
constexpr double kMaxFrames = 1e6;
long frame_count(const Animation& a, double fps) {
  if (!(fps >= 1e-3 && fps <= 1000)) raise(ErrorCode::Argument, "fps must be in [0.001, 1000]");
  const double span = (a.keyframes.back().time - a.keyframes.front().time) * fps;
  if (!(span < kMaxFrames)) raise(ErrorCode::Limit, "more than 1000000 frames");
  return long(std::floor(span + 1e-9)) + 1;
}
double frame_time(const Animation& a, long k, double fps) {
  const long n = frame_count(a, fps);
  if (k < 0 || k >= n)
    raise(ErrorCode::Argument, "frame " + std::to_string(k) + " out of range: the animation has " +
                                   std::to_string(n) + " frames at this fps");
  return a.keyframes.front().time + double(k) / fps;
}

PyAnimation load_animation(py::object source) {
  Result<Animation> anim = Animation{};
  if (is_bytes_like(source)) {
    const std::string text = bytes_of(source);
    py::gil_scoped_release unlocked;
    anim = guarded([&] { return read_animation(text); });
  } else {
    const std::string p = path_of(source);
    py::gil_scoped_release unlocked;
    anim = guarded([&] { return read_animation_file(p); });
  }
  return PyAnimation{std::make_shared<const Animation>(unwrap(std::move(anim)))};
}

PyPlan plan_of_bytes(py::handle b) {
  const std::string data = bytes_of(b);
  Result<RenderPlan> plan = RenderPlan{};
  {
    py::gil_scoped_release unlocked;
    plan = guarded([&] { return plan_from_bytes(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()); });
  }
  return PyPlan{std::make_shared<const RenderPlan>(unwrap(std::move(plan)))};
}

py::bytes bytes_of_plan(const PyPlan& p) {
  std::vector<std::uint8_t> b;
  {
    py::gil_scoped_release unlocked;
    b = guarded([&] { return plan_bytes(*p.plan); });
  }
  return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
}

}  // namespace

PYBIND11_MODULE(_dcurves, m) {
  m.doc() = kModuleDoc;
  m.attr("__version__") = DCURVES_VERSION;

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const LibraryError& e) {
      py::object err = py::module_::import("dcurves._errors")
                           .attr("_from_parts")(int(e.error.code), e.error.file, e.error.line, e.error.column,
                                                e.error.message);
      PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(err.ptr())), err.ptr());
    }
  });

  // -- Curve
  py::class_<CurveRef>(m, "Curve", R"(One diffusion curve: a cubic Bezier chain with colours on both sides and blur.

A Curve taken from doc.curves is a view of that document's curve: setting an
attribute changes the document (render again to see it). Arrays read from it
are read-only copies: assign a new array to change them (c.points = p).
After curves are inserted into or removed from the document, views taken
before raise IndexError: take them again. Curve(...) makes a detached curve
(to append to a document, which copies it); c.copy() detaches a copy.

Left/right: for a walker following the curve in increasing parameter on the
upright (y-down) canvas, the left side is on the left hand.)")
      .def(py::init([](py::handle points, py::handle left, py::handle right, py::handle blur, std::string id,
                       bool closed, std::optional<double> lifetime) {
             Curve c;
             c.id = std::move(id);
             c.points = points_from(points);
             c.left = colors_from(left, "left");
             c.right = colors_from(right, "right");
             c.blur = blur_from(blur);
             c.closed = closed;
             c.lifetime = lifetime;
             return detached(std::move(c));
           }),
           py::arg("points"), py::arg("left"), py::arg("right"), py::arg("blur") = py::none(),
           py::arg("id") = "", py::arg("closed") = false, py::arg("lifetime") = py::none(),
           "A detached curve; the arguments are those of the attributes of the same names.")
      .def_property(
          "id", [](const CurveRef& c) { return c.get().id; },
          [](const CurveRef& c, std::string v) { c.edit().id = std::move(v); },
          "Stable id, unique within the document (str).")
      .def_property(
          "points", [](const CurveRef& c) { return points_array(c.get()); },
          [](const CurveRef& c, py::handle v) {
            auto p = points_from(v);
            c.edit().points = std::move(p);
          },
          "Control points, float64 (3n+1, 2), canvas pixels (y down): n cubic Bezier segments, joints shared.")
      .def_property(
          "closed", [](const CurveRef& c) { return c.get().closed; },
          [](const CurveRef& c, bool v) { c.edit().closed = v; },
          "Last point equals the first; drawn as a loop.")
      .def_property(
          "left", [](const CurveRef& c) { return colors_array(c.get().left); },
          [](const CurveRef& c, py::handle v) {
            auto s = colors_from(v, "left");
            c.edit().left = std::move(s);
          },
          "Left colour stops, float64 (K, 4): rows (t, r, g, b), t the arc-length fraction in [0, 1], sorted;\n"
          "colours sRGB-encoded in [0, 1]. K >= 1.")
      .def_property(
          "right", [](const CurveRef& c) { return colors_array(c.get().right); },
          [](const CurveRef& c, py::handle v) {
            auto s = colors_from(v, "right");
            c.edit().right = std::move(s);
          },
          "Right colour stops, as left.")
      .def_property(
          "blur", [](const CurveRef& c) { return blur_array(c.get().blur); },
          [](const CurveRef& c, py::handle v) {
            auto s = blur_from(v);
            c.edit().blur = std::move(s);
          },
          "Blur stops, float64 (K, 2): rows (t, sigma), sigma a Gaussian standard deviation in canvas\n"
          "pixels; K = 0 means sigma 0.")
      .def_property(
          "lifetime", [](const CurveRef& c) { return c.get().lifetime; },
          [](const CurveRef& c, std::optional<double> v) { c.edit().lifetime = v; },
          "Importance from vectorization (>= 0), or None.")
      .def_property_readonly(
          "segment_count", [](const CurveRef& c) { return c.get().segment_count(); }, "Number of Bezier segments.")
      .def(
          "left_color", [](const CurveRef& c, double s) { auto v = c.get().left_color(s); return py::make_tuple(v.r, v.g, v.b); },
          py::arg("t"),
          "The left colour at arc-length fraction t (linear between stops, constant beyond the ends; a pair\n"
          "of stops at one position makes a step, the later stop wins there).")
      .def(
          "right_color", [](const CurveRef& c, double s) { auto v = c.get().right_color(s); return py::make_tuple(v.r, v.g, v.b); },
          py::arg("t"), "The right colour at arc-length fraction t (as left_color).")
      .def(
          "blur_sigma", [](const CurveRef& c, double s) { return c.get().blur_sigma(s); }, py::arg("t"),
          "The blur sigma at arc-length fraction t (as left_color).")
      .def(
          "copy", [](const CurveRef& c) { return detached(c.get()); }, "A detached copy.")
      .def(
          "__eq__",
          [](const CurveRef& a, py::object b) -> py::object {
            if (!py::isinstance<CurveRef>(b)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
            return py::bool_(a.get() == b.cast<const CurveRef&>().get());
          },
          py::is_operator())
      .def("__repr__", [](const CurveRef& c) {
        const Curve& v = c.get();
        return "<dcurves.Curve id='" + v.id + "' segments=" + std::to_string(v.segment_count()) +
               (v.closed ? " closed" : "") + ">";
      });

  // -- CurveList
  py::class_<CurveList>(m, "CurveList", R"(The curves of a Document: a live sequence of Curve views.

doc.curves[i] is a view (edits change the document); doc.curves[i] = c,
append(c) and insert(i, c) copy the curve c in; del doc.curves[i] removes
one (views taken before then go stale).)")
      .def("__len__", &CurveList::size)
      .def("__getitem__", [](const CurveList& l, py::ssize_t i) { return l.at(i); })
      .def("__getitem__",
           [](const CurveList& l, py::slice s) {
             py::ssize_t start, stop, step, n;
             if (!s.compute(py::ssize_t(l.size()), &start, &stop, &step, &n)) throw py::error_already_set();
             py::list out;
             for (py::ssize_t k = 0; k < n; ++k) out.append(l.at(start + k * step));
             return out;
           })
      .def("__setitem__",
           [](const CurveList& l, py::ssize_t i, const CurveRef& c) {
             Curve v = c.get();  // copied before the edit may reallocate
             l.h->edit().curves[l.position(i)] = std::move(v);
           })
      .def("__delitem__",
           [](const CurveList& l, py::ssize_t i) {
             const std::size_t k = l.position(i);
             auto& curves = l.h->edit().curves;
             curves.erase(curves.begin() + std::ptrdiff_t(k));
             ++l.h->generation;
           })
      .def("__iter__",
           [](const CurveList& l) {
             py::list out;
             for (std::size_t k = 0; k < l.size(); ++k) out.append(l.at(py::ssize_t(k)));
             return py::iter(out);
           })
      .def(
          "append",
          [](const CurveList& l, const CurveRef& c) {
            Curve v = c.get();
            l.h->edit().curves.push_back(std::move(v));
          },
          py::arg("curve"), "Appends a copy of the curve.")
      .def(
          "insert",
          [](const CurveList& l, py::ssize_t i, const CurveRef& c) {
            Curve v = c.get();
            const py::ssize_t n = py::ssize_t(l.size());
            const std::size_t k = std::size_t(std::clamp<py::ssize_t>(i < 0 ? i + n : i, 0, n));
            auto& curves = l.h->edit().curves;
            curves.insert(curves.begin() + std::ptrdiff_t(k), std::move(v));
            ++l.h->generation;
          },
          py::arg("index"), py::arg("curve"), "Inserts a copy of the curve before index (as list.insert).")
      .def("__repr__", [](const CurveList& l) { return "<dcurves.CurveList of " + std::to_string(l.size()) + " curves>"; });

  // -- Document
  py::class_<DocHolder, Holder>(m, "Document", R"(A resolved diffusion-curve document (thesis ch. 3 §2.1).

Coordinates are absolute canvas pixels: the canvas is [0, width] x
[0, height], y down; geometry is cubic Beziers only; stop positions are
fractions of the curve's arc length in [0, 1], sorted; colours are
sRGB-encoded values in [0, 1]; blur sigmas are Gaussian standard deviations
in canvas pixels. Edits are checked (dcurves.validate's rules) when the
document is next rendered or written: an invalid one raises InvalidError.)")
      .def(py::init([](double width, double height) {
             Document d;
             d.canvas = {width, height};
             return make_holder(std::move(d), false);
           }),
           py::arg("width"), py::arg("height"), "An empty document (no curves) on a width x height canvas.")
      .def_property(
          "width", [](const DocHolder& h) { return h.view().canvas.width; },
          [](DocHolder& h, double v) { h.edit().canvas.width = v; }, "Canvas width, canvas pixels (> 0).")
      .def_property(
          "height", [](const DocHolder& h) { return h.view().canvas.height; },
          [](DocHolder& h, double v) { h.edit().canvas.height = v; }, "Canvas height, canvas pixels (> 0).")
      .def_property_readonly(
          "space", [](const DocHolder& h) { return diffusion_space_name(h.view().space); },
          "The colour space of the diffusion (spec: dcv:space); renderers implement 'srgb'.")
      .def_property_readonly(
          "curves", [](const Holder& h) { return CurveList{h}; }, "The curves (a live CurveList).")
      .def_property_readonly(
          "preview",
          [](const DocHolder& h) -> py::object {
            if (!h.view().preview) return py::none();
            const auto& d = h.view().preview->data;
            return py::bytes(reinterpret_cast<const char*>(d.data()), d.size());
          },
          "The encoded preview image read from the file (PNG or JPEG bytes), or None. Not written back:\n"
          "save(preview=True) renders a new one.")
      .def(
          "render",
          [](DocHolder& h, std::optional<int> width, std::optional<int> height, std::optional<double> scale, bool blur,
             std::optional<std::array<double, 4>> viewport, std::string renderer, double tolerance, double offset,
             int threads, bool fast, std::array<double, 3> background, std::optional<std::array<int, 4>> tile,
             std::optional<PyPlan> plan) {
            RenderArgs a{width, height, scale, blur, viewport, std::move(renderer), tolerance, offset, threads, fast,
                         background, tile, plan ? plan->plan : nullptr};
            return render_snapshot(h.snapshot(), a, nullptr);
          },
          py::kw_only(), py::arg("width") = py::none(), py::arg("height") = py::none(),
          py::arg("scale") = py::none(), py::arg("blur") = true, py::arg("viewport") = py::none(),
          py::arg("renderer") = "multigrid", py::arg("tolerance") = RenderOptions{}.tolerance,
          py::arg("offset") = RenderOptions{}.offset, py::arg("threads") = 0, py::arg("fast") = false,
          py::arg("background") = std::array<double, 3>{0, 0, 0}, py::arg("tile") = py::none(),
          py::arg("plan") = py::none(), kRenderDoc)
      .def(
          "output_size",
          [](DocHolder& h, std::optional<int> width, std::optional<int> height, std::optional<double> scale) {
            RenderArgs a;
            a.width = width, a.height = height, a.scale = scale;
            const OutputSize s = unwrap(output_size(*h.snapshot(), render_options(a)));
            return py::make_tuple(s.width, s.height);
          },
          py::kw_only(), py::arg("width") = py::none(), py::arg("height") = py::none(),
          py::arg("scale") = py::none(),
          "The (width, height) in px that render() gives for these size options (with a tile: the full image's).")
      .def(
          "make_plan",
          [](DocHolder& h, std::optional<int> width, std::optional<int> height, std::optional<double> scale, bool blur,
             double tolerance, double offset, int threads, bool fast, std::array<double, 3> background) {
            RenderArgs a{width, height, scale, blur, std::nullopt, "multigrid", tolerance, offset, threads, fast,
                         background, std::nullopt, nullptr};
            const RenderOptions o = render_options(a);
            auto snap = h.snapshot();
            Result<RenderPlan> plan = RenderPlan{};
            {
              py::gil_scoped_release unlocked;
              plan = guarded([&] { return make_plan(*snap, o); });
            }
            return PyPlan{std::make_shared<const RenderPlan>(unwrap(std::move(plan)))};
          },
          py::kw_only(), py::arg("width") = py::none(), py::arg("height") = py::none(),
          py::arg("scale") = py::none(), py::arg("blur") = true, py::arg("tolerance") = RenderOptions{}.tolerance,
          py::arg("offset") = RenderOptions{}.offset, py::arg("threads") = 0, py::arg("fast") = false,
          py::arg("background") = std::array<double, 3>{0, 0, 0},
          R"(The shared part of a tiled render (a dcurves.Plan): the coarse colour solve of the whole canvas
and the blur map, a few MB whatever the output size. Pass it as render(tile=..., plan=...) with
the same options (width/height/scale, blur, tolerance, offset, fast, background; threads may
differ) so each tile skips that solve. The GIL is released while it is made.)")
      .def(
          "to_svg",
          [](DocHolder& h, bool preview, int preview_size) {
            Document d = document_to_write(h, preview, preview_size);
            return write_svg(d);
          },
          py::kw_only(), py::arg("preview") = false, py::arg("preview_size") = 1024,
          R"(The dcurves SVG text (spec/format.md), numbers written exactly: load(doc.to_svg()) gives the
same curves. preview=True renders the document (at most preview_size px on its longest side,
never upscaled beyond the canvas) and embeds it as a PNG for viewers without the extension.
Deterministic: the same document and options give the same text.)")
      .def(
          "to_xml", [](DocHolder& h) { return write_orzan2008(document_to_write(h, false, 1)); },
          "The 2008 prototype's XML (<curve_set>); colours rounded to 8 bits, positions converted to globalID.")
      .def(
          "save",
          [](DocHolder& h, py::object path, bool preview, int preview_size, bool force) {
            const std::string p = path_of(path);
            Document d = document_to_write(h, preview, preview_size);
            FileWriteOptions fo;
            fo.force = force;
            py::gil_scoped_release unlocked;
            check(guarded([&] { return save_document(d, p, fo); }));
          },
          py::arg("path"), py::kw_only(), py::arg("preview") = false, py::arg("preview_size") = 1024,
          py::arg("force") = false,
          R"(Writes the document by extension: .svg, .svgz (gzip-compressed) or .xml (the 2008 format; no
preview). Atomic: a temporary file in the same folder, then rename; nothing is left and the
old file is kept on any error. force: replace a read-only file. preview as in to_svg().)")
      .def(
          "info",
          [](DocHolder& h) {
            const Document& d = h.view();
            std::size_t segments = 0, stops = 0, blur = 0;
            for (const Curve& c : d.curves) segments += c.segment_count(), stops += c.left.size() + c.right.size(),
                                                        blur += c.blur.size();
            py::dict r;
            r["width"] = d.canvas.width;
            r["height"] = d.canvas.height;
            r["curves"] = d.curves.size();
            r["segments"] = segments;
            r["color_stops"] = stops;
            r["blur_stops"] = blur;
            r["space"] = diffusion_space_name(d.space);
            r["preview"] = bool(d.preview);
            return r;
          },
          "Counts: width, height, curves, segments, color_stops, blur_stops, space, preview.")
      .def(
          "validate", [](DocHolder& h) { (void)h.snapshot(); },
          "Checks the document's invariants and limits; raises the first violation (InvalidError, LimitError).")
      .def(
          "copy", [](const DocHolder& h) { return make_holder(Document(h.view()), h.validated); }, "A deep copy.")
      .def(
          "__eq__",
          [](const DocHolder& a, py::object b) -> py::object {
            if (!py::isinstance<DocHolder>(b)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
            return py::bool_(a.view() == b.cast<const DocHolder&>().view());
          },
          py::is_operator())
      .def("__repr__", [](const DocHolder& h) {
        const Document& d = h.view();
        return "<dcurves.Document " + message_number(d.canvas.width) + "x" + message_number(d.canvas.height) + ", " +
               std::to_string(d.curves.size()) + " curves>";
      });

  // -- Renderer
  py::class_<PyRenderer>(m, "Renderer", R"(A reusable renderer: keeps its buffers and multigrid hierarchy between
calls, and the previous colour solution, which warm-starts the next solve of
the same output size (animation). One render at a time per Renderer.)")
      .def(py::init([](bool warm_start) {
             auto r = std::make_unique<PyRenderer>();
             r->r.warm_start = warm_start;
             return r;
           }),
           py::kw_only(), py::arg("warm_start") = true)
      .def_property(
          "warm_start", [](const PyRenderer& r) { return r.r.warm_start; },
          [](PyRenderer& r, bool v) { r.r.warm_start = v; },
          "Start each solve from the previous solution of the same size.")
      .def(
          "render",
          [](PyRenderer& r, DocHolder& h, std::optional<int> width, std::optional<int> height,
             std::optional<double> scale, bool blur, std::optional<std::array<double, 4>> viewport,
             std::string renderer, double tolerance, double offset, int threads, bool fast,
             std::array<double, 3> background, std::optional<std::array<int, 4>> tile, std::optional<PyPlan> plan) {
            RenderArgs a{width, height, scale, blur, viewport, std::move(renderer), tolerance, offset, threads, fast,
                         background, tile, plan ? plan->plan : nullptr};
            auto snap = h.snapshot();
            auto lock = r.lock();
            return render_snapshot(snap, a, &r.r);
          },
          py::arg("document"), py::kw_only(), py::arg("width") = py::none(), py::arg("height") = py::none(),
          py::arg("scale") = py::none(), py::arg("blur") = true, py::arg("viewport") = py::none(),
          py::arg("renderer") = "multigrid", py::arg("tolerance") = RenderOptions{}.tolerance,
          py::arg("offset") = RenderOptions{}.offset, py::arg("threads") = 0, py::arg("fast") = false,
          py::arg("background") = std::array<double, 3>{0, 0, 0}, py::arg("tile") = py::none(),
          py::arg("plan") = py::none(), "As Document.render(), reusing this renderer.")
      .def(
          "reset",
          [](PyRenderer& r) {
            auto lock = r.lock();
            r.r.reset();
          },
          "Forget the previous solution (the next render starts cold).")
      .def_property_readonly(
          "stats",
          [](PyRenderer& r) {
            auto lock = r.lock();
            const RenderStats& s = r.r.stats();
            py::dict d;
            d["cycles"] = s.cycles;
            d["error_estimate"] = s.error_estimate;
            d["rho"] = s.rho;
            d["converged"] = s.converged;
            d["blur_cycles"] = s.blur_cycles;
            d["sources"] = s.sources;
            d["dropped"] = s.dropped;
            d["seconds_raster"] = s.seconds_raster;
            d["seconds_solve"] = s.seconds_solve;
            d["seconds_blur"] = s.seconds_blur;
            d["seconds_blur_map"] = s.seconds_blur_map;
            return d;
          },
          "What the last render did (multigrid and direct solvers): cycles, error_estimate, rho, converged,\n"
          "blur_cycles, sources, dropped, seconds_raster, seconds_solve, seconds_blur, seconds_blur_map.");

  // -- Plan
  py::class_<PyPlan>(m, "Plan", R"(The shared part of a tiled render (Document.make_plan): the coarse colour
solve of the whole canvas and the blur map, checked by key against the
document and options of each tile render it is passed to. Immutable;
to_bytes()/from_bytes() (and pickle, through them) move it between
processes and machines.)")
      .def_property_readonly(
          "width", [](const PyPlan& p) { return p.plan->width; }, "The full image's width, output px.")
      .def_property_readonly(
          "height", [](const PyPlan& p) { return p.plan->height; }, "The full image's height, output px.")
      .def_property_readonly(
          "key", [](const PyPlan& p) { return p.plan->key; },
          "The hash of the document and options it was made for (64-bit int).")
      .def("to_bytes", &bytes_of_plan, "The plan as bytes (little-endian floats; a magic, a version and the key).")
      .def_static("from_bytes", &plan_of_bytes, py::arg("data"),
                  "The plan from to_bytes()'s bytes; ParseError for other bytes.")
      .def(py::pickle([](const PyPlan& p) { return bytes_of_plan(p); },
                      [](const py::bytes& b) { return plan_of_bytes(b); }))
      .def("__repr__", [](const PyPlan& p) {
        return "<dcurves.Plan " + std::to_string(p.plan->width) + "x" + std::to_string(p.plan->height) + ", coarse " +
               std::to_string(p.plan->coarse_width) + "x" + std::to_string(p.plan->coarse_height) + ">";
      });

  // -- Animation
  py::class_<PyAnimation>(m, "Animation", R"(A keyframe animation (spec/format.md "Animation"; dcurves.load_animation).

Frame k of an animation at fps frames per second is at time
start + k/fps, from the first keyframe to the last inclusive, as
`dcurves animate` numbers them (frame_count, frame_time); frame_at(t)
resolves any time to a Document. Immutable.)")
      .def_property_readonly(
          "width", [](const PyAnimation& a) { return a.anim->canvas.width; }, "Canvas width, canvas pixels.")
      .def_property_readonly(
          "height", [](const PyAnimation& a) { return a.anim->canvas.height; }, "Canvas height, canvas pixels.")
      .def_property_readonly(
          "times",
          [](const PyAnimation& a) {
            std::vector<double> t;
            for (const Keyframe& k : a.anim->keyframes) t.push_back(k.time);
            return t;
          },
          "The keyframes' times, seconds, increasing.")
      .def_property_readonly(
          "duration",
          [](const PyAnimation& a) { return a.anim->keyframes.back().time - a.anim->keyframes.front().time; },
          "Last keyframe's time minus the first's, seconds.")
      .def(
          "frame_count", [](const PyAnimation& a, double fps) { return frame_count(*a.anim, fps); }, py::arg("fps"),
          "The number of frames at fps (`dcurves animate --fps`): floor(duration * fps) + 1.")
      .def(
          "frame_time", [](const PyAnimation& a, long k, double fps) { return frame_time(*a.anim, k, fps); },
          py::arg("frame"), py::arg("fps"), "The time of frame k at fps: start + k/fps; ArgumentError out of range.")
      .def(
          "frame_at",
          [](const PyAnimation& a, double t) {
            if (!std::isfinite(t)) raise(ErrorCode::Argument, "frame_at: t must be finite");
            Document d;
            {
              py::gil_scoped_release unlocked;
              d = guarded([&] { return frame_at(*a.anim, t); });
            }
            return make_holder(std::move(d), false);
          },
          py::arg("t"),
          "The animation as a Document at time t, seconds (exact at keyframes; interpolated between).")
      .def("__repr__", [](const PyAnimation& a) {
        return "<dcurves.Animation " + message_number(a.anim->canvas.width) + "x" +
               message_number(a.anim->canvas.height) + ", " + std::to_string(a.anim->keyframes.size()) +
               " keyframes>";
      });

  // -- functions
  m.def("load_animation", &load_animation, py::arg("source"),
        R"(Reads an animation file (format 1.1 with keyframe groups, .svg or .svgz; a path or the file's
bytes). A drawing without keyframe groups reads as one keyframe at time 0. Errors: IoError,
ParseError, InvalidError, LimitError.)");
  m.def(
      "tile_rect",
      [](std::array<int, 4> tile, int width, int height) {
        const TileRect r = unwrap(tile_rect(tile_of(tile), width, height));
        return py::make_tuple(r.x0, r.y0, r.x1, r.y1);
      },
      py::arg("tile"), py::arg("width"), py::arg("height"),
      R"(The pixel rectangle (x0, y0, x1, y1), [x0, x1) x [y0, y1), of tile (col, row, cols, rows) of a
width x height image: x0 = col*width//cols, x1 = (col+1)*width//cols, likewise y. ArgumentError
for an index out of range or more tiles than pixels.)");
  m.def("load", &load, py::arg("source"), py::arg("format") = py::none(),
        R"(Reads a diffusion-curve document: the dcurves SVG (.svg, .svgz) or the 2008 prototype's XML.

source: a path (str or os.PathLike; format by extension, content sniffed when it is unknown) or
the document's bytes (bytes, bytearray, memoryview; gzip-compressed too; sniffed: a <curve_set>
root without <svg> is the 2008 format). format: None (as above), 'svg' or 'xml' forces one.
Repairs the SVG reader made (spec §5.6) are reported as dcurves.ReadWarning warnings.
Errors: IoError, ParseError (with line and column), InvalidError, LimitError, UnsupportedError.)");
  m.def("vectorize", &vectorize_array, py::arg("image"), kVectorizeDoc);
  m.def(
      "read_image",
      [](py::object source, std::array<double, 3> background) {
        ImageReadOptions o;
        for (int c = 0; c < 3; ++c) o.background[c] = float(background[c]);
        Result<Image> img = Image{};
        if (is_bytes_like(source)) {
          const std::string bytes = bytes_of(source);
          py::gil_scoped_release unlocked;
          img = guarded([&] {
            return decode_image(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), o);
          });
        } else {
          const std::string p = path_of(source);
          py::gil_scoped_release unlocked;
          img = guarded([&] { return read_image(p, o); });
        }
        return image_to_array(unwrap(std::move(img)));
      },
      py::arg("source"), py::kw_only(), py::arg("background") = std::array<double, 3>{1, 1, 1},
      R"(Reads an image file (a path, or the encoded bytes: PNG and JPEG built in, every other format
through the OpenImageIO plugin) into a float32 (H, W, 3) ndarray, sRGB-encoded in [0, 1]: grey is
replicated, alpha is composited over `background` (white), float files whose colour space is
linear (EXR, HDR) are encoded with the sRGB OETF. Errors: IoError, LimitError, InvalidError,
UnsupportedError (a format whose plugin is missing).)");
  m.def(
      "write_image",
      [](py::array image, py::object path, int bits, int quality, double dpi, bool force) {
        const std::string p = path_of(path);
        ImageWriteOptions o;
        o.bits = bits;
        o.quality = quality;
        o.dpi = dpi;
        o.force = force;
        Image converted;
        const Image* img = shared_image(image);
        if (!img) {
          const float black[3] = {0, 0, 0};
          converted = array_to_image(image, black, "write_image");
          img = &converted;
        }
        py::gil_scoped_release unlocked;
        check(guarded([&] { return write_image(*img, p, o); }));
      },
      py::arg("image"), py::arg("path"), py::kw_only(), py::arg("bits") = 8, py::arg("quality") = 90,
      py::arg("dpi") = 0.0, py::arg("force") = false,
      R"(Writes an image by extension, atomically: .png (8/16-bit) and .jpg built in; .tif, .exr, .webp,
.hdr, .ppm, .bmp, .tga through OpenImageIO. image: (H, W, 3) (or grey, or with alpha, which is
composited over black) uint8, uint16 or float in [0, 1], sRGB-encoded; an array returned by
render() or read_image() is written without a copy. 8/16-bit files store
round(clamp(v, 0, 1) * (2^bits - 1)); EXR and HDR linear values. bits: PNG/TIFF 8 or 16, EXR 16
(half) or 32. quality: JPEG and WebP, 1-100. dpi: resolution stored in the file (0: none).
force: replace a read-only file.)");
  m.def(
      "_vectorize_defaults",
      [] {
        py::dict d;
        const VectorizeOptions v;
        for (const VectorizeKeyword& k : vectorize_keywords()) d[k.name] = k.get(v);
        d["background"] = py::make_tuple(1.0, 1.0, 1.0);
        return d;
      },
      "vectorize()'s keywords and their defaults (for the stub test).");
  m.def(
      "_error_code_names",
      [] {
        py::dict d;
        for (int c = 0; c <= int(ErrorCode::Memory); ++c) d[py::int_(c)] = error_code_name(ErrorCode(c));
        return d;
      },
      "The library's ErrorCode values and names (for the exception test).");
}
