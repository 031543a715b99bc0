// SPDX-License-Identifier: GPL-3.0-or-later
// The vision plugin (dcurves-vision.so): the commands built on OpenCV's photo
// and video analysis, run by the dcurves executable through dcurves_vision_main().
#include <dcurves/core/plugin.h>

#include "commands.h"
#include "examples.h"
#include "vision_commands.h"

#include <dcurves/vectorize/vision_plugin.h>

#include <opencv2/core/utils/logger.hpp>

#include <cstdlib>

DCURVES_DEFINE_PLUGIN_ABI()

// The plugin holds its own copy of the static libraries: run_guarded()
// installs the signal handlers of this copy's temporary-file register.
extern "C" __attribute__((visibility("default"))) int dcurves_vision_main(int argc, char** argv) {
  // OpenCV's own log lines (a backend that fails on a file that is not a
  // video prints a dozen) would bury the command's one-line message; the
  // CLI owns its process, so it may. $OPENCV_LOG_LEVEL still wins.
  if (!std::getenv("OPENCV_LOG_LEVEL")) cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  return dcurves::cli::run_guarded([&]() -> int {
    CLI::App app{"dcurves", "dcurves"};
    app.require_subcommand(1);
    int status = 0;
    dcurves::cli::add_vectorize(app, status);
    dcurves::cli::add_sample_colors(app, status);
    dcurves::cli::add_abstract(app, status);
    dcurves::cli::add_simplify_video(app, status);
    dcurves::cli::add_watercolor(app, status);
#ifdef DCURVES_HAVE_scene
    dcurves::cli::add_stylize3d(app, status);
#endif
    dcurves::cli::add_intrinsic(app, status);
    dcurves::cli::add_relight(app, status);
    dcurves::cli::add_examples(app);
    return dcurves::cli::parse_and_run(app, argc, argv, status);
  });
}

extern "C" __attribute__((visibility("default"))) void dcurves_vision_vectorize(
    const dcurves::Image& image, const dcurves::VectorizeOptions& options,
    std::optional<dcurves::Result<dcurves::Document>>& out) {
  out.emplace(dcurves::vectorize(image, options));
}
