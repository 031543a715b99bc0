// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> FramePattern::parse (frame-name patterns such as
// frames/%04d.png). Every success must name frames consistently: name(k)
// starts with head, ends with tail, and holds k's digits padded to width;
// is_frame_pattern agrees with the parse.
#include <dcurves/image/frames.h>

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string s(reinterpret_cast<const char*>(data), size);
  auto p = dcurves::FramePattern::parse(s);
  if (!p) return 0;
  if (!dcurves::is_frame_pattern(s)) std::abort();
  for (long k : {0L, 7L, 123456L}) {
    const std::string n = p->name(k), digits = std::to_string(k);
    if (n.size() < p->head.size() + p->tail.size() + digits.size()) std::abort();
    if (n.compare(0, p->head.size(), p->head) != 0) std::abort();
    if (n.compare(n.size() - p->tail.size(), p->tail.size(), p->tail) != 0) std::abort();
    const std::string mid = n.substr(p->head.size(), n.size() - p->head.size() - p->tail.size());
    if (mid.size() != std::max<std::size_t>(digits.size(), std::size_t(p->width))) std::abort();
    if (mid.compare(mid.size() - digits.size(), digits.size(), digits) != 0) std::abort();
  }
  return 0;
}
