#ifndef NCSFM_SOLVERS_REDUCED_ESSENTIAL_H_
#define NCSFM_SOLVERS_REDUCED_ESSENTIAL_H_

#include <Eigen/Core>

#include "ncsfm/classify/camera_class.h"

namespace ncsfm {

// The output of a linear essential-matrix solver (one per Sturm class, MATH.md §2-§3).
//
// Conventions (fixed in geometry/generalized_essential.h): pose cam2_from_cam1, X2 = R X1 + t;
// Sturm lines (b = a x p); E = -[t]x R; E_n = [[E, R], [R, 0]]. `matrix` is the reduced essential
// matrix, k x k (k = EssentialMatrixSize), known up to scale and sign: L2r^T matrix L1r = 0 for the
// reduced coordinates L_r of MATH.md §2 of rays expressed in the class's canonical frames (the frames
// the solver was given rays in). Any conditioning the solver applied is already undone.
struct ReducedEssential {
  CameraClass camera_class = CameraClass::kNonCentral;
  Eigen::MatrixXd matrix;
  Eigen::VectorXd unknowns;          // the distinct unknowns theta (unit norm) in the solver's order
  // x-slit parameters the solver assumed (calibrated), in the canonical frames of view 1 and view 2.
  double w1 = 0.0, y1 = 0.0, w2 = 0.0, y2 = 0.0;
  // Conditioning of the linear system: normalised singular values of the (conditioned) design matrix.
  double null_singular_value = 0.0;  // smallest: the residual of the fit
  double next_singular_value = 0.0;  // second smallest: small => nearly degenerate (e.g. planar scenes)
  int num_correspondences = 0;
};

}  // namespace ncsfm

#endif  // NCSFM_SOLVERS_REDUCED_ESSENTIAL_H_
