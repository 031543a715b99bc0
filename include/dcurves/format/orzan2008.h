// SPDX-License-Identifier: GPL-3.0-or-later
// Importer and exporter for the XML format of the 2008 diffusion-curves
// prototype (<curve_set>). Quirks handled (see spec/format.md, "2008 format"):
// attribute x is the row and y the column; attribute B holds red and R blue;
// positions are globalID = 10 x (segment + t), unsorted, duplicated or out of
// range (sorted, then clamped; normalised by the largest id when that is far
// above 10 x segments); a closed curve repeats its first point.
// Imported curves get ids "c<index>" from their order in the file.
#pragma once

#include <dcurves/export.h>
#include <dcurves/format/document.h>
#include <dcurves/core/result.h>

#include <string>
#include <string_view>

namespace dcurves {

struct Orzan2008ReadOptions {
  Limits limits{};
  std::string source_name = "<memory>";
};

DCURVES_API Result<Document> read_orzan2008(std::string_view text,
                                            const Orzan2008ReadOptions& opt = {});
DCURVES_API Result<Document> read_orzan2008_file(const std::string& path,
                                                 Orzan2008ReadOptions opt = {});

// Colours are rounded to 8 bits, positions converted back to globalID.
DCURVES_API std::string write_orzan2008(const Document& doc);
DCURVES_API Status write_orzan2008_file(const Document& doc, const std::string& path);

}  // namespace dcurves
