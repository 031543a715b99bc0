// SPDX-License-Identifier: GPL-3.0-or-later
// `-` for standard input/output and batches of files (files.h).
#include "files.h"

#include "commands.h"

#include <dcurves/core/file.h>
#include <dcurves/core/parallel.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <string_view>
#include <unistd.h>

namespace dcurves::cli {

namespace {

namespace fs = std::filesystem;

// The process's spool folder, made on first use and removed at exit.
struct Spool {
  std::string dir;
  std::vector<std::string> files;
  std::vector<int> slots;
  bool stdin_used = false;
  std::mutex mutex;

  ~Spool() {
    for (int s : slots) unregister_temp_path(s);
    if (!dir.empty()) {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  }
  Result<std::string> make_path(const std::string& name) {
    if (dir.empty()) {
      const char* t = std::getenv("TMPDIR");
      std::string tmpl = std::string(t && *t ? t : "/tmp") + "/dcurves-XXXXXX";
      if (!::mkdtemp(tmpl.data()))
        return make_error(ErrorCode::Io, std::string("cannot make a temporary folder for - (") +
                                             std::strerror(errno) + "); set TMPDIR", tmpl);
      dir = tmpl;
    }
    const std::string p = dir + "/" + name;
    files.push_back(p);
    slots.push_back(register_temp_path(p));
    return p;
  }
};

Spool& spool() {
  static Spool s;
  return s;
}

bool starts(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

// The extension of spooled input from its first bytes.
std::string sniff(std::string_view d, InputKind kind) {
  auto at = [&](std::size_t i, std::string_view m) { return d.size() >= i + m.size() && d.substr(i, m.size()) == m; };
  if (at(0, "\x1f\x8b")) return ".svgz";
  if (at(0, "\x89PNG\r\n\x1a\n")) return ".png";
  if (at(0, "\xff\xd8\xff")) return ".jpg";
  if (at(0, "II*\0") || at(0, "MM\0*")) return ".tif";
  if (at(0, "RIFF") && at(8, "WEBP")) return ".webp";
  if (at(0, "\x76\x2f\x31\x01")) return ".exr";
  if (at(0, "GIF8")) return ".gif";
  if (at(0, "#?RADIANCE") || at(0, "#?RGBE")) return ".hdr";
  if (at(0, "BM")) return ".bmp";
  if (d.size() >= 2 && d[0] == 'P' && d[1] >= '1' && d[1] <= '7') return ".ppm";
  // XML: the first element's name (after the prolog, comments, doctype).
  std::size_t i = 0;
  if (at(0, "\xef\xbb\xbf")) i = 3;
  while (i < d.size()) {
    i = d.find('<', i);
    if (i == std::string_view::npos) break;
    if (at(i, "<?") || at(i, "<!")) {
      const std::size_t e = at(i, "<!--") ? d.find("-->", i) : d.find('>', i);
      if (e == std::string_view::npos) break;
      i = e + 1;
      continue;
    }
    std::size_t e = i + 1;
    while (e < d.size() && !std::strchr(" \t\r\n/>", d[e])) ++e;
    std::string_view name = d.substr(i + 1, e - i - 1);
    if (const auto colon = name.find(':'); colon != std::string_view::npos) name = name.substr(colon + 1);
    return name == "svg" ? ".svg" : ".xml";
  }
  return kind == InputKind::Document ? ".svg" : ".png";
}

}  // namespace

Result<std::string> resolve_input(const std::string& arg, InputKind kind) {
  if (arg != "-") return arg;
  Spool& s = spool();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (s.stdin_used)
    return make_error(ErrorCode::Argument, "standard input (-) can be read only once in a command");
  s.stdin_used = true;
  std::string data;
  char buf[1 << 16];
  while (true) {
    const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      return make_error(ErrorCode::Io, std::string("cannot read standard input: ") + std::strerror(errno), "-");
    }
    if (data.size() + std::size_t(n) > kMaxStdinBytes)
      return make_error(ErrorCode::Limit, "standard input is larger than 1 GiB", "-");
    data.append(buf, std::size_t(n));
  }
  if (data.empty()) return make_error(ErrorCode::Argument, "standard input (-) is empty", "-");
  auto p = s.make_path("stdin" + sniff(data, kind));
  if (!p) return p.error();
  if (Status w = write_file_atomic(*p, data); !w) return w.error();
  return *p;
}

Result<OutputTarget> resolve_output(const std::string& arg, const std::string& format) {
  if (arg != "-") return OutputTarget{arg, false};
  if (format.empty())
    return make_error(ErrorCode::Argument, "writing to standard output (-o -) needs --format (e.g. --format png)");
  std::string f = format;
  for (char& c : f) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (f.front() == '.') f.erase(0, 1);
  const bool text = f == "svg" || f == "xml" || f == "mesh" || f == "json";
  if (!text && ::isatty(STDOUT_FILENO))
    return make_error(ErrorCode::Argument, "standard output is a terminal: redirect it (> file." + f +
                                               ", | program) or give -o FILE");
  Spool& s = spool();
  std::lock_guard<std::mutex> lock(s.mutex);
  auto p = s.make_path("stdout." + f);
  if (!p) return p.error();
  return OutputTarget{*p, true};
}

Status finish_output(const OutputTarget& target) {
  if (!target.to_stdout) return Ok{};
  auto bytes = read_file(target.path, std::size_t(-1));
  if (!bytes) return bytes.error();
  std::fflush(stdout);
  std::size_t done = 0;
  while (done < bytes->size()) {
    const ssize_t n = ::write(STDOUT_FILENO, bytes->data() + done, bytes->size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return make_error(ErrorCode::Io, std::string("cannot write standard output: ") + std::strerror(errno), "-");
    }
    done += std::size_t(n);
  }
  std::error_code ec;
  fs::remove(target.path, ec);
  return Ok{};
}

void add_format_option(CLI::App* sub, std::string& format, const std::string& what) {
  sub->add_option("-f,--format", format,
                  "Output format where no file name tells it: with -o - (standard output) and\n"
                  "for the files of a batch written into a folder (" + what + ")");
}

std::string lower_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

Status check_format_agrees(const std::string& output, const std::string& format) {
  if (format.empty() || output == "-") return Ok{};
  auto norm = [](std::string e) {
    for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (!e.empty() && e[0] == '.') e.erase(0, 1);
    return e == "jpeg" ? std::string("jpg") : e == "tiff" ? std::string("tif") : e;
  };
  const std::string ext = norm(lower_extension(output));
  if (ext.empty() || ext == norm(format)) return Ok{};
  return make_error(ErrorCode::Argument, "--format " + format + " disagrees with the output's extension ." + ext,
                    output);
}

std::string display_name(std::string text) {
  Spool& s = spool();
  std::lock_guard<std::mutex> lock(s.mutex);
  for (const std::string& f : s.files) {
    const std::string name = f.substr(f.rfind('/') + 1);
    const std::string shown = starts(name, "stdin") ? "-" : "- (stdout)";
    for (std::size_t at; (at = text.find(f)) != std::string::npos;) text.replace(at, f.size(), shown);
  }
  return text;
}

Result<std::vector<BatchJob>> plan_batch(const std::vector<std::string>& inputs, const std::string& spec,
                                         const std::string& default_ext) {
  std::vector<BatchJob> jobs;
  if (std::count(inputs.begin(), inputs.end(), "-") > 1)
    return make_error(ErrorCode::Argument, "standard input (-) is given more than once");
  std::error_code ec;
  const bool pattern = spec.find("{name}") != std::string::npos;
  const bool folder = !spec.empty() && spec != "-" && (spec.back() == '/' || fs::is_directory(spec, ec));
  if (spec.empty() || (!pattern && !folder)) {
    if (inputs.size() > 1)
      return make_error(ErrorCode::Argument,
                        std::to_string(inputs.size()) + " input files need -o FOLDER/ or a pattern with {name} (e.g. -o "
                        "'out/{name}." + default_ext + "'), not '" + spec + "'");
    for (const std::string& in : inputs) jobs.push_back({in, spec});
    return jobs;
  }
  if (folder && spec.back() == '/' && !fs::is_directory(spec, ec)) {
    fs::create_directories(spec, ec);
    if (ec) return make_error(ErrorCode::Io, "cannot create the output folder: " + ec.message(), spec);
  }
  std::set<std::string> seen;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const std::string& in = inputs[k];
    const fs::path p = in == "-" ? fs::path("stdin") : fs::path(in);
    std::string file = p.filename().string(), ext;
    // ".svgz", ".mesh.svg": the whole of a known double extension goes.
    std::string name = file;
    for (const char* e : {".mesh.svg", ".svgz", ".svg", ".xml"}) {
      if (name.size() > std::strlen(e) && name.ends_with(e)) {
        ext = e + 1;
        name.resize(name.size() - std::strlen(e));
        break;
      }
    }
    if (ext.empty() && p.has_extension() && p.stem() != "") {
      ext = p.extension().string().substr(1);
      name = p.stem().string();
    }
    std::string out;
    if (pattern) {
      out = spec;
      const std::string dir = p.parent_path().empty() ? "." : p.parent_path().string();
      const std::pair<std::string, std::string> subst[] = {
          {"{name}", name}, {"{dir}", dir}, {"{ext}", ext}, {"{index}", std::to_string(k + 1)}};
      for (const auto& [key, value] : subst)
        for (std::size_t at = 0; (at = out.find(key, at)) != std::string::npos; at += value.size())
          out.replace(at, key.size(), value);
    } else {
      out = (fs::path(spec) / (name + "." + default_ext)).string();
    }
    // A pattern's folders are made as a folder given with '/' is.
    if (pattern) {
      const fs::path parent = fs::path(out).parent_path();
      if (!parent.empty() && !fs::is_directory(parent, ec)) {
        fs::create_directories(parent, ec);
        if (ec) return make_error(ErrorCode::Io, "cannot create the output folder: " + ec.message(), parent.string());
      }
    }
    const std::string key = fs::weakly_canonical(out, ec).string();
    if (!seen.insert(ec ? out : key).second)
      return make_error(ErrorCode::Argument, "two inputs would write the same output '" + out +
                                                 "' (use {dir} or {index} in the -o pattern)");
    jobs.push_back({in, out});
  }
  return jobs;
}

int run_batch(const char* command, const std::vector<BatchJob>& jobs, int parallel,
              const std::function<Status(const BatchJob&)>& job) {
  std::atomic<std::size_t> failed{0};
  std::mutex out;
  auto one = [&](std::size_t i) {
    Status s = job(jobs[i]);
    if (s) return;
    ++failed;
    Error e = s.error();
    // Name the input where the error does not name a file.
    if (e.file.empty() && jobs.size() > 1) e.file = jobs[i].input;
    std::lock_guard<std::mutex> lock(out);
    report(command, e);
  };
  if (parallel <= 1 || jobs.size() <= 1) {
    for (std::size_t i = 0; i < jobs.size(); ++i) one(i);
  } else {
    parallel_for(jobs.size(), 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) one(i);
    }, std::min<int>(parallel, int(jobs.size())));
  }
  if (jobs.size() > 1 && failed > 0)
    std::fprintf(stderr, "dcurves %s: %zu of %zu files failed\n", command, failed.load(), jobs.size());
  return failed ? 1 : 0;
}

void add_jobs_option(CLI::App* sub, int& jobs) {
  sub->add_option("-j,--jobs", jobs,
                  "Files processed at once in a batch (default 1); each then runs on one thread")
      ->check(range(1, kMaxThreads));
}

}  // namespace dcurves::cli
