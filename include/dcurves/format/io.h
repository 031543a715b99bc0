// SPDX-License-Identifier: GPL-3.0-or-later
// File helpers shared by every reader and writer: bounded reads and atomic
// writes (temporary file in the destination folder, fsync, rename), so a
// failed command never leaves a half-written output.
#pragma once

#include <dcurves/export.h>
#include <dcurves/format/document.h>
#include <dcurves/core/file.h>
#include <dcurves/core/result.h>

#include <cstddef>
#include <string>
#include <string_view>

namespace dcurves {

// read_file(), write_file_atomic(), AtomicFile, FileWriteOptions, check_output_path()
// and the temporary-file register are in <dcurves/core/file.h>.

// Format chosen by file extension: ".svg" (dcurves SVG) or ".xml" (2008).
enum class FileFormat { Unknown, Svg, Orzan2008 };
DCURVES_API FileFormat format_from_extension(const std::string& path);

// Reads a document in either format (by extension; content sniffed when the
// extension is unknown).
DCURVES_API Result<Document> load_document(const std::string& path, const Limits& limits = {});
DCURVES_API Status save_document(const Document& doc, const std::string& path,
                                 const FileWriteOptions& options = {});

}  // namespace dcurves
