// SPDX-License-Identifier: GPL-3.0-or-later
#include "exofit/pipeline/stage_cache.h"

#include <gtest/gtest.h>

#include "test_files.h"

namespace exofit::pipeline {
namespace {

TEST(StageKey, DependsOnEveryPartAndItsOrder) {
  StageKey a("params"), b("params"), c("params"), d("report");
  a.add("x", "1").add("y", "2");
  b.add("x", "1").add("y", "2");
  c.add("y", "2").add("x", "1");
  d.add("x", "1").add("y", "2");
  EXPECT_EQ(a.digest(), b.digest());
  EXPECT_NE(a.digest(), c.digest());
  EXPECT_NE(a.digest(), d.digest());
  StageKey e("params"), f("params");
  e.add("xy", "");
  f.add("x", "y");  // no ambiguity from concatenation
  EXPECT_NE(e.digest(), f.digest());
}

TEST(StageCache, FreshOnlyWithTheSameKeyAndUntouchedOutputs) {
  test::TempDir dir("exofit_stage_cache");
  test::writeBytes(dir / "input.txt", "input v1");
  test::writeBytes(dir / "out.json", "{}");
  const StageCache cache(dir.path());
  StageKey key("landmarks");
  ASSERT_TRUE(key.addFile("input", dir / "input.txt"));
  EXPECT_FALSE(cache.isFresh(key));
  ASSERT_TRUE(cache.record(key, {"out.json"}));
  EXPECT_TRUE(cache.isFresh(key));
  EXPECT_EQ(cache.recordedOutputs(key), std::vector<std::filesystem::path>{"out.json"});

  // The input changes: a new key is not fresh.
  test::writeBytes(dir / "input.txt", "input v2");
  StageKey changed("landmarks");
  ASSERT_TRUE(changed.addFile("input", dir / "input.txt"));
  EXPECT_FALSE(cache.isFresh(changed));
  EXPECT_TRUE(cache.isFresh(key));

  // An output is edited or removed: not fresh any more.
  test::writeBytes(dir / "out.json", "{\"edited\": true}");
  EXPECT_FALSE(cache.isFresh(key));
  test::writeBytes(dir / "out.json", "{}");
  EXPECT_TRUE(cache.isFresh(key));
  std::filesystem::remove(dir / "out.json");
  EXPECT_FALSE(cache.isFresh(key));

  // Invalidation forgets the record; a corrupt record is just not fresh.
  test::writeBytes(dir / "out.json", "{}");
  ASSERT_TRUE(cache.record(key, {"out.json"}));
  cache.invalidate("landmarks");
  EXPECT_FALSE(cache.isFresh(key));
  test::writeBytes(dir / ".cache/landmarks.json", "{not json");
  EXPECT_FALSE(cache.isFresh(key));
}

TEST(StageCache, RecordingAMissingOutputFails) {
  test::TempDir dir("exofit_stage_cache_missing");
  const StageCache cache(dir.path());
  StageKey key("parts");
  EXPECT_EQ(cache.record(key, {"absent.stl"}).error().code, ErrorCode::FileNotFound);
}

}  // namespace
}  // namespace exofit::pipeline
