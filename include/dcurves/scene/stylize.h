// SPDX-License-Identifier: GPL-3.0-or-later
// Coherent stylization of 3D scenes with dynamic solid textures (thesis Part
// III ch. 5 §3): each frame is rasterized to a G-buffer (gbuffer.h), shaded,
// and styled with textures carved in the objects (the infinite zoom of
// solid.h), so the marks follow the objects and keep their screen size.
//
// Shading: Lambert with the camera's default light (gbuffer.h), tone
// t = ambient + (1 − ambient)·max(0, n·l). Colours are sRGB-encoded; the shaded
// colour is encode(decode(colour)·t).
//  lambert:    the shaded colour.
//  toon:       t quantised to `tones` levels (level m of M: (m + ½)/M).
//  watercolor: the shaded colour darkened and lightened by the pigment
//              density of ch. 4 §1, C' = C·(1 − (1 − C)·(d − 1)) with
//              d − 1 = pigment·D(p, z) + paper·P(x, y) clamped to [−1, 1]: D the
//              dynamic texture (standardised), P the paper grain fixed on the
//              screen (dcurves::paper_texture). The background is the paper (white).
//  binary:     ink where F(D) > t^gamma (F: the texture's equaliser, so a
//              tone t inks about a fraction 1 − t; gamma 1), paper elsewhere.
//  collage:    toon tones of t + wobble·D_w(p, z) (D_w: a low-frequency
//              dynamic noise, so tone boundaries wobble and stay on the
//              object), each tone a strip of its own paper: colour
//              colour·(m + ½)/M, its own dynamic texture at strength
//              `pigment`; a white border of `border` pixels where the
//              (object, tone) label changes.
#pragma once

#include <dcurves/core/image.h>
#include <dcurves/core/result.h>
#include <dcurves/export.h>
#include <dcurves/scene/gbuffer.h>
#include <dcurves/scene/scene.h>
#include <dcurves/scene/solid.h>

#include <glm/vec3.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dcurves::scene {

enum class Style { Lambert, Toon, Watercolor, Binary, Collage };

// "lambert", "toon", "watercolor", "binary", "collage"; Argument error otherwise.
DCURVES_API Result<Style> parse_style(const std::string& name);
DCURVES_API const char* style_name(Style style);

// The options of one object's style; an object's ObjectStyle overrides
// style, texture, texture_scale and color.
struct StyleOptions {
  Style style = Style::Watercolor;
  // "noise" (default for watercolor, collage), "hatching" (default for
  // binary), "stipple", "checker", or a volume pattern (read_solid_texture).
  std::string texture;
  // σ: texture periods per object radius (the radius of the object's
  // object-space bounding sphere); the coarsest octave. 0: the style's
  // default, 2 (watercolor, collage) or 6 (binary: finer strokes).
  float texture_scale = 0.0f;
  Mapping mapping = Mapping::InfiniteZoom;
  // Mapping::Fixed keeps the zoom cycle of this camera depth (in object
  // radii, as the zoom measures it) at every depth; 0: depth 1 (k = 0, s = 0).
  float fixed_depth = 0.0f;
  glm::vec3 color{0.56f, 0.68f, 0.86f};  // sRGB
  float ambient = 0.15f;
  float pigment = 0.3f;  // watercolor, collage: strength of D
  float paper = 0.15f;   // watercolor: strength of the paper grain
  int tones = 3;         // toon, collage
  float wobble = 0.08f;  // collage: amplitude of the tone wobble
  float border = 1.5f;   // collage: white border, pixels
  glm::vec3 ink{0.08f, 0.08f, 0.1f};        // binary
  glm::vec3 background{1.0f, 1.0f, 1.0f};   // the paper
};

struct StylizeOptions {
  StyleOptions style;
  RasterOptions raster;
  std::uint64_t seed = 1;
  float paper_scale = 1.0f;  // paper grain: texels per pixel⁻¹ (1: one texel per pixel)
  int threads = 0;           // 0: default_threads()
};

struct StylizeStats {
  double raster_ms = 0, shade_ms = 0;  // wall time of the two stages of the last frame
  RasterStats raster;
};

// Renders frames of one scene with reused buffers and textures (a texture
// is made or read once per name). Errors: those of the rasterizer, of a
// texture file, Argument (a bad option or object style: unknown style,
// texture_scale < 0, tones outside [2, 16]).
class DCURVES_API Stylizer {
 public:
  explicit Stylizer(StylizeOptions options = {});
  ~Stylizer();
  Stylizer(Stylizer&&) noexcept;
  Stylizer& operator=(Stylizer&&) noexcept;

  Status render(const Scene& scene, const Camera& camera, int width, int height, Image& out);
  // The G-buffer of the last frame.
  const GBuffer& gbuffer() const;
  const StylizeStats& stats() const;

  // The dynamic texture value D of each pixel of the last frame's G-buffer
  // (0 where no object), for measures: the style's texture of each object.
  // variance (if given): per pixel, the variance of D over all texture
  // points at that pixel's zoom weights (a table over s of 65 values, each
  // from 4096 random points), so measures need not estimate it from the
  // few periods a small object shows.
  Status texture_image(const Scene& scene, std::vector<float>& out, std::vector<float>* variance = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot.
DCURVES_API Result<Image> stylize(const Scene& scene, const Camera& camera, int width, int height,
                                  const StylizeOptions& options = {});

}  // namespace dcurves::scene
