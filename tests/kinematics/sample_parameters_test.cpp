// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 5: the parameters derived from each committed sample's ground truth equal the
// anthropometry the sample was made with (within 1 mm).
#include <gtest/gtest.h>

#include <filesystem>

#include "exofit/core/parameter_inputs.h"
#include "exofit/io/truth_json.h"
#include "exofit/kinematics/parameter_derivation.h"

namespace exofit::kinematics {
namespace {

namespace fs = std::filesystem;

TEST(SampleParameters, EqualTheRequestedAnthropometryWithinOneMillimetre) {
  int checked = 0;
  for (const char* name : {"subject_a", "subject_b", "subject_c"}) {
    SCOPED_TRACE(name);
    const fs::path path =
        fs::path(EXOFIT_SOURCE_DIR) / "samples" / (std::string(name) + ".truth.json");
    ASSERT_TRUE(fs::exists(path)) << path;
    const auto truth = io::readTruth(path);
    ASSERT_TRUE(truth) << truth.error().message;
    const auto inputs = parameterInputsFromTruth(*truth);
    ASSERT_TRUE(inputs) << inputs.error().message;
    const auto params = computeSubjectParameters(*inputs, DeviceConfig{});
    ASSERT_TRUE(params) << params.error().message;
    const auto& requested = truth->parameters;
    ASSERT_TRUE(requested.contains("clavicle_length_mm") &&
                requested.contains("upper_arm_length_mm") &&
                requested.contains("forearm_length_mm"));
    EXPECT_NEAR(params->dimensions.d1Mm, requested.at("clavicle_length_mm"), 1.0);
    EXPECT_NEAR(params->dimensions.d3Mm, requested.at("upper_arm_length_mm"), 1.0);
    EXPECT_NEAR(params->dimensions.d4Mm, requested.at("forearm_length_mm"), 1.0);
    // The chain carries them: c1 = d1, b1 + b2 = d3, m = d4.
    EXPECT_NEAR(params->chain.c1Mm, params->dimensions.d1Mm, 1e-9);
    EXPECT_NEAR(params->chain.b1Mm + params->chain.b2Mm, params->dimensions.d3Mm, 1e-9);
    EXPECT_NEAR(params->chain.mMm, params->dimensions.d4Mm, 1e-9);
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

}  // namespace
}  // namespace exofit::kinematics
