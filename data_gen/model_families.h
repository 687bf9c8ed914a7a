#ifndef NCSFM_DATA_GEN_MODEL_FAMILIES_H_
#define NCSFM_DATA_GEN_MODEL_FAMILIES_H_

// Camera factories of the data_gen families built on camera models (data_gen/model_camera.h): the
// General Linear Cameras of Yu & McMillan (2004) and generic per-pixel grids. data_gen/families.cc lists
// them; each draws its free geometry from the Random it is given.
//
// GLCs (camera/glc.h; MATH.md §7). In the two-plane frame a ray meets z = 0 at (u, v) and z = 1 at
// (s, t). Every family below is the affine map (s, t) = (u, v) + J (u, v) + c, i.e. the ray from (u, v, 0)
// along (J (u, v) + c, 1), over a uv rectangle of half-widths (h_u, 0.75 h_v), seen by a 640 x 480 image
// with f = 320 px per unit affine weight (generators at uv = (0, 0), (h_u, 0), (0, h_v)); h_u = h_v =
// 0.93 / sigma_min(J) (so that the image's short half-side sees 35 deg along J's least spread direction),
// and 9 m along parallel directions (pushbroom: h_u; twisted orthographic, orthographic: both). At depth z the
// rays' points are (I + z J)(u, v) + z c, so every ray meets a line at each depth z = -1/mu of a nonzero
// real eigenvalue mu of J; the Jordan form of J gives the type (c is a small tilt, |c_i| <= 0.1, unless
// said otherwise):
//   pinhole               J = mu I, mu in [0.7, 1.5]: centre at depth -1/mu           central-finite
//   XSlit                 J = R diag(mu1, mu2) R^T, mu1 in [0.6, 0.9], mu2 in [1.3, 2]   x-slit (2 finite)
//   pencil                J = R [[mu, k], [0, mu]] R^T, mu in [0.8, 1.4], |k| in [0.3, 0.8]: one double line
//                                                                                    axial-finite
//   bilinear              J = rho [[cos w, -sin w], [sin w, cos w]], rho in [0.8, 1.3], |w| in [0.3, 0.9]:
//                         complex eigenvalues, no real line                           non-central (nominally)
//   pushbroom             J = diag(0, mu), mu in [0.7, 1.5], |c_1| in [0.3, 0.8] (oblique: |W| = |c_1|):
//                         slit along x at depth -1/mu + the line at infinity          x-slit (fin + inf)
//   twisted orthographic  J = [[0, k], [0, 0]], |k| in [0.08, 0.15]: one line at infinity   axial-infinite
//   orthographic          J = 0: parallel rays                                        central-infinite
// (R a uniform rotation of the uv plane.)
//
// EPI (the eighth type, all rays in one plane) has no Sturm class and no GlcModel: data_gen/epi_camera.h
// builds it (family glc_epi).
//
// Generic grids (camera/generic_grid.h): a RayGrid of 40 x 40 nodes over a 640 x 640 image, each node
// the ray of a parametric camera at that pixel, interpolated by the grid model in the declared class:
//   fisheye     Kannala-Brandt fisheye (camera/fisheye.h), f such that the image's half-width sees
//               [80, 100] deg, k1 in [0, 0.02]: central-finite;
//   axial       the same fisheye with an entrance pupil moving along the optical axis, origin
//               (0, 0, -e theta^2), e in [0.05, 0.15] m (a non-single-viewpoint lens): axial-finite;
//   non-central the fisheye with a tangential pupil shift, origin d (theta^2 sin phi, -theta^2 cos phi, 0)
//               - e theta^2 e3, d in [0.05, 0.1] m: the rays of each azimuth phi miss the optical axis,
//               and no line meets them all: non-central.

#include <memory>

#include "data_gen/world_camera.h"
#include "data_gen/world_options.h"
#include "ncsfm/camera/glc_classify.h"
#include "ncsfm/util/random.h"

namespace ncsfm {

// A GLC of the given type (not kEpi), as above. CHECK-fails if the drawn GLC is not of that type (not
// expected: the types are exact algebraic properties of J).
std::unique_ptr<WorldCamera> MakeGlcCamera(GlcType type, Random* rng);

enum class GridCameraKind { kFisheye, kAxial, kNonCentral };
std::unique_ptr<WorldCamera> MakeGridCamera(GridCameraKind kind, Random* rng);

}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_MODEL_FAMILIES_H_
