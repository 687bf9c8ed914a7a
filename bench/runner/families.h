#ifndef NCSFM_BENCH_RUNNER_FAMILIES_H_
#define NCSFM_BENCH_RUNNER_FAMILIES_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "bench/runner/method.h"
#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {
namespace bench {

// The synthetic camera families of the benchmark. The first nine are SyntheticCameras of
// testing/synthetic_scene.h, the others cameras of data_gen (data_gen/families.h; their rays are made by
// GenerateWorld with the same noise and outlier model, seeded by the trial seed):
enum class Family {
  kRig,                     // "rig": non-central, 4 central cameras at random centres (N(0, 0.4^2) per axis)
  kRandomRays,              // "random-rays": non-central, a fresh origin per ray in a ball of radius 0.5
  kStereoBar,               // "stereo-bar": axial-finite, 2 central cameras at +-h on the z axis, h in [0.3, 0.7]
  kAxialInfinite,           // "axial-infinite": rays meeting one line at infinity (all rays ⟂ one direction)
  kXSlit,                   // "x-slit": two finite slits (random Y, slit angle)
  kPushbroom,               // "pushbroom": finite slit + line at infinity, theta in [0.4, pi - 0.4]
  kPushbroomPerpendicular,  // "pushbroom-perp": the classic pushbroom, theta = pi/2, W = 0 (MATH.md §5)
  kPinhole,                 // "pinhole": central-finite
  kOrthographic,            // "orthographic": central-infinite (all rays parallel)
  // General Linear Cameras (data_gen glc_*) whose two-view pose is observable (finite Cramér-Rao bound):
  kGlcPinhole,              // "glc-pinhole": central-finite
  kGlcXSlit,                // "glc-xslit": x-slit, two finite slits
  kGlcPushbroom,            // "glc-pushbroom": x-slit, finite + infinite (oblique, W != 0)
  // These two are observable too, but their rays span only 4 of the 5 reduced coordinates of their class
  // (a linear congruence), so the class's linear system is rank-deficient: nullity 4 for E_af (16-point)
  // on pencil data, 2 for E_ai (11-point) on twisted-orthographic data. Kept as stress tests of that.
  kGlcPencil,               // "glc-pencil": axial-finite
  kGlcTwistedOrthographic,  // "glc-twisted-ortho": axial-infinite
  // Generic per-pixel ray grids (data_gen generic_grid_*):
  kGridFisheye,             // "grid-fisheye": central-finite, calibrated from a fisheye
  kGridAxial,               // "grid-axial": axial-finite, a fisheye with a moving entrance pupil
  kGridNonCentral,          // "grid-noncentral": non-central, a fisheye with a tangential pupil shift
  // A planar scene (issue 5's robust matrix has it too, data_gen/robust_matrix.h):
  kPlanarStereo,            // "planar-stereo": the stereo bar's 2 cameras, every scene point on one plane
};
// Left out of the benchmark: the GLC orthographic (central-infinite like "orthographic": only 4 of 7 pose
// components are observable, MATH.md §5), the GLC bilinear (non-central only nominally: a linear congruence
// with no real transversal, the 17-point system has a 5-D null space and no class-specific linear method
// exists) and the EPI GLC (data_gen glc_epi: all rays in one plane, no Sturm class, ClassifyRays reports
// them degenerate and the relative pose is not estimable, so there is no error to score). Asking for them
// by name (ExcludedFamilyReason) is an error that says why. See bench/runner/README.md.

// Why a GLC family is deliberately not a benchmark family: for "glc-epi", "glc-orthographic" and
// "glc-bilinear" (or their data_gen names glc_epi, glc_orthographic, glc_bilinear) a one-line reason;
// std::nullopt for any other name.
std::optional<std::string> ExcludedFamilyReason(const std::string& name);

// All families, in table order.
const std::vector<Family>& AllFamilies();
const char* FamilyName(Family family);
std::optional<Family> FamilyFromName(const std::string& name);
// Sturm class of the family's camera (what Problem::camera_class carries).
CameraClass FamilyCameraClass(Family family);

// Scene parameters of one benchmark cell (the trial seed is separate).
struct SceneParameters {
  int num_correspondences = 100;
  double noise_px = 0.0;          // per-axis angular noise of each ray, in pixels at focal_px
  double outlier_ratio = 0.0;     // fraction of correspondences whose view-2 ray sees another point
  double focal_px = 800.0;        // noise_rad = noise_px / focal_px
  double min_rotation_rad = 0.0;  // rotation angle uniform in [min, max] about a uniform axis
  double max_rotation_rad = 40.0 * M_PI / 180.0;
  double min_translation = 0.5;   // |t| uniform in [min, max]
  double max_translation = 1.5;
  bool random_local_frames = true;  // rays in a random local frame, not the class's canonical frame
};

// One trial: the problem every method sees, plus what only the scorer may see.
struct Trial {
  Family family = Family::kRig;
  Problem problem;                     // options are left at their defaults; the runner fills them per method
  Rigid3d cam2_from_cam1;              // ground truth, local frames: X2 = R X1 + t
  Rigid3d canonical_from_local;        // C (the same for both views): X_can = R_c X_loc + t_c
  std::vector<Eigen::Vector3d> points1;  // true scene points, view-1 local frame
  std::vector<bool> is_outlier;
  double noise_rad = 0.0;
};

// A reproducible trial: same (family, parameters, seed), same trial, bit for bit. Returns false with *error
// set if the class geometry cannot be built (not expected for the families above).
bool MakeTrial(Family family, const SceneParameters& parameters, uint64_t seed, Trial* trial, std::string* error);

// Trial seed from the cell and the trial index only (never from the thread or the order of execution).
uint64_t TrialSeed(uint64_t base_seed, Family family, int num_correspondences, double noise_px,
                   double outlier_ratio, int trial_index);
// Seed of a method's random components in a trial: the trial seed mixed with the method's name.
uint64_t MethodSeed(uint64_t trial_seed, const std::string& method_name);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_FAMILIES_H_
