// SPDX-License-Identifier: GPL-3.0-or-later
// Optional parts loaded on first use (dlopen): the OpenImageIO image formats,
// OpenCV video and the photo-analysis commands. A process pays for a heavy
// library only when it uses it; where a plugin is missing, only what needs it
// fails, with an error that names the plugin and the Debian package to install.
//
// A plugin is a shared object "dcurves-NAME.so" that exports
// `const char* dcurves_plugin_abi(void)` (which must return DCURVES_PLUGIN_ABI:
// plugins are built with the library and not mixed across versions) and the
// entry points its user looks up. Search order: the folders of
// $DCURVES_PLUGIN_PATH (colon-separated; when set, nothing else), then beside
// the binary that holds this code (F/, F/dcurves/, F/../lib/dcurves/,
// F/../lib/<multiarch>/dcurves/), then the installed plugin folder, then the
// build tree's plugin folder.
#pragma once

#include <dcurves/core/result.h>
#include <dcurves/export.h>

#include <string>
#include <vector>

namespace dcurves {

// The ABI tag of this build: version and plugin interface revision.
DCURVES_API const char* plugin_abi();

struct PluginInfo {
  std::string name;     // "oiio", "videoio", "vision"
  std::string package;  // what to install where it is missing (message only)
};

// The handle of plugin `info.name` (loaded once, never unloaded), or Unsupported
// naming what is missing. Thread-safe.
DCURVES_API Result<void*> load_plugin(const PluginInfo& info);
// A symbol of a loaded plugin, or Internal.
DCURVES_API Result<void*> plugin_symbol(void* handle, const char* symbol, const PluginInfo& info);
// The folders searched, in order (for --version and error messages).
DCURVES_API std::vector<std::string> plugin_search_path();
// The file load_plugin() would try first for `name` ("dcurves-NAME.so" in
// the first folder that has one), or "" where there is none. Loads nothing.
DCURVES_API std::string find_plugin(const std::string& name);

}  // namespace dcurves

// Defined by every plugin (extern "C").
#define DCURVES_PLUGIN_ABI_REVISION "3"  // 2: ImageWriteOptions::dpi; 3: the videoio reader

// In one source file of each plugin: its ABI tag.
#define DCURVES_DEFINE_PLUGIN_ABI()                                                  \
  extern "C" __attribute__((visibility("default"))) const char* dcurves_plugin_abi() { \
    return ::dcurves::plugin_abi();                                                    \
  }
