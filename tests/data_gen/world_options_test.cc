#include "data_gen/world_options.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "data_gen_test_util.h"

namespace ncsfm {
namespace {

using ::testing::HasSubstr;
using testing_data_gen::Options;

TEST(WorldOptions, AreValidated) {
  const WorldOptions good = Options("rig", 0);
  std::string error;
  EXPECT_TRUE(good.IsValid(&error)) << error;
  struct Case {
    void (*edit)(WorldOptions*);
    const char* message;
  };
  const Case cases[] = {
      {[](WorldOptions* o) { o->num_correspondences = 0; }, "num_correspondences"},
      {[](WorldOptions* o) { o->noise_rad = -1e-3; }, "noise_rad"},
      {[](WorldOptions* o) { o->noise_rad = NAN; }, "noise_rad"},
      {[](WorldOptions* o) { o->outlier_ratio = 1.5; }, "outlier_ratio"},
      {[](WorldOptions* o) { o->max_rotation_deg = 181.0; }, "max_rotation_deg"},
      {[](WorldOptions* o) { o->min_rotation_deg = 40.0; }, "max_rotation_deg must be in [min_rotation_deg = 40"},
      {[](WorldOptions* o) { o->min_translation = -1.0; }, "min_translation"},
      {[](WorldOptions* o) { o->min_depth = 0.0; }, "min_depth must be > 0"},
      {[](WorldOptions* o) { o->max_depth = INFINITY; }, "max_depth"},
      {[](WorldOptions* o) { o->focal_px = 0.0; }, "focal_px"},
      {[](WorldOptions* o) { o->num_cameras = -1; }, "num_cameras"},
      {[](WorldOptions* o) { o->max_view_angle_deg = -5.0; }, "max_view_angle_deg"},
  };
  for (const Case& c : cases) {
    WorldOptions o = good;
    c.edit(&o);
    EXPECT_FALSE(o.IsValid(&error)) << c.message;
    EXPECT_THAT(error, HasSubstr(c.message));
  }
}

TEST(WorldOptions, MotionNamesRoundTrip) {
  for (const WorldMotion m : {WorldMotion::kGeneric, WorldMotion::kCoincidentAxes, WorldMotion::kSameInfiniteAxis,
                              WorldMotion::kPureRotation, WorldMotion::kPureTranslation}) {
    EXPECT_EQ(WorldMotionFromName(WorldMotionName(m)), m);
  }
  EXPECT_FALSE(WorldMotionFromName("Generic").has_value());
}

}  // namespace
}  // namespace ncsfm
