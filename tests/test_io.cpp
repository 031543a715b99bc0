// SPDX-License-Identifier: GPL-3.0-or-later
// Bounded reads, atomic writes, format dispatch, gzip (.svgz) against the
// gzip program.
#include <dcurves/format/io.h>
#include <dcurves/format/orzan2008.h>
#include <dcurves/format/svg.h>

#include "testing.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

using namespace dcurves;
using namespace dcurves::testing;

TEST(ReadFile, ReadsWholeFile) {
  fs::path p = temp_dir() / "a.txt";
  write_text(p, std::string(100000, 'x'));
  auto r = read_file(p.string());
  ASSERT_TRUE(r) << r.error().to_string();
  EXPECT_EQ(r->size(), 100000u);
}

TEST(ReadFile, MissingFileNamesIt) {
  auto r = read_file("/nonexistent/dir/file.svg");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::Io);
  EXPECT_EQ(r.error().file, "/nonexistent/dir/file.svg");
  EXPECT_NE(r.error().to_string().find("/nonexistent/dir/file.svg: error: cannot open"),
            std::string::npos);
}

TEST(ReadFile, EnforcesSizeLimit) {
  fs::path p = temp_dir() / "big.txt";
  write_text(p, std::string(5000, 'x'));
  auto r = read_file(p.string(), 4096);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::Limit);
}

TEST(WriteFileAtomic, WritesAndReplaces) {
  fs::path p = temp_dir() / "out.txt";
  write_text(p, "old");
  ASSERT_TRUE(write_file_atomic(p.string(), "new content"));
  EXPECT_EQ(read_text(p), "new content");
  // No temporary file is left beside it.
  int n = 0;
  for (auto& e : fs::directory_iterator(p.parent_path())) n += (e.path() != p);
  EXPECT_EQ(n, 0);
}

TEST(WriteFileAtomic, MissingFolderFailsCleanly) {
  Status st = write_file_atomic((temp_dir() / "no" / "such" / "x.svg").string(), "data");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Io);
  EXPECT_NE(st.error().message.find("folder does not exist"), std::string::npos);
}

TEST(WriteFileAtomic, UnwritableFolderLeavesOriginal) {
  if (::geteuid() == 0) {
    // root ignores directory permissions; use a path that is a file instead.
    fs::path dir = temp_dir();
    write_text(dir / "file", "x");
    Status st = write_file_atomic((dir / "file" / "out.svg").string(), "data");
    EXPECT_FALSE(st);
    return;
  }
  fs::path dir = temp_dir();
  fs::path p = dir / "keep.svg";
  write_text(p, "original");
  ::chmod(dir.c_str(), 0555);
  Status st = write_file_atomic(p.string(), "replacement");
  ::chmod(dir.c_str(), 0755);
  EXPECT_FALSE(st);
  EXPECT_EQ(read_text(p), "original");
}

TEST(FormatFromExtension, CaseInsensitive) {
  EXPECT_EQ(format_from_extension("a/b.SVG"), FileFormat::Svg);
  EXPECT_EQ(format_from_extension("a/b.SvgZ"), FileFormat::Svg);
  EXPECT_TRUE(is_svgz_path("a/b.SVGZ"));
  EXPECT_FALSE(is_svgz_path("a/b.svg"));
  EXPECT_EQ(format_from_extension("x.xml"), FileFormat::Orzan2008);
  EXPECT_EQ(format_from_extension("x.png"), FileFormat::Unknown);
  EXPECT_EQ(format_from_extension("noext"), FileFormat::Unknown);
}

TEST(SaveDocument, UnknownExtensionIsAnArgumentError) {
  Document d;
  Status st = save_document(d, (temp_dir() / "x.pdfx").string());
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().code, ErrorCode::Argument);
}

namespace {

Document one_curve() {
  auto d = read_svg(read_text(source_dir() / "samples" / "two-sides.svg"));
  EXPECT_TRUE(d) << d.error().to_string();
  return d ? *d : Document{};
}

}  // namespace

// A .svgz made by the gzip program reads as the plain file does.
TEST(Svgz, ReadsWhatGzipWrites) {
  if (!have_program("gzip")) GTEST_SKIP() << "gzip is not installed";
  const fs::path svg = source_dir() / "samples" / "two-sides.svg", gz = temp_dir() / "two-sides.svgz";
  ASSERT_EQ(run_command("gzip -9 -c " + quote(svg.string()) + " > " + quote(gz.string())), 0);
  auto a = load_document(svg.string()), b = load_document(gz.string());
  ASSERT_TRUE(a) << a.error().to_string();
  ASSERT_TRUE(b) << b.error().to_string();
  EXPECT_EQ(write_svg(*a), write_svg(*b));
}

// Our .svgz is what gzip -d turns back into the .svg text, the same bytes
// each time (no name, mtime 0), and reads back as the same document.
TEST(Svgz, WritesWhatGzipReads) {
  if (!have_program("gzip")) GTEST_SKIP() << "gzip is not installed";
  const Document d = one_curve();
  const fs::path gz = temp_dir() / "out.svgz", plain = temp_dir() / "out.txt";
  ASSERT_TRUE(save_document(d, gz.string()));
  const std::string first = read_text(gz);
  ASSERT_TRUE(save_document(d, gz.string()));
  EXPECT_EQ(read_text(gz), first);
  ASSERT_EQ(run_command("gzip -dc " + quote(gz.string()) + " > " + quote(plain.string())), 0);
  EXPECT_EQ(read_text(plain), write_svg(d));
  auto back = load_document(gz.string());
  ASSERT_TRUE(back) << back.error().to_string();
  EXPECT_EQ(write_svg(*back), write_svg(d));
}

// Concatenated members (gzip a b > c) inflate to the concatenated texts.
TEST(Svgz, ConcatenatedMembers) {
  auto t = gunzip(gzip("<svg") + gzip("/>"), 1 << 20, "x");
  ASSERT_TRUE(t) << t.error().to_string();
  EXPECT_EQ(*t, "<svg/>");
}

// A small file that inflates beyond the size limit is refused (Limit) before
// it is all in memory; corrupt and truncated streams are Invalid, named.
TEST(Svgz, InflationLimitAndBrokenStreams) {
  const std::string big(std::size_t(8) << 20, ' ');
  const std::string z = gzip(big);
  ASSERT_LT(z.size(), std::size_t(64) << 10);
  auto limited = gunzip(z, std::size_t(1) << 20, "bomb.svgz");
  ASSERT_FALSE(limited);
  EXPECT_EQ(limited.error().code, ErrorCode::Limit);
  EXPECT_NE(limited.error().message.find("inflates to more than 1048576 bytes"), std::string::npos)
      << limited.error().message;
  auto whole = gunzip(z, std::size_t(9) << 20, "x");
  ASSERT_TRUE(whole);
  EXPECT_EQ(whole->size(), big.size());

  const std::string good = gzip(write_svg(one_curve()));
  auto cut = gunzip(std::string_view(good).substr(0, good.size() / 2), 1 << 20, "cut.svgz");
  ASSERT_FALSE(cut);
  EXPECT_EQ(cut.error().code, ErrorCode::Invalid);
  EXPECT_NE(cut.error().message.find("truncated"), std::string::npos) << cut.error().message;
  std::string bad = good;
  bad[bad.size() / 2] ^= 0x55;
  bad[bad.size() / 2 + 1] ^= 0x55;
  auto corrupt = gunzip(bad, 1 << 20, "bad.svgz");
  ASSERT_FALSE(corrupt);
  EXPECT_EQ(corrupt.error().code, ErrorCode::Invalid);

  // Through load_document: the file is named, the limit is Limits::max_file_bytes.
  const fs::path p = temp_dir() / "bomb.svgz";
  write_text(p, z);
  Limits lim;
  lim.max_file_bytes = std::size_t(1) << 20;
  auto doc = load_document(p.string(), lim);
  ASSERT_FALSE(doc);
  EXPECT_EQ(doc.error().code, ErrorCode::Limit);
  EXPECT_EQ(doc.error().file, p.string());
}

// parse_document(): a document's bytes in memory read as load_document()
// reads the file: gzip inflated, the format sniffed or forced, errors
// naming the source, the size limit kept.
TEST(ParseDocument, AsLoadDocumentFromMemory) {
  const fs::path svg = source_dir() / "samples" / "two-sides.svg";
  const std::string text = read_text(svg);
  auto file = load_document(svg.string());
  ASSERT_TRUE(file) << file.error().to_string();
  auto mem = parse_document(text);
  ASSERT_TRUE(mem) << mem.error().to_string();
  EXPECT_EQ(*mem, *file);
  auto gz = parse_document(gzip(text));
  ASSERT_TRUE(gz) << gz.error().to_string();
  EXPECT_EQ(*gz, *file);
  // The 2008 format: sniffed by its <curve_set> root, or forced.
  const std::string xml = write_orzan2008(*file);
  auto sniffed = parse_document(xml), forced = parse_document(xml, FileFormat::Orzan2008);
  ASSERT_TRUE(sniffed) << sniffed.error().to_string();
  ASSERT_TRUE(forced) << forced.error().to_string();
  EXPECT_EQ(*sniffed, *forced);
  EXPECT_EQ(sniffed->curves.size(), file->curves.size());
  auto wrong = parse_document(xml, FileFormat::Svg, "drawing");
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error().file, "drawing");
  // Errors name the source; the limit applies before parsing.
  auto bad = parse_document("<svg", FileFormat::Unknown, "bytes");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::Parse);
  EXPECT_EQ(bad.error().file, "bytes");
  Limits small;
  small.max_file_bytes = 100;
  auto big = parse_document(text, FileFormat::Unknown, "<memory>", small);
  ASSERT_FALSE(big);
  EXPECT_EQ(big.error().code, ErrorCode::Limit);
}
