// ncsfm_demo: the main job on built-in synthetic data. Generates a non-central 4-camera rig scene,
// estimates the relative pose with the linear generalised essential matrix (class detected from the
// rays), refines it, and prints the estimate against the ground truth.
//
//   ncsfm_demo [--num_correspondences=100] [--noise_px=1] [--focal_px=800] [--seed=1]
//              [--camera_class=non-central|axial-finite|...] [--random_local_frames]
//
// Pose convention: cam2_from_cam1, X2 = R X1 + t (shared/RAYFILE.md).
#include <cmath>
#include <cstdio>
#include <string>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/twoview/estimate_relative_pose.h"

DEFINE_int32(num_correspondences, 100, "Number of ray correspondences.");
DEFINE_double(noise_px, 1.0, "Angular noise per ray axis, in pixels at --focal_px.");
DEFINE_double(focal_px, 800.0, "Focal length (pixels) that converts --noise_px to radians.");
DEFINE_uint64(seed, 1, "Seed of the synthetic scene.");
DEFINE_string(camera_class, "non-central",
              "Class of the synthetic camera: central-finite, central-infinite, axial-finite, axial-infinite, "
              "x-slit-finite-finite, x-slit-finite-infinite, non-central (a 4-camera rig).");
DEFINE_bool(random_local_frames, true, "Express the rays in a randomly moved local frame.");

namespace {

void PrintPose(const char* label, const ncsfm::Rigid3d& pose) {
  std::printf("%s\n", label);
  for (int r = 0; r < 3; ++r) {
    std::printf("  [% .6f % .6f % .6f]   t%c = % .6f\n", pose.rotation(r, 0), pose.rotation(r, 1), pose.rotation(r, 2),
                "xyz"[r], pose.translation(r));
  }
}

}  // namespace

int main(int argc, char** argv) {
  gflags::SetUsageMessage("ncsfm demo: relative pose of a synthetic generalised camera, against the truth");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;

  const std::optional<ncsfm::CameraClass> camera_class = ncsfm::CameraClassFromName(FLAGS_camera_class);
  if (!camera_class) {
    std::fprintf(stderr, "ncsfm_demo: unknown --camera_class '%s'\n", FLAGS_camera_class.c_str());
    return 2;
  }
  if (FLAGS_num_correspondences < 1 || !(FLAGS_focal_px > 0) || !(FLAGS_noise_px >= 0)) {
    std::fprintf(stderr, "ncsfm_demo: need --num_correspondences >= 1, --focal_px > 0, --noise_px >= 0\n");
    return 2;
  }
  ncsfm::SyntheticSceneOptions scene_options;
  scene_options.camera_class = *camera_class;
  scene_options.num_correspondences = FLAGS_num_correspondences;
  scene_options.noise_rad = FLAGS_noise_px / FLAGS_focal_px;
  scene_options.random_local_frames = FLAGS_random_local_frames;
  scene_options.seed = FLAGS_seed;
  const ncsfm::SyntheticScene scene = ncsfm::MakeSyntheticScene(scene_options);

  std::printf("ncsfm demo: synthetic %s camera, %d correspondences, %.2f px noise at f = %.0f px, seed %llu\n",
              ncsfm::CameraClassName(*camera_class), FLAGS_num_correspondences, FLAGS_noise_px, FLAGS_focal_px,
              static_cast<unsigned long long>(FLAGS_seed));

  ncsfm::RelativePoseReport report;
  const ncsfm::Status status = ncsfm::EstimateRelativePose(ncsfm::RelativePoseOptions(), scene.rays1, scene.rays2,
                                                            &report);
  if (!status.ok()) {
    std::printf("estimation failed: %s\n", status.ToString().c_str());
    return 1;
  }
  const ncsfm::RelativePoseCandidate& best = *report.best();
  std::printf("detected class: %s (essential matrix %dx%d, %zu candidate(s))\n",
              ncsfm::CameraClassName(report.camera_class), report.essential_size, report.essential_size,
              report.candidates.size());
  std::printf("conditioning: smallest / next normalised singular value %.3g / %.3g\n",
              report.essential.null_singular_value, report.essential.next_singular_value);
  PrintPose("ground truth cam2_from_cam1 (X2 = R X1 + t):", scene.cam2_from_cam1);
  PrintPose("estimate:", best.cam2_from_cam1);
  const double rot_err_deg =
      ncsfm::RotationAngleBetween(best.cam2_from_cam1.rotation, scene.cam2_from_cam1.rotation) * 180.0 / M_PI;
  const Eigen::Vector3d& t_true = scene.cam2_from_cam1.translation;
  const Eigen::Vector3d& t_est = best.cam2_from_cam1.translation;
  std::printf("rotation error: %.4f deg\n", rot_err_deg);
  if (best.unobservable & ncsfm::kTranslationScale) {
    std::printf("translation direction error: %.4f deg (scale not observable for this class)\n",
                ncsfm::AngleBetweenVectors(t_est, t_true) * 180.0 / M_PI);
  } else {
    std::printf("translation error: |dt| / |t| = %.5f (metric scale observable)\n",
                (t_est - t_true).norm() / t_true.norm());
  }
  std::printf("points in front of both rays (cheirality): %d of %d tested\n", best.num_in_front, best.num_tested);
  return 0;
}
