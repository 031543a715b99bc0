// SPDX-License-Identifier: GPL-3.0-or-later
// Bounded reads, atomic writes, and format dispatch by extension.
#include <dcurves/format/io.h>
#include <dcurves/format/orzan2008.h>
#include <dcurves/format/svg.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fcntl.h>
#include <random>
#include <unistd.h>

namespace dcurves {

namespace fs = std::filesystem;

Result<std::string> read_file(const std::string& path, std::size_t max_bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return make_error(ErrorCode::Io, std::string("cannot open: ") + std::strerror(errno), path);
  std::string data;
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
    if (data.size() + n > max_bytes) {
      std::fclose(f);
      return make_error(ErrorCode::Limit,
                        "file is larger than the limit of " + std::to_string(max_bytes) + " bytes",
                        path);
    }
    data.append(buf, n);
  }
  bool failed = std::ferror(f);
  std::fclose(f);
  if (failed) return make_error(ErrorCode::Io, "read error", path);
  return data;
}

Status write_file_atomic(const std::string& path, std::string_view bytes) {
  fs::path target(path);
  fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return make_error(ErrorCode::Io, "output folder does not exist: " + dir.string(), path);
  std::random_device rd;
  std::string tmp = (dir / ("." + target.filename().string() + ".tmp" + std::to_string(rd()))).string();
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) return make_error(ErrorCode::Io, std::string("cannot create: ") + std::strerror(errno), path);
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    ssize_t w = ::write(fd, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      return make_error(ErrorCode::Io, std::string("write failed: ") + std::strerror(e), path);
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    int e = errno;
    ::unlink(tmp.c_str());
    return make_error(ErrorCode::Io, std::string("write failed: ") + std::strerror(e), path);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    int e = errno;
    ::unlink(tmp.c_str());
    return make_error(ErrorCode::Io, std::string("cannot rename into place: ") + std::strerror(e), path);
  }
  return Ok{};
}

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
    return read_orzan2008(*text, o);
  }
  SvgReadOptions o;
  o.limits = limits;
  o.source_name = path;
  return read_svg(*text, o);
}

Status save_document(const Document& doc, const std::string& path) {
  switch (format_from_extension(path)) {
    case FileFormat::Svg: return write_svg_file(doc, path);
    case FileFormat::Orzan2008: return write_orzan2008_file(doc, path);
    case FileFormat::Unknown: break;
  }
  return make_error(ErrorCode::Argument,
                    "unknown output format (use .svg or .xml): " + fs::path(path).extension().string(),
                    path);
}

}  // namespace dcurves
