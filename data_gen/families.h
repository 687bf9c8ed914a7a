#ifndef NCSFM_DATA_GEN_FAMILIES_H_
#define NCSFM_DATA_GEN_FAMILIES_H_

// The named camera families of ncsfm_datagen: each is one row of the table in families.cc, which
// gives the family's Sturm class, its parameters and the factory of its WorldCamera
// (data_gen/world_camera.h). The factory draws the family's free geometry (rig layout, slit
// angles, mirror size) from the seeded Random it is given, so a seed fixes the camera.
//
// Adding a family takes one row in families.cc plus, if no existing WorldCamera fits, one WorldCamera
// implementation. A camera model of ncsfm/camera (pixels to rays) needs none: ModelWorldCamera
// (data_gen/model_camera.h) sees a point along the model's ray of the point's projection, in the
// model's canonical frame, and gives pixel matches and a camera file for free; the GLC and generic-grid
// families (data_gen/model_families.h) are built that way. The rest (motions, noise, outliers, files,
// verification of the class) is generic.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "data_gen/world_camera.h"
#include "data_gen/world_options.h"
#include "ncsfm/classify/camera_class.h"
#include "ncsfm/util/random.h"

namespace ncsfm {

struct WorldFamily {
  const char* name;
  // The Sturm class of the family's rays; std::nullopt for the one degenerate family, glc_epi (all rays
  // in one plane, MATH.md §7): its relative pose is not estimable, and its truth file says so
  // (data_gen/world_truth.h).
  std::optional<CameraClass> camera_class;
  const char* description;  // one line, for --list_families
  bool uses_num_cameras;    // whether WorldOptions::num_cameras applies
  bool uses_view_angle;     // whether WorldOptions::max_view_angle_deg applies
  bool has_pixel_model;     // the camera implements WorldCamera::Project
  // Sets the family parameters left at 0 (num_cameras, max_view_angle_deg) to their defaults.
  void (*fill_defaults)(WorldOptions* options);
  // Checks the family parameters after fill_defaults; *error says which and why.
  bool (*check)(const WorldOptions& options, std::string* error);
  // Builds the camera from options that passed fill_defaults and check; free geometry from rng.
  std::unique_ptr<WorldCamera> (*make_camera)(const WorldOptions& options, Random* rng);
};

// Every family, in a fixed order (that of --list_families).
const std::vector<WorldFamily>& WorldFamilies();
// The family of that name, or nullptr.
const WorldFamily* FindWorldFamily(const std::string& name);
// The motions that apply to a class: all but kCoincidentAxes (axial-finite only), kSameInfiniteAxis
// (axial-infinite only) and kInPlane (no class). Without a class (glc_epi): kGeneric, kPureRotation and
// kInPlane; not kPureTranslation, which moves the plane of the rays parallel to itself, so that no point
// is seen by both views.
bool MotionAppliesTo(WorldMotion motion, std::optional<CameraClass> camera_class);
// CameraClassName, or "none" for a family without a Sturm class.
const char* WorldClassName(std::optional<CameraClass> camera_class);

}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_FAMILIES_H_
