// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> parse_scene (spec/scene.md) with a folder that
// holds no mesh, so only the parser runs: a line that parses ends in the
// mesh's Io error (or Unsupported for another extension), at that line.
// Every error must be a value with a message; no success is possible.
#include <dcurves/scene/scene.h>

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace dcurves;
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Without '/' every PATH lies in the missing folder (no absolute path, no
  // "..": nothing on this machine can be read).
  if (text.find('/') != std::string::npos) return 0;
  auto r = scene::parse_scene(text, "/nonexistent-dcurves-fuzz", "fuzz");
  if (r) std::abort();
  const Error& e = r.error();
  if (e.code == ErrorCode::Ok || e.message.empty() || e.file != "fuzz") std::abort();
  if ((e.code == ErrorCode::Io || e.code == ErrorCode::Unsupported) && !(e.line > 0)) std::abort();
  return 0;
}
