#ifndef NCSFM_APPS_CALIBRATE_INPUT_H_
#define NCSFM_APPS_CALIBRATE_INPUT_H_

// The two inputs of ncsfm_calibrate, as ray correspondences in the local frames of the two views
// (shared/RAYFILE.md):
//   --rays=FILE                                  a ray-correspondence file (io/ray_file.h);
//   --matches=FILE --camera1=CAM [--camera2=CAM] pixel matches (io/match_file.h) through camera
//                                                files (camera/camera_file.h); camera2 = camera1 if
//                                                not given.
// Both read the file in one streaming pass into vectors reserved from its line count, so memory is
// the rays themselves (2 x 48 bytes per correspondence) and nothing proportional to the file's text.
// Every failure is one line for the user:
//   "<file>:<line>: <reason>"  a bad row, including a match pixel outside its camera's image or
//                              without a ray there (the whole input is refused, none is skipped:
//                              camera/pixel_matches.h's all-or-nothing contract);
//   "<file>: <reason>"         an unreadable or empty file, a camera file's error with its key path
//                              (camera/camera_file.h, e.g. "params.fx: must be > 0, got -1").

#include <optional>
#include <string>
#include <vector>

#include "ncsfm/geometry/plucker_line.h"

namespace ncsfm {
namespace internal {

struct CalibrationInput {
  std::vector<Ray> rays1, rays2;  // row i: rays1[i] <-> rays2[i], local frames of views 1 and 2
  // A class family ("central", "axial", "x-slit", "non-central") known without looking at the rays:
  // the ray file's `# camera:` hint, or the camera files' common class family.
  std::optional<std::string> camera_hint;
  std::string description;  // e.g. "ray file a.rays" or "matches m.txt through cam.json (fisheye)"
};

bool LoadRayInput(const std::string& rays_path, CalibrationInput* input, std::string* error);

bool LoadMatchInput(const std::string& matches_path, const std::string& camera1_path,
                    const std::string& camera2_path, CalibrationInput* input, std::string* error);

}  // namespace internal
}  // namespace ncsfm

#endif  // NCSFM_APPS_CALIBRATE_INPUT_H_
