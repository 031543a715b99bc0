// SPDX-License-Identifier: GPL-3.0-or-later
// Reader entry points that take over the caller's text (private to format/):
// the text is parsed in place, saving pugixml's copy of it.
#pragma once

#include <dcurves/format/orzan2008.h>

#include <string>

namespace dcurves::detail {

Result<Document> read_orzan2008_owned(std::string text, const Orzan2008ReadOptions& opt);

}  // namespace dcurves::detail
