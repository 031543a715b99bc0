// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: bytes -> gunzip (the .svgz reader's first stage, 1 MiB
// limit). When the bytes inflate, gzip of the text must inflate back to it.
#include <dcurves/format/io.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace dcurves;
  auto text = gunzip(std::string_view(reinterpret_cast<const char*>(data), size), std::size_t(1) << 20, "input");
  if (!text) {
    if (text.error().code != ErrorCode::Invalid && text.error().code != ErrorCode::Limit) {
      std::fprintf(stderr, "unexpected error: %s\n", text.error().to_string().c_str());
      std::abort();
    }
    return 0;
  }
  auto again = gunzip(gzip(*text), std::size_t(1) << 20, "again");
  if (!again || *again != *text) {
    std::fprintf(stderr, "gzip of the inflated text does not inflate back to it\n");
    std::abort();
  }
  return 0;
}
