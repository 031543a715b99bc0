// SPDX-License-Identifier: GPL-3.0-or-later
// Bounded reads, atomic writes, and format dispatch by extension.
#include <dcurves/format/io.h>
#include <dcurves/format/orzan2008.h>
#include <dcurves/format/svg.h>

#include "readers.h"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fcntl.h>
#include <mutex>
#include <sys/stat.h>
#include <random>
#include <unistd.h>
#include <utility>

namespace dcurves {

namespace fs = std::filesystem;

FileFormat format_from_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".svg") return FileFormat::Svg;
  if (ext == ".xml") return FileFormat::Orzan2008;
  return FileFormat::Unknown;
}

Result<Document> load_document(const std::string& path, const Limits& limits) {
  auto text = read_file(path, limits.max_file_bytes);
  if (!text) return text.error();
  FileFormat fmt = format_from_extension(path);
  if (fmt == FileFormat::Unknown) {
    // Sniff: the 2008 format's root element is <curve_set>.
    const std::string& t = *text;
    fmt = t.find("<curve_set") != std::string::npos && t.find("<svg") == std::string::npos
              ? FileFormat::Orzan2008
              : FileFormat::Svg;
  }
  if (fmt == FileFormat::Orzan2008) {
    Orzan2008ReadOptions o;
    o.limits = limits;
    o.source_name = path;
    return detail::read_orzan2008_owned(std::move(*text), o);
  }
  SvgReadOptions o;
  o.limits = limits;
  o.source_name = path;
  return read_svg(*text, o);
}

Status save_document(const Document& doc, const std::string& path, const FileWriteOptions& o) {
  switch (format_from_extension(path)) {
    case FileFormat::Svg: return write_file_atomic(path, write_svg(doc), o);
    case FileFormat::Orzan2008: return write_file_atomic(path, write_orzan2008(doc), o);
    case FileFormat::Unknown: break;
  }
  return make_error(ErrorCode::Argument,
                    "unknown output format (use .svg or .xml): " + fs::path(path).extension().string(),
                    path);
}

}  // namespace dcurves
