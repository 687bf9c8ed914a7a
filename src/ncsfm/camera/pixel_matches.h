#ifndef NCSFM_CAMERA_PIXEL_MATCHES_H_
#define NCSFM_CAMERA_PIXEL_MATCHES_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/camera/camera_model.h"
#include "ncsfm/geometry/plucker_line.h"

namespace ncsfm {

// Ray correspondences from pixel matches: (*rays1)[i] = cam1's ray of pixels1[i], (*rays2)[i] = cam2's ray of
// pixels2[i], each in its camera's local frame (the frames of shared/RAYFILE.md's two-view files). All or
// nothing: on the first bad match returns false with a message naming it, e.g.
//   "match 12: pixel (700.5, 10) of camera 1 (pinhole) is outside its 640x480 image",
//   "match 3: pixel of camera 2 is not finite (nan, 4)",
//   "match 5: camera 1 (fisheye) has no ray for pixel (1, 2) (outside its domain or not converged)",
// and leaves the outputs empty. The inputs must have the same length.
bool RaysFromPixelMatches(const CameraModel& cam1, const CameraModel& cam2, const std::vector<Eigen::Vector2d>& pixels1,
                          const std::vector<Eigen::Vector2d>& pixels2, std::vector<Ray>* rays1, std::vector<Ray>* rays2,
                          std::string* error);

// One match: *ray1 = cam1's ray of pixel1, *ray2 = cam2's ray of pixel2 (local frames). On a bad pixel
// returns false with *reason saying which camera and why, without a match index (callers that know the
// file line prefix it), e.g. "pixel (700.5, 10) of camera 1 (pinhole) is outside its 640x480 image"; the
// rays are then unspecified. For streaming readers (io/match_file.h's StreamMatchFile).
bool RaysFromPixelMatch(const CameraModel& cam1, const CameraModel& cam2, const Eigen::Vector2d& pixel1,
                        const Eigen::Vector2d& pixel2, Ray* ray1, Ray* ray2, std::string* reason);

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_PIXEL_MATCHES_H_
