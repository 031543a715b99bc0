// SPDX-License-Identifier: GPL-3.0-or-later
// Bounded reads, atomic writes, gzip (.svgz), and format dispatch by
// extension.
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
#include <stdexcept>
#include <utility>

#include <pugixml.hpp>
#include <zlib.h>

namespace dcurves {

namespace fs = std::filesystem;

namespace {
std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}
}  // namespace

FileFormat format_from_extension(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".svg" || ext == ".svgz") return FileFormat::Svg;
  if (ext == ".xml") return FileFormat::Orzan2008;
  return FileFormat::Unknown;
}

bool is_svgz_path(const std::string& path) { return lower_extension(path) == ".svgz"; }

Result<std::string> gunzip(std::string_view data, std::size_t max_bytes, const std::string& what) {
  z_stream z{};
  // 16 + 15: a gzip wrapper, 32 KiB window.
  if (inflateInit2(&z, 16 + 15) != Z_OK) throw std::bad_alloc();
  auto fail = [&](ErrorCode code, const std::string& why) -> Result<std::string> {
    inflateEnd(&z);
    return make_error(code, why, what);
  };
  std::string out(std::min(max_bytes, std::max<std::size_t>(4096, 4 * data.size())), '\0');
  std::size_t have = 0, left = data.size();
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  for (;;) {
    if (have == out.size()) {
      if (out.size() >= max_bytes)
        return fail(ErrorCode::Limit, "the gzip data inflates to more than " + std::to_string(max_bytes) +
                                          " bytes (the file size limit)");
      out.resize(std::min(max_bytes, 2 * out.size()));
    }
    const uInt in = uInt(std::min<std::size_t>(left, 1u << 30));
    const uInt room = uInt(std::min<std::size_t>(out.size() - have, 1u << 30));
    z.avail_in = in;
    z.next_out = reinterpret_cast<Bytef*>(out.data() + have);
    z.avail_out = room;
    const int r = inflate(&z, Z_NO_FLUSH);
    have += room - z.avail_out;
    left -= in - z.avail_in;
    if (r == Z_STREAM_END) {
      // Another member may follow (gzip a b > c); zero padding ends it.
      while (left > 0 && *z.next_in == 0) ++z.next_in, --left;
      if (left == 0) break;
      if (inflateReset(&z) != Z_OK) return fail(ErrorCode::Invalid, "corrupt gzip data");
      continue;
    }
    if (r == Z_MEM_ERROR) {
      inflateEnd(&z);
      throw std::bad_alloc();
    }
    if (r != Z_OK && r != Z_BUF_ERROR)
      return fail(ErrorCode::Invalid, std::string("corrupt gzip data (") + (z.msg ? z.msg : "zlib error") + ")");
    // No input left, room left, and the stream has not ended.
    if (left == 0 && z.avail_out > 0) return fail(ErrorCode::Invalid, "the gzip data is truncated");
  }
  inflateEnd(&z);
  out.resize(have);
  return out;
}

std::string gzip(std::string_view text) {
  z_stream z{};
  // 16 + 15: a gzip wrapper (header without name, mtime 0), 32 KiB window.
  if (deflateInit2(&z, 9, Z_DEFLATED, 16 + 15, 9, Z_DEFAULT_STRATEGY) != Z_OK) throw std::bad_alloc();
  std::string out(deflateBound(&z, uLong(text.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  // In pieces of at most 1 GiB (zlib's counts are 32-bit); the output
  // buffer holds deflateBound, so deflate never runs out of room.
  std::size_t in_left = text.size(), out_left = out.size();
  int r = Z_OK;
  while (r == Z_OK) {
    const uInt in = uInt(std::min<std::size_t>(in_left, 1u << 30));
    const uInt room = uInt(std::min<std::size_t>(out_left, 1u << 30));
    z.avail_in = in;
    z.avail_out = room;
    r = deflate(&z, in == in_left ? Z_FINISH : Z_NO_FLUSH);
    in_left -= in - z.avail_in;
    out_left -= room - z.avail_out;
  }
  deflateEnd(&z);
  if (r != Z_STREAM_END) throw std::logic_error("gzip: deflate stopped before the end (zlib " + std::to_string(r) + ")");
  out.resize(out.size() - out_left);
  return out;
}

std::string format_library_versions() {
  return "pugixml " + std::to_string(PUGIXML_VERSION / 1000) + "." + std::to_string(PUGIXML_VERSION % 1000 / 10) +
         ", zlib " + zlibVersion();
}

Result<std::string> read_document_text(const std::string& path, std::size_t max_bytes) {
  auto text = read_file(path, max_bytes);
  if (!text) return text.error();
  if (text->size() >= 2 && static_cast<unsigned char>((*text)[0]) == 0x1f &&
      static_cast<unsigned char>((*text)[1]) == 0x8b)
    return gunzip(*text, max_bytes, path);
  return text;
}

Status write_document_text(const std::string& path, std::string_view text, const FileWriteOptions& o) {
  if (is_svgz_path(path)) return write_file_atomic(path, gzip(text), o);
  return write_file_atomic(path, text, o);
}

namespace {

// A document's (inflated) text in `fmt`, Unknown sniffed.
Result<Document> parse_text(std::string text, FileFormat fmt, const std::string& name, const Limits& limits,
                            std::vector<ReadWarning>* warnings) {
  if (fmt == FileFormat::Unknown) {
    // Sniff: the 2008 format's root element is <curve_set>.
    const std::string& t = text;
    fmt = t.find("<curve_set") != std::string::npos && t.find("<svg") == std::string::npos
              ? FileFormat::Orzan2008
              : FileFormat::Svg;
  }
  if (fmt == FileFormat::Orzan2008) {
    Orzan2008ReadOptions o;
    o.limits = limits;
    o.source_name = name;
    return detail::read_orzan2008_owned(std::move(text), o);
  }
  SvgReadOptions o;
  o.limits = limits;
  o.source_name = name;
  o.warnings = warnings;
  return read_svg(text, o);
}

}  // namespace

Result<Document> load_document(const std::string& path, const Limits& limits,
                               std::vector<ReadWarning>* warnings) {
  auto text = read_document_text(path, limits.max_file_bytes);
  if (!text) return text.error();
  return parse_text(std::move(*text), format_from_extension(path), path, limits, warnings);
}

Result<Document> parse_document(std::string text, FileFormat format, const std::string& source_name,
                                const Limits& limits, std::vector<ReadWarning>* warnings) {
  if (text.size() > limits.max_file_bytes)
    return make_error(ErrorCode::Limit,
                      "document is larger than the limit of " + std::to_string(limits.max_file_bytes) + " bytes",
                      source_name);
  if (text.size() >= 2 && static_cast<unsigned char>(text[0]) == 0x1f && static_cast<unsigned char>(text[1]) == 0x8b) {
    auto inflated = gunzip(text, limits.max_file_bytes, source_name);
    if (!inflated) return inflated.error();
    text = std::move(*inflated);
  }
  return parse_text(std::move(text), format, source_name, limits, warnings);
}

Status save_document(const Document& doc, const std::string& path, const FileWriteOptions& o) {
  switch (format_from_extension(path)) {
    case FileFormat::Svg: return write_document_text(path, write_svg(doc), o);
    case FileFormat::Orzan2008: return write_document_text(path, write_orzan2008(doc), o);
    case FileFormat::Unknown: break;
  }
  return make_error(ErrorCode::Argument,
                    "unknown output format (use .svg, .svgz or .xml): " + fs::path(path).extension().string(),
                    path);
}

}  // namespace dcurves
