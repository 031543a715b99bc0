// SPDX-License-Identifier: GPL-3.0-or-later
// dcurves stylize-3d: coherent stylization of 3D scenes with dynamic solid
// textures (thesis Part III ch. 5; include/dcurves/scene/stylize.h).
#include "color_option.h"
#include "commands.h"
#include "files.h"
#include "vision_commands.h"

#include <dcurves/core/file.h>
#include <dcurves/image/frames.h>
#include <dcurves/image/image_io.h>
#include <dcurves/scene/stylize.h>

#include <glm/geometric.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

namespace dcurves::cli {

namespace {

// A float option's default as written (0.3, not 0.30000001192092896).
std::string num(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", double(v));
  return b;
}

bool is_mesh_name(const std::string& path) {
  const std::string e = lower_extension(path);
  return e == ".ply" || e == ".obj" || e == ".off";
}

}  // namespace

void add_stylize3d(CLI::App& app, int& status) {
  struct Opts {
    std::vector<std::string> inputs;
    std::string out, style = "watercolor", camera = "orbit", texture, mapping = "zoom", color;
    scene::StylizeOptions s;
    int frames = 60, width = 960, height = 720;
    double fps = 25;
    bool verbose = false, quiet = false, force = false;
    int threads = 0, quality = ImageWriteOptions{}.quality;
    ProgressMode progress = ProgressMode::Auto;
  };
  auto o = std::make_shared<Opts>();
  const scene::StyleOptions d;
  CLI::App* sub = app.add_subcommand("stylize-3d", kStylize3dHelp);
  sub->add_option("inputs", o->inputs,
                  "Meshes (.ply ASCII or binary, .obj, .off), each an object where it is, or one\n"
                  "scene file (spec/scene.md: meshes with transforms and per-object styles)")
      ->required();
  sub->add_option("-o,--output", o->out,
                  "Output video (.mp4: mp4v, .avi: MJPG), frame pattern (frames/%04d.png, numbered\n"
                  "from 0; any image format), or one image for one frame; nothing is in place until\n"
                  "every frame is written")
      ->required();
  sub->add_option("--style", o->style,
                  "watercolor (pigment density carved in the objects, paper grain on the screen; the\n"
                  "default), binary (hatching or stippling: the texture cut at the tone), collage (toon\n"
                  "tones as paper strips, a texture each, white borders), or the untextured lambert\n"
                  "and toon; a scene file's objects may set their own")
      ->check(CLI::IsMember({"watercolor", "binary", "collage", "lambert", "toon"}));
  sub->add_option("--camera", o->camera,
                  "orbit (one turn around the scene, the default), dolly (from 8x the framing distance\n"
                  "to it), or a camera path file (spec/scene.md: keyframed poses)");
  sub->add_option("--frames", o->frames, "Frames of a built-in camera path (default 60)")->check(range(1, 1e6));
  sub->add_option("--width", o->width, "Output width in pixels (default 960)")->check(range(1, 32768));
  sub->add_option("--height", o->height, "Output height in pixels (default 720)")->check(range(1, 32768));
  sub->add_option("--texture", o->texture,
                  "The solid texture: noise (Perlin gradient noise; default of watercolor and collage),\n"
                  "hatching (default of binary), stipple, checker, or a volume: a frame pattern of N\n"
                  "square NxN slices (vol/%03d.png), N a power of two, 4-512");
  sub->add_option("--texture-scale", o->s.style.texture_scale,
                  "Texture periods per object radius: the coarsest octave's size (default 2; binary 6)")
      ->check(positive(1e6));
  sub->add_option("--mapping", o->mapping,
                  "zoom: the infinite zoom, marks keep their size on screen at any depth (the\n"
                  "default); fixed: a standard solid texture, for comparison")
      ->check(CLI::IsMember({"zoom", "fixed"}));
  sub->add_option("--color", o->color, "The objects' base colour (SVG colour syntax; default #8faddb)");
  sub->add_option("--pigment-strength", o->s.style.pigment,
                  "watercolor, collage: the texture's strength in the pigment density, 0-10 (default " +
                      num(d.pigment) + ")")
      ->check(range(0, 10));
  sub->add_option("--paper-strength", o->s.style.paper,
                  "watercolor: the paper grain's strength, 0-10 (default " + num(d.paper) + ")")
      ->check(range(0, 10));
  sub->add_option("--tones", o->s.style.tones, "toon, collage: shading tones, 2-16 (default 3)")->check(range(2, 16));
  sub->add_option("--seed", o->s.seed, "Seed of the generated textures (default 1)");
  sub->add_option("--fps", o->fps, "Frame rate of a video output (default 25)")->check(range(1e-3, 1000.0));
  add_threads_option(sub, o->threads, "-j,--threads");
  sub->add_flag("-v,--verbose", o->verbose,
                "Print the scene (objects, triangles), size and the time per frame of each stage to stderr");
  sub->add_flag("-q,--quiet", o->quiet, "No progress display");
  add_progress_option(sub, o->progress);
  add_quality_option(sub, o->quality);
  add_force_flag(sub, o->force);
  sub->callback([o, sub, &status] {
    auto fail = [&status](const Error& e) { status = report("stylize-3d", e); };
    const auto start = std::chrono::steady_clock::now();
    const std::string out = o->out;
    if (out == "-")
      return fail(make_error(ErrorCode::Argument, "standard output (-) is not supported: give a video or a frame pattern"));
    const bool scene_file = o->inputs.size() == 1 && !is_mesh_name(o->inputs[0]);
    std::vector<std::string> also(o->inputs.begin() + 1, o->inputs.end());
    const bool path_file = o->camera != "orbit" && o->camera != "dolly";
    if (path_file) also.push_back(o->camera);
    // One frame may go to a single image; more need a pattern or a video.
    const std::string out_ext = lower_extension(out);
    const bool single = !is_frame_pattern(out) && out_ext != ".mp4" && out_ext != ".avi";
    if (single) {
      std::vector<std::string> inputs = o->inputs;
      inputs.insert(inputs.end(), also.begin(), also.end());
      if (Status st = check_output(out, o->force, inputs); !st) return fail(st.error());
    } else if (Status st = check_video_names(o->inputs[0], out, o->force, also); !st) {
      return fail(st.error());
    }

    scene::Scene sc;
    if (scene_file) {
      auto s = scene::read_scene(o->inputs[0]);
      if (!s) return fail(s.error());
      sc = std::move(*s);
    } else {
      for (const std::string& in : o->inputs) {
        auto m = scene::read_mesh(in);
        if (!m) return fail(m.error());
        scene::Object obj;
        obj.mesh = std::move(*m);
        obj.name = in;
        sc.objects.push_back(std::move(obj));
      }
    }
    scene::StylizeOptions so = o->s;
    so.style.style = *scene::parse_style(o->style);
    so.style.texture = o->texture;
    so.style.mapping = o->mapping == "fixed" ? scene::Mapping::Fixed : scene::Mapping::InfiniteZoom;
    if (!o->color.empty()) {
      auto c = parse_background(o->color);
      if (!c) return fail(make_error(ErrorCode::Argument, "--color: " + c.error().message));
      so.style.color = glm::vec3(*c);
    }
    so.threads = clamp_threads(o->threads, o->verbose, "stylize-3d");
    const scene::Box box = scene::bounds(sc);
    scene::CameraPath path;
    long frames = o->frames;
    if (o->camera == "orbit") {
      path = scene::orbit_path(box, o->frames);
    } else if (o->camera == "dolly") {
      path = scene::dolly_path(box, o->frames);
    } else {
      auto p = scene::read_camera_path(o->camera);
      if (!p) return fail(p.error());
      path = std::move(*p);
      if (!sub->count("--frames")) frames = long(std::floor(path.keys.back().time - path.keys.front().time)) + 1;
    }
    const double t0 = path.keys.empty() ? 0.0 : path.keys.front().time;
    if (o->verbose) {
      std::size_t tris = 0;
      for (const auto& ob : sc.objects) tris += ob.mesh.triangles.size();
      std::fprintf(stderr, "stylize-3d: %zu objects, %zu triangles; %ld frames %dx%d px, style %s (where an object sets none), %s camera\n",
                   sc.objects.size(), tris, frames, o->width, o->height, o->style.c_str(), o->camera.c_str());
    }
    if (single && frames != 1)
      return fail(make_error(ErrorCode::Argument, std::to_string(frames) + " frames need a frame pattern "
                             "(frames/%04d.png) or a video (.mp4, .avi), not one image name", out));
    FrameWriteOptions wo;
    wo.file.force = o->force;
    wo.image.quality = o->quality;
    std::optional<FrameWriter> writer;
    if (!single) {
      auto w = FrameWriter::open(out, o->fps, o->width, o->height, wo);
      if (!w) return fail(w.error());
      writer.emplace(std::move(*w));
    }
    scene::Stylizer stylizer(so);
    ProgressReporter bar("stylize-3d", o->progress, o->verbose, o->quiet);
    bar.stage("frame", frames, "frame");
    Image img;
    double raster_ms = 0, shade_ms = 0, write_s = 0;
    for (long f = 0; f < frames; ++f) {
      const scene::Camera cam = path.at(t0 + double(f));
      if (Status st = stylizer.render(sc, cam, o->width, o->height, img); !st) {
        bar.abandon();
        return fail(st.error());
      }
      raster_ms += stylizer.stats().raster_ms;
      shade_ms += stylizer.stats().shade_ms;
      const auto w0 = std::chrono::steady_clock::now();
      ImageWriteOptions io = wo.image;
      io.force = o->force;
      if (Status st = writer ? writer->write(img) : write_image(img, out, io); !st) {
        bar.abandon();
        return fail(st.error());
      }
      write_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      bar.update(f + 1);
    }
    bar.finish();
    if (writer)
      if (Status st = writer->close(); !st) return fail(st.error());
    if (o->verbose) {
      const double n = double(std::max(1L, frames));
      std::fprintf(stderr, "stylize-3d: raster %.1f ms, shading %.1f ms, writing %.1f ms per frame; total %.2f s\n",
                   raster_ms / n, shade_ms / n, write_s * 1e3 / n,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    status = 0;
  });
}

}  // namespace dcurves::cli
