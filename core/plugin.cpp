// SPDX-License-Identifier: GPL-3.0-or-later
// Plugin loading (include/dcurves/core/plugin.h).
#include <dcurves/core/plugin.h>

#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <filesystem>
#include <map>
#include <mutex>

#ifndef DCURVES_VERSION
#define DCURVES_VERSION "unknown"
#endif
#ifndef DCURVES_PLUGIN_INSTALL_DIR
#define DCURVES_PLUGIN_INSTALL_DIR ""
#endif
#ifndef DCURVES_PLUGIN_BUILD_DIR
#define DCURVES_PLUGIN_BUILD_DIR ""
#endif
#ifndef DCURVES_MULTIARCH
#define DCURVES_MULTIARCH ""
#endif

namespace dcurves {

namespace fs = std::filesystem;

const char* plugin_abi() { return DCURVES_VERSION "/" DCURVES_PLUGIN_ABI_REVISION; }

std::vector<std::string> plugin_search_path() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("DCURVES_PLUGIN_PATH"); env && *env) {
    std::string s = env;
    std::size_t a = 0;
    while (a <= s.size()) {
      std::size_t b = s.find(':', a);
      if (b == std::string::npos) b = s.size();
      if (b > a) dirs.push_back(s.substr(a, b - a));
      a = b + 1;
    }
    return dirs;
  }
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&plugin_search_path), &info) && info.dli_fname) {
    std::error_code ec;
    fs::path self = fs::canonical(fs::path(info.dli_fname), ec);
    if (!ec) {
      const fs::path d = self.parent_path();
      dirs.push_back(d.string());
      dirs.push_back((d / "dcurves").string());
      dirs.push_back((d / ".." / "lib" / "dcurves").lexically_normal().string());
      if (*DCURVES_MULTIARCH)
        dirs.push_back((d / ".." / "lib" / DCURVES_MULTIARCH / "dcurves").lexically_normal().string());
    }
  }
  if (*DCURVES_PLUGIN_INSTALL_DIR) dirs.push_back(DCURVES_PLUGIN_INSTALL_DIR);
  if (*DCURVES_PLUGIN_BUILD_DIR) dirs.push_back(DCURVES_PLUGIN_BUILD_DIR);
  return dirs;
}

std::string find_plugin(const std::string& name) {
  const std::string file = "dcurves-" + name + ".so";
  for (const std::string& d : plugin_search_path()) {
    std::error_code ec;
    if (fs::is_regular_file(fs::path(d) / file, ec)) return (fs::path(d) / file).string();
  }
  return {};
}

Result<void*> load_plugin(const PluginInfo& p) {
  static std::mutex mutex;
  static std::map<std::string, void*> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = loaded.find(p.name); it != loaded.end()) return it->second;
  const std::string file = "dcurves-" + p.name + ".so";
  std::string tried, last_error;
  for (const std::string& d : plugin_search_path()) {
    const fs::path f = fs::path(d) / file;
    std::error_code ec;
    if (!fs::is_regular_file(f, ec)) continue;
    void* h = ::dlopen(f.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      const char* e = ::dlerror();
      last_error = f.string() + ": " + (e ? e : "dlopen failed");
      continue;
    }
    using AbiFn = const char* (*)();
    auto abi = reinterpret_cast<AbiFn>(::dlsym(h, "dcurves_plugin_abi"));
    if (!abi || std::strcmp(abi(), plugin_abi()) != 0) {
      last_error = f.string() + ": built for another dcurves version (" +
                   (abi ? abi() : "no ABI tag") + ", this is " + plugin_abi() + ")";
      ::dlclose(h);
      continue;
    }
    loaded[p.name] = h;
    return h;
  }
  std::string msg = "the " + p.name + " plugin (" + file + ") is not available";
  if (!last_error.empty()) msg += ": " + last_error;
  else msg += " (searched: " + [&] {
    std::string s;
    for (const std::string& d : plugin_search_path()) s += (s.empty() ? "" : ", ") + d;
    return s.empty() ? std::string("nothing") : s;
  }() + ")";
  if (!p.package.empty()) msg += "; install " + p.package;
  return make_error(ErrorCode::Unsupported, msg);
}

Result<void*> plugin_symbol(void* handle, const char* symbol, const PluginInfo& p) {
  void* s = ::dlsym(handle, symbol);
  if (!s)
    return make_error(ErrorCode::Internal,
                      "the " + p.name + " plugin has no entry point '" + symbol + "'");
  return s;
}

}  // namespace dcurves
