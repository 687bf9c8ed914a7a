#ifndef NCSFM_CAMERA_GLC_CLASSIFY_H_
#define NCSFM_CAMERA_GLC_CLASSIFY_H_

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/classify/canonical_frame.h"
#include "ncsfm/geometry/plucker_line.h"

namespace ncsfm {

// General Linear Cameras (Yu & McMillan 2004; MATH.md §7). Rays in the two-plane parametrisation (2PP):
// a ray meets z = 0 at (u, v, 0) and z = 1 at (s, t, 1) and is stored as the 4-vector (s, t, u, v).
// A GLC is every affine combination alpha r1 + beta r2 + (1 - alpha - beta) r3 of three generator rays.
using GlcGenerators = std::array<Eigen::Vector4d, 3>;  // each (s, t, u, v)

// The eight GLC types of Yu & McMillan's Table 1.
enum class GlcType { kXSlit, kPencil, kPinhole, kBilinear, kPushbroom, kTwistedOrthographic, kOrthographic, kEpi };
inline constexpr GlcType kAllGlcTypes[] = {GlcType::kXSlit,     GlcType::kPencil,
                                           GlcType::kPinhole,   GlcType::kBilinear,
                                           GlcType::kPushbroom, GlcType::kTwistedOrthographic,
                                           GlcType::kOrthographic, GlcType::kEpi};
// "xslit", "pencil", "pinhole", "bilinear", "pushbroom", "twisted-orthographic", "orthographic", "epi".
const char* GlcTypeName(GlcType type);

// Sturm class of a GLC type (MATH.md §7 table): pinhole -> central finite, orthographic -> central infinite,
// XSlit -> x-slit finite-finite, pushbroom -> x-slit finite-infinite, pencil -> axial finite, twisted
// orthographic -> axial infinite, bilinear -> non-central (only nominally: its rays meet a complex-conjugate
// pair of lines and the 17-point method fails on it), EPI -> none (all rays coplanar: degenerate).
std::optional<CameraClass> SturmClassOfGlcType(GlcType type);

// The characteristic equation A lambda^2 + B lambda + C = 0 (eq. 7-8): lambda is the depth z of a plane on
// which the three generators meet in collinear points, i.e. of a line that every ray meets.
//   A = |s-u  t-v  1|,  B = |s v 1| + |u t 1| - 2 |u v 1|,  C = |u v 1|   (3x3 determinants over the rows
// i = 1..3; MATH.md §7), discriminant = B^2 - 4AC. A, B, C have units of (transverse length)^2; `scale` is
// L^2 with L the largest 4-D distance between two generators, the unit the zero tests are relative to.
struct GlcCharacteristic {
  double a = 0.0, b = 0.0, c = 0.0;
  double discriminant = 0.0;
  double scale = 0.0;
};
GlcCharacteristic GlcCharacteristicEquation(const GlcGenerators& generators);

// The edge-parallel condition (eq. 9), cross-multiplied so that it is defined when t_i = t_j or v_i = v_j
// (MATH.md §8.8): (s_i - s_j)(v_i - v_j) - (t_i - t_j)(u_i - u_j) = 0 for every pair, each within
// relative_tolerance * scale.
bool GlcEdgeParallel(const GlcGenerators& generators, double relative_tolerance);

struct GlcOptions {
  // Zero tests: |A|, |B|, |C| and the edge-parallel terms <= relative_tolerance * scale;
  // |discriminant| <= relative_tolerance * scale^2 (a double root). Affine dependence of the generators:
  // smallest singular value of [r1 - r3, r2 - r3] <= relative_tolerance * largest.
  double relative_tolerance = 1e-9;
  bool IsValid(std::string* error) const;
};

struct GlcClassification {
  GlcType type = GlcType::kEpi;
  GlcCharacteristic characteristic;
  bool edge_parallel = false;
  // Depths of the lines every ray meets, ascending: two for XSlit, the double root -B / 2A for pinhole and
  // pencil, -C / B for pushbroom, none otherwise.
  std::vector<double> line_depths;
};

// Table 1 with the tolerances of GlcOptions:
//   A = 0: B = 0: C = 0 -> EPI; else edge-parallel ? orthographic : twisted orthographic.  B != 0 -> pushbroom.
//   A != 0: discriminant = 0 -> edge-parallel ? pinhole : pencil;  > 0 -> XSlit;  < 0 -> bilinear.
// Returns false (with *error) if a value is not finite or the generators are affinely dependent (they span
// less than a 2-D family of rays).
bool ClassifyGlc(const GlcGenerators& generators, const GlcOptions& options, GlcClassification* result,
                 std::string* error);

// The canonical frame (MATH.md §6) from the GLC's geometry, in the 2PP frame:
//   XSlit: the two slits, the lines z = lambda_k through the generators' collinear points at the roots
//          (slit A = the smaller depth);  pencil: the axis at the double root;  pinhole: the common point at
//          the double root;  pushbroom: the slit at -C/B plus the line at infinity (0, n), n the normal of the
//          plane all directions are parallel to;  orthographic: the common direction;  twisted orthographic:
//          the line at infinity (0, n);  bilinear: non-central (identity).
// Fails with a message for EPI (degenerate: no Sturm class).
bool GlcCanonicalFrame(const GlcGenerators& generators, const GlcClassification& classification,
                       CanonicalFrame* frame, std::string* error);

// The 2PP ray at affine weights (alpha, beta): origin (u, v, 0), unit direction along (s - u, t - v, 1).
Ray GlcRayAt(const GlcGenerators& generators, double alpha, double beta);
// The 2PP coordinates (s, t, u, v) of a ray that is not parallel to z = 0 (false if it is).
bool GlcRayCoordinates(const Ray& ray, Eigen::Vector4d* stuv);

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_GLC_CLASSIFY_H_
