// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/io/file_hash.h"

#include <gtest/gtest.h>

#include "test_files.h"

namespace exofit::io {
namespace {

TEST(Sha256File, MatchesTheStandardTestVectors) {
  test::TempDir dir("exofit_io_hash");
  test::writeBytes(dir / "abc.txt", "abc");
  test::writeBytes(dir / "empty.txt", "");
  // FIPS 180-2 appendix B.1 and the hash of the empty message.
  EXPECT_EQ(*sha256File(dir / "abc.txt"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(*sha256File(dir / "empty.txt"),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256File, SpansReadChunksAndDiffersOnOneByte) {
  test::TempDir dir("exofit_io_hash_big");
  std::string bytes(200'000, 'x');  // several 64 KiB reads
  test::writeBytes(dir / "a.bin", bytes);
  bytes[150'000] = 'y';
  test::writeBytes(dir / "b.bin", bytes);
  const auto a = sha256File(dir / "a.bin"), b = sha256File(dir / "b.bin");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->size(), 64u);
  EXPECT_NE(*a, *b);
}

TEST(Sha256Hex, MatchesTheStandardTestVectorsAndTheFileHash) {
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  test::TempDir dir("exofit_io_hash_bytes");
  const std::string bytes(100'000, 'z');
  test::writeBytes(dir / "z.bin", bytes);
  EXPECT_EQ(sha256Hex(bytes), *sha256File(dir / "z.bin"));
}

TEST(Sha256File, NamedErrorsForMissingFilesAndFolders) {
  test::TempDir dir("exofit_io_hash_errors");
  EXPECT_EQ(sha256File(dir / "absent").error().code, ErrorCode::FileNotFound);
  EXPECT_EQ(sha256File(dir.path()).error().code, ErrorCode::NotARegularFile);
}

}  // namespace
}  // namespace exofit::io
