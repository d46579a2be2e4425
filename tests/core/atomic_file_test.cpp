// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/core/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace exofit {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("exofit_core_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, WritesAndReplacesLeavingNoTemporary) {
  const fs::path dir = freshDir("write");
  const fs::path target = dir / "out.txt";
  ASSERT_TRUE(writeFileAtomically(target, "first"));
  ASSERT_TRUE(writeFileAtomically(target, "second"));
  EXPECT_EQ(slurp(target), "second");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, MissingFolderIsANamedWriteError) {
  const auto r = writeFileAtomically("/nonexistent-exofit-dir/x.txt", "x");
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::OutputWriteFailed);
  EXPECT_NE(r.error().message.find("/nonexistent-exofit-dir/x.txt"), std::string::npos);
}

TEST(AtomicFile, UncommittedPathIsRemoved) {
  const fs::path dir = freshDir("uncommitted");
  fs::path temp;
  {
    AtomicOutputPath out(dir / "part.stl");
    temp = out.temporary();
    std::ofstream(temp) << "partial";
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(fs::exists(dir / "part.stl"));
}

TEST(AtomicFile, SameFileDetectsAliases) {
  const fs::path dir = freshDir("same");
  ASSERT_TRUE(writeFileAtomically(dir / "a", "x"));
  EXPECT_TRUE(sameFile(dir / "a", dir / "." / "a"));
  EXPECT_FALSE(sameFile(dir / "a", dir / "b"));
}

}  // namespace
}  // namespace exofit
