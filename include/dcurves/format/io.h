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
#include <vector>

namespace dcurves {

// read_file(), write_file_atomic(), AtomicFile, FileWriteOptions, check_output_path()
// and the temporary-file register are in <dcurves/core/file.h>.

// Format chosen by file extension: ".svg" or ".svgz" (dcurves SVG; .svgz
// gzip-compressed) or ".xml" (2008).
enum class FileFormat { Unknown, Svg, Orzan2008 };
DCURVES_API FileFormat format_from_extension(const std::string& path);
// True for a ".svgz" name (any case): document writers gzip the text.
DCURVES_API bool is_svgz_path(const std::string& path);

// A document file's text: read_file(), then, when it starts with the gzip
// magic (1f 8b; .svgz, or any gzip file), inflated (concatenated members
// too). Limit when the file or the inflated text exceeds max_bytes; Invalid
// for a corrupt or truncated gzip stream.
DCURVES_API Result<std::string> read_document_text(const std::string& path,
                                                   std::size_t max_bytes = kDefaultMaxFileBytes);
// gunzip of a gzip stream held in memory (the same limits and errors);
// `what` names it in errors.
DCURVES_API Result<std::string> gunzip(std::string_view data, std::size_t max_bytes, const std::string& what);
// gzip of `text` (RFC 1952, zlib level 9, no name, mtime 0: the same bytes
// for the same text).
DCURVES_API std::string gzip(std::string_view text);
// The format module's libraries, e.g. "pugixml 1.13, zlib 1.2.13". For
// --version.
DCURVES_API std::string format_library_versions();

// write_file_atomic() of a document's text, gzipped when is_svgz_path(path).
DCURVES_API Status write_document_text(const std::string& path, std::string_view text,
                                       const FileWriteOptions& options = {});

struct ReadWarning;  // <dcurves/format/svg.h>

// Reads a document in either format (by extension; content sniffed when the
// extension is unknown). The SVG reader's warnings (spec §5.6) are appended
// to `warnings` when it is set.
DCURVES_API Result<Document> load_document(const std::string& path, const Limits& limits = {},
                                           std::vector<ReadWarning>* warnings = nullptr);
// The same from a document's bytes in memory (gzip-compressed too, as
// read_document_text() inflates a file): `format` Unknown sniffs the content
// as load_document() does for an unknown extension; `source_name` names it
// in errors. Limit when the bytes or the inflated text exceed
// limits.max_file_bytes.
DCURVES_API Result<Document> parse_document(std::string text, FileFormat format = FileFormat::Unknown,
                                            const std::string& source_name = "<memory>",
                                            const Limits& limits = {},
                                            std::vector<ReadWarning>* warnings = nullptr);
DCURVES_API Status save_document(const Document& doc, const std::string& path,
                                 const FileWriteOptions& options = {});

}  // namespace dcurves
