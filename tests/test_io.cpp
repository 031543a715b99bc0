// SPDX-License-Identifier: GPL-3.0-or-later
// Bounded reads, atomic writes, format dispatch.
#include <dcurves/format/io.h>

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
