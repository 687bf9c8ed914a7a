#include "ncsfm/pose/linear_relative_pose.h"

#include <utility>

#include "ncsfm/pose/pose_from_axial_essential.h"
#include "ncsfm/pose/pose_from_central_essential.h"
#include "ncsfm/pose/pose_from_noncentral_essential.h"
#include "ncsfm/pose/pose_from_xslit_essential.h"
#include "ncsfm/solvers/essential_axial_16pt.h"
#include "ncsfm/solvers/essential_axial_infinite_11pt.h"
#include "ncsfm/solvers/essential_central_8pt.h"
#include "ncsfm/solvers/essential_central_infinite_4pt.h"
#include "ncsfm/solvers/essential_noncentral_17pt.h"
#include "ncsfm/solvers/essential_xslit_13pt.h"
#include "ncsfm/solvers/essential_xslit_infinite_10pt.h"

namespace ncsfm {

namespace {

// The class's linear solver (the most specific one: MATH.md §3). *normal_matrix is filled for the axial
// and non-central classes (their candidates are polished on it) when requested.
Status SolveLinearEssential(CameraClass camera_class, const LinearRelativePoseOptions& options,
                            const std::vector<PluckerLine>& lines1, const std::vector<PluckerLine>& lines2,
                            const CanonicalFrame& frame1, const CanonicalFrame& frame2,
                            ReducedEssential* essential, Eigen::MatrixXd* normal_matrix) {
  std::vector<ReducedEssential> solutions;
  Status status;
  int n = 0;
  switch (camera_class) {
    case CameraClass::kNonCentral:
    case CameraClass::kAxialFinite:
    case CameraClass::kAxialInfinite: {
      LinearEssentialDiagnostics diagnostics;
      LinearEssentialOptions linear;
      linear.compute_normal_matrix = normal_matrix != nullptr;
      if (camera_class == CameraClass::kNonCentral) {
        n = EssentialNoncentral17pt(lines1, lines2, linear, &solutions, &diagnostics);
      } else if (camera_class == CameraClass::kAxialFinite) {
        n = EssentialAxial16pt(lines1, lines2, linear, &solutions, &diagnostics);
      } else {
        n = EssentialAxialInfinite11pt(lines1, lines2, linear, &solutions, &diagnostics);
      }
      status = diagnostics.status;
      if (n > 0 && normal_matrix) *normal_matrix = std::move(diagnostics.normal_matrix);
      break;
    }
    case CameraClass::kXSlitFiniteFinite: {
      XSlitFiniteFiniteParameters params;
      params.w1 = frame1.w;
      params.y1 = frame1.y;
      params.w2 = frame2.w;
      params.y2 = frame2.y;
      EssentialXSlit13ptDiagnostics diagnostics;
      n = EssentialXSlit13pt(lines1, lines2, options.xslit_parameters_known ? &params : nullptr, &solutions,
                             &diagnostics);
      status = diagnostics.status;
      break;
    }
    case CameraClass::kXSlitFiniteInfinite: {
      XSlitFiniteInfiniteParameters params;
      params.w1 = frame1.w;
      params.w2 = frame2.w;
      EssentialXSlitInfinite10ptDiagnostics diagnostics;
      n = EssentialXSlitInfinite10pt(lines1, lines2, options.xslit_parameters_known ? &params : nullptr,
                                     &solutions, &diagnostics);
      status = diagnostics.status;
      break;
    }
    case CameraClass::kCentralFinite:
      n = EssentialCentral8pt(lines1, lines2, &solutions, &status);
      break;
    case CameraClass::kCentralInfinite:
      n = EssentialCentralInfinite4pt(lines1, lines2, &solutions, &status);
      break;
  }
  if (n == 0 || solutions.empty()) {
    return status.ok() ? Status(StatusCode::kNoSolution, "the linear solver returned no essential matrix") : status;
  }
  *essential = solutions.front();
  return Status::Ok();
}

}  // namespace

Status LinearEssentialInCanonicalFrames(CameraClass camera_class, const LinearRelativePoseOptions& options,
                                        const std::vector<PluckerLine>& lines1,
                                        const std::vector<PluckerLine>& lines2, const CanonicalFrame& frame1,
                                        const CanonicalFrame& frame2, ReducedEssential* essential) {
  return SolveLinearEssential(camera_class, options, lines1, lines2, frame1, frame2, essential, nullptr);
}

Status LinearRelativePoseInCanonicalFrames(CameraClass camera_class, const LinearRelativePoseOptions& options,
                                           const std::vector<PluckerLine>& lines1,
                                           const std::vector<PluckerLine>& lines2, const CanonicalFrame& frame1,
                                           const CanonicalFrame& frame2, ReducedEssential* essential,
                                           std::vector<RelativePoseCandidate>* candidates) {
  candidates->clear();
  // The candidates of the axial and non-central classes are polished on the linear system's own algebraic
  // error (O(u^3), independent of N): the plain recipes of MATH.md §4 read R from partial blocks and lose
  // accuracy on short axes.
  const bool polish = camera_class == CameraClass::kNonCentral || camera_class == CameraClass::kAxialFinite ||
                      camera_class == CameraClass::kAxialInfinite;
  Eigen::MatrixXd normal_matrix;
  Status status = SolveLinearEssential(camera_class, options, lines1, lines2, frame1, frame2, essential,
                                       polish ? &normal_matrix : nullptr);
  if (!status.ok()) return status;
  switch (camera_class) {
    case CameraClass::kNonCentral:
      PoseFromNoncentralEssential(*essential, candidates);
      break;
    case CameraClass::kAxialFinite:
      PoseFromAxialEssential(*essential, candidates);
      break;
    case CameraClass::kAxialInfinite:
      PoseFromAxialInfiniteEssential(*essential, candidates);
      break;
    case CameraClass::kXSlitFiniteFinite:
    case CameraClass::kXSlitFiniteInfinite: {
      PoseFromXSlitEssentialOptions pose_options;
      pose_options.estimate_parameters = !options.xslit_parameters_known;
      pose_options.start_rotations = options.xslit_start_rotations;
      PoseFromXSlitEssential(*essential, pose_options, candidates, &status);
      break;
    }
    case CameraClass::kCentralFinite:
      PoseFromCentralFiniteEssential(*essential, candidates, &status);
      break;
    case CameraClass::kCentralInfinite:
      PoseFromCentralInfiniteEssential(*essential, candidates, &status);
      break;
  }
  if (polish) RefineCandidatesOnAlgebraicError(*essential, normal_matrix, candidates);
  if (candidates->empty()) {
    return Status(StatusCode::kNoSolution, std::string("no pose could be extracted from the ") +
                                               CameraClassName(camera_class) + " essential matrix" +
                                               (status.ok() ? "" : ": " + status.message()));
  }
  return Status::Ok();
}

}  // namespace ncsfm
