// SPDX-License-Identifier: GPL-3.0-or-later
// The examples of each command: the last section of its --help (add_examples)
// and the EXAMPLES of its man page (dcurves_docgen). One table for both.
#pragma once

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

namespace dcurves::cli {

struct Example {
  const char* command;  // the subcommand; "" for the top-level `dcurves --help`
  const char* line;     // a shell command line
  const char* what;     // what it does, one short line
};

inline constexpr Example kExamples[] = {
    {"", "dcurves render in.svg -o out.png", "Render at the canvas size"},
    {"", "dcurves vectorize photo.jpg -o photo.svg", "A photo to diffusion curves"},
    {"", "dcurves convert old.xml new.svg", "2008 prototype XML to our SVG"},
    {"", "dcurves info --json a.svg", "Canvas, counts and bounds as JSON"},

    {"info", "dcurves info drawing.svg", "Canvas, curves, segments, stops, bounds"},
    {"info", "dcurves info --json a.svg", "The same as a JSON object"},
    {"info", "dcurves info anim.svg", "An animation: one summary per keyframe"},
    {"info", "dcurves info --json *.svg > all.json", "Several files: one JSON array"},

    {"validate", "dcurves validate drawing.svg", "The first problem, with line and column"},
    {"validate", "dcurves validate old.xml && echo ok", "Exit status 0 when valid, 1 when not"},
    {"validate", "dcurves validate drawings/*.svg", "Each file; status 1 if any is invalid"},

    {"convert", "dcurves convert old.xml new.svg", "2008 prototype XML to our SVG"},
    {"convert", "dcurves convert drawing.svg -o small.svgz", "Gzipped SVG (-o, or a second name)"},
    {"convert", "dcurves convert old/*.xml -o new/", "Many files: new/NAME.svg each"},
    {"convert", "dcurves convert --preview a.svg b.svg", "Embed a PNG preview for plain SVG viewers"},
    {"convert", "dcurves convert --no-preview a.svg b.svg", "Drop the embedded preview"},
#ifdef DCURVES_HAVE_mesh
    {"convert", "dcurves convert drawing.svg drawing.pdf", "Gouraud-shaded triangle mesh, one PDF page"},
#endif

    {"keyframe", "dcurves keyframe a.svg b.svg c.svg -o anim.svg", "Keyframes at 0, 1 and 2 s"},
    {"keyframe", "dcurves keyframe --times 0,2.5 a.svg b.svg -o anim.svg", "Keyframes at 0 and 2.5 s"},
    {"keyframe", "dcurves keyframe --easing hold a.svg b.svg -o steps.svg", "Each keyframe held, no motion"},
    {"keyframe", "dcurves keyframe --fade a.svg b.svg -o anim.svgz", "Curves missing from one fade"},

    {"render", "dcurves render in.svg -o out.png", "Render at the canvas size"},
    {"render", "dcurves render -w 2048 in.svg -o big.png", "2048 px wide, the aspect ratio kept"},
    {"render", "dcurves render -z 2 --bits 16 in.svg -o out.png", "Twice the canvas size, 16-bit PNG"},
    {"render", "dcurves render -d 300 in.svg -o print.png", "300 dpi: a canvas in mm at its print size"},
    {"render", "dcurves render -b white empty.svg -o blank.png", "The colour where no curve reaches"},
    {"render", "dcurves render --bits 32 in.svg -o out.exr", "Float EXR, linear values"},
    {"render", "dcurves render -w 1024 --viewport 0,0,64,64 in.svg -o z.png", "A 64 px corner, enlarged"},
    {"render", "dcurves render samples/*.svg -o out/", "Many files: out/NAME.png each"},
    {"render", "dcurves render --jobs 4 samples/*.svg -o 'out/{name}.jpg'", "Four at a time, named by a pattern"},
    {"render", "cat in.svg | dcurves render - --format png -o - > out.png", "From stdin to stdout"},
    {"render", "dcurves render in.svg --update-preview", "Refresh the embedded preview in place"},
    {"render", "dcurves render -w 32768 in.svg -o poster.tif", "1 Gpx, tile by tile, in bounded memory"},
    {"render", "dcurves render -w 16384 in.svg -o poster.dzi", "A Deep Zoom pyramid for web viewers"},
    {"render", "dcurves render -w 8192 --tiles 4,4 --tile 1,2 in.svg -o t_1_2.png", "One tile of 16"},

    {"plan", "dcurves plan -w 8192 in.svg -o in.plan", "The tiles' shared coarse solve"},
    {"plan", "dcurves render -w 8192 --plan in.plan --tiles 4,4 --tile 0,0 in.svg -o t.png",
     "A tile that reads it"},

    {"animate", "dcurves animate anim.svg -o frames/%04d.png", "One PNG per frame, 24 frames a second"},
    {"animate", "dcurves animate --fps 30 -w 1280 anim.svg -o clip.mp4", "A video, 1280 px wide"},
    {"animate", "dcurves animate --cold -v anim.svg -o frames/%04d.png", "Without warm starts, with timings"},

    {"vectorize", "dcurves vectorize photo.jpg -o photo.svg", "Full detail"},
    {"vectorize", "dcurves vectorize --min-lifetime 8 photo.jpg -o simple.svg", "Drop short-lived (detail) curves"},
    {"vectorize", "dcurves vectorize --preview photo.jpg -o photo.svg", "Embed a preview for plain SVG viewers"},
    {"vectorize", "dcurves vectorize -v --threads 4 photo.jpg -o photo.svg", "Stage times on stderr, 4 threads"},
    {"vectorize", "dcurves vectorize -b black logo.png -o logo.svg", "Transparent pixels seen as black"},
    {"vectorize", "dcurves vectorize -j 2 photos/*.jpg -o svg/", "Many photos, two at a time"},

    {"sample-colors", "dcurves sample-colors t.svg photo.jpg -o out.svg", "t.svg's curves, the photo's colours"},
    {"sample-colors", "dcurves sample-colors --keep-blur t.svg photo.jpg -o out.svg", "The same, t.svg's blur kept"},

    {"abstract", "dcurves abstract --level 10 photo.jpg -o simple.png", "Keep edges living 10 scales or more"},
    {"abstract", "dcurves abstract --mode shape photo.jpg -o shapes.png", "Round big shapes, keep fine ones"},
    {"abstract", "dcurves abstract --mode lines photo.jpg -o lines.svg", "A line drawing"},
    {"abstract", "dcurves abstract --mask m.png --level 10 photo.jpg -o a.png", "Detail kept where m.png is white"},

    {"simplify-video", "dcurves simplify-video clip.mp4 -o simple.mp4", "Remove details under 7 px, 9-frame element"},
    {"simplify-video", "dcurves simplify-video --size 11 -v in/%04d.png -o out/%04d.png", "Frames in and out, with timings"},
    {"simplify-video", "dcurves simplify-video --frames 1 clip.avi -o flat.avi", "Each frame alone, for comparison"},

    {"watercolor", "dcurves watercolor clip.mp4 -o paint.mp4", "Pigment advected along the optical flow"},
    {"watercolor", "dcurves watercolor --simplify clip.mp4 -o abstract.mp4", "Abstracted video, advected pigment (Fig. 6.4)"},
    {"watercolor", "dcurves watercolor -w 640 anim.svg -o frames/%04d.png", "An animation, its curves' exact motion"},
    {"watercolor", "dcurves watercolor --pigment scan.jpg --tau 10 in.avi -o out.avi", "A scanned texture, one period"},
    {"watercolor", "dcurves watercolor --advection shower-door in.avi -o fixed.avi", "Baseline: texture fixed on the screen"},
    {"stylize-3d", "dcurves stylize-3d bunny.ply -o bunny/%04d.png", "Watercolor along an orbit, 60 frames"},
    {"stylize-3d", "dcurves stylize-3d --camera dolly --style binary --texture stipple bunny.ply -o dolly.mp4",
     "Stippling along an 8x dolly: marks keep their size"},
    {"stylize-3d", "dcurves stylize-3d --camera path.txt --width 1280 --height 1024 room.scene -o room.mp4",
     "A scene file, a keyframed camera (spec/scene.md)"},
    {"stylize-3d", "dcurves stylize-3d --frames 1 --style collage cube.obj ball.off -o still.png", "One frame, two meshes"},

    {"intrinsic", "dcurves intrinsic photo.jpg --strokes s.svg -o refl.png --illumination illum.png",
     "Reflectance and illumination (spec/strokes.md)"},
    {"intrinsic", "dcurves intrinsic --colored photo.jpg --strokes s.svg --illumination light.exr",
     "Coloured illumination, values above 1 kept"},
    {"intrinsic", "dcurves intrinsic --window 5 -v photo.jpg --strokes s.svg -o refl.png",
     "Larger windows (textured reflectance), statistics"},
    {"intrinsic", "dcurves intrinsic --preview p.png big.jpg --strokes s.svg -o refl.png",
     "The coarse illumination first, refined per level"},
    {"relight", "dcurves relight --invert day.jpg --strokes s.svg -o night.png", "Daylight to night (Fig. 7.14)"},
    {"relight", "dcurves relight --invert --tint 1,0.6,0.3 day.jpg --strokes s.svg -o dusk.png",
     "The new light orange"},
    {"relight", "dcurves relight --gain 1.5 photo.jpg --strokes s.svg -o bright.png", "The light 1.5 times stronger"},
};

// The examples of `command` ("" for the top level), in table order.
inline std::vector<Example> examples_of(const std::string& command) {
  std::vector<Example> out;
  for (const Example& e : kExamples)
    if (command == e.command) out.push_back(e);
  return out;
}

// "Examples:\n  LINE   # WHAT\n..." (no final newline), or "" when none.
// WHAT is a shell comment, so that a line can be pasted as it is.
inline std::string examples_text(const std::string& command) {
  const std::vector<Example> ex = examples_of(command);
  if (ex.empty()) return {};
  constexpr std::size_t kMaxColumn = 60;  // longer lines put WHAT on the next line
  std::size_t column = 0;
  for (const Example& e : ex) column = std::max(column, std::min(std::strlen(e.line), kMaxColumn));
  std::string s = "Examples:";
  for (const Example& e : ex) {
    const std::size_t n = std::strlen(e.line);
    s += "\n  " + std::string(e.line);
    if (n > column) s += "\n  ", s.append(column, ' ');
    else s.append(column - n, ' ');
    s += "   # " + std::string(e.what);
  }
  return s;
}

// Ends the help of `app` (after its own footer) and of each subcommand with
// its examples. Call once the subcommands are added.
inline void add_examples(CLI::App& app) {
  if (const std::string top = examples_text(""); !top.empty())
    app.footer(app.get_footer().empty() ? top : app.get_footer() + "\n\n" + top);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    sub->footer(examples_text(sub->get_name()));
}

}  // namespace dcurves::cli
