#ifndef NCSFM_CLASSIFY_CAMERA_CLASS_H_
#define NCSFM_CLASSIFY_CAMERA_CLASS_H_

#include <optional>
#include <string>

namespace ncsfm {

// Sturm's hierarchy of camera classes (Sturm 2005 §4, MATH.md §2-§3). Each class has a canonical
// local frame (MATH.md §6) in which its rays take a reduced form and its essential matrix shrinks.
enum class CameraClass {
  kCentralFinite,         // all rays through one finite point (pinhole, fisheye)       E 3x3, 8 pts
  kCentralInfinite,       // all rays parallel (orthographic)                           E 3x3, 4 pts
  kAxialFinite,           // all rays meet one finite line (stereo bar, on-axis mirror) E 5x5, 16 pts
  kAxialInfinite,         // all rays meet one line at infinity (are ⟂ one direction)   E 5x5, 11 pts
  kXSlitFiniteFinite,     // all rays meet two finite lines (crossed-slit)              E 4x4, 13 pts
  kXSlitFiniteInfinite,   // one finite line + one line at infinity (pushbroom)         E 4x4, 10 pts
  kNonCentral,            // general (multi-camera rig, off-axis mirror)                E 6x6, 17 pts
};

inline constexpr CameraClass kAllCameraClasses[] = {
    CameraClass::kCentralFinite,      CameraClass::kCentralInfinite,      CameraClass::kAxialFinite,
    CameraClass::kAxialInfinite,      CameraClass::kXSlitFiniteFinite,    CameraClass::kXSlitFiniteInfinite,
    CameraClass::kNonCentral};

// Stable identifier: "central-finite", "central-infinite", "axial-finite", "axial-infinite",
// "x-slit-finite-finite", "x-slit-finite-infinite", "non-central".
const char* CameraClassName(CameraClass c);
// Parses CameraClassName's identifiers; std::nullopt for anything else.
std::optional<CameraClass> CameraClassFromName(const std::string& name);
// The coarse family written to result files (shared/RAYFILE.md): "central", "axial", "x-slit", "non-central".
const char* CameraFamilyName(CameraClass c);
// Size of the reduced essential matrix: 3, 3, 5, 5, 4, 4, 6.
int EssentialMatrixSize(CameraClass c);
// Distinct unknowns of the reduced essential matrix (MATH.md §3): 9, 5, 17, 12, 14, 11, 18.
int NumEssentialUnknowns(CameraClass c);
// Minimal number of correspondences of the linear estimator: unknowns - 1.
inline int MinimalCorrespondences(CameraClass c) { return NumEssentialUnknowns(c) - 1; }
// Whether the metric scale of the translation is observable from two views (all but central).
bool IsScaleObservable(CameraClass c);

}  // namespace ncsfm

#endif  // NCSFM_CLASSIFY_CAMERA_CLASS_H_
