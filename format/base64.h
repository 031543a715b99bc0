// SPDX-License-Identifier: GPL-3.0-or-later
// Base64 (RFC 4648, standard alphabet) for embedded previews (private header).
#pragma once

#include <dcurves/export.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace dcurves::detail {

// Canonical encoding with '=' padding, no line breaks.
DCURVES_TEST_API std::string base64_encode(std::span<const std::uint8_t> bytes);
// Decodes s, skipping XML whitespace anywhere. Padding is optional but, when
// present, must complete the last quantum. nullopt on any other character,
// on a dangling single character, or on '=' before the end.
DCURVES_TEST_API std::optional<std::vector<std::uint8_t>> base64_decode(std::string_view s);

}  // namespace dcurves::detail
