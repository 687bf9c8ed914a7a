#include "ncsfm/pose/linear_relative_pose.h"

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

Status LinearRelativePoseInCanonicalFrames(CameraClass camera_class, const LinearRelativePoseOptions& options,
                                           const std::vector<PluckerLine>& lines1,
                                           const std::vector<PluckerLine>& lines2, const CanonicalFrame& frame1,
                                           const CanonicalFrame& frame2, ReducedEssential* essential,
                                           std::vector<RelativePoseCandidate>* candidates) {
  candidates->clear();
  std::vector<ReducedEssential> solutions;
  Status status;
  switch (camera_class) {
    case CameraClass::kNonCentral:
    case CameraClass::kAxialFinite:
    case CameraClass::kAxialInfinite: {
      LinearEssentialDiagnostics diagnostics;
      LinearEssentialOptions linear;
      // The candidates are polished on the linear system's own algebraic error (O(u^3), independent of
      // N): the plain recipes of MATH.md §4 read R from partial blocks and lose accuracy on short axes.
      linear.compute_normal_matrix = true;
      int n = 0;
      if (camera_class == CameraClass::kNonCentral) {
        n = EssentialNoncentral17pt(lines1, lines2, linear, &solutions, &diagnostics);
      } else if (camera_class == CameraClass::kAxialFinite) {
        n = EssentialAxial16pt(lines1, lines2, linear, &solutions, &diagnostics);
      } else {
        n = EssentialAxialInfinite11pt(lines1, lines2, linear, &solutions, &diagnostics);
      }
      if (n == 0) return diagnostics.status;
      *essential = solutions.front();
      if (camera_class == CameraClass::kNonCentral) {
        PoseFromNoncentralEssential(*essential, candidates);
      } else if (camera_class == CameraClass::kAxialFinite) {
        PoseFromAxialEssential(*essential, candidates);
      } else {
        PoseFromAxialInfiniteEssential(*essential, candidates);
      }
      RefineCandidatesOnAlgebraicError(*essential, diagnostics.normal_matrix, candidates);
      break;
    }
    case CameraClass::kXSlitFiniteFinite:
    case CameraClass::kXSlitFiniteInfinite: {
      int n = 0;
      if (camera_class == CameraClass::kXSlitFiniteFinite) {
        XSlitFiniteFiniteParameters params;
        params.w1 = frame1.w;
        params.y1 = frame1.y;
        params.w2 = frame2.w;
        params.y2 = frame2.y;
        EssentialXSlit13ptDiagnostics diagnostics;
        n = EssentialXSlit13pt(lines1, lines2, options.xslit_parameters_known ? &params : nullptr, &solutions,
                               &diagnostics);
        if (n == 0) return diagnostics.status;
      } else {
        XSlitFiniteInfiniteParameters params;
        params.w1 = frame1.w;
        params.w2 = frame2.w;
        EssentialXSlitInfinite10ptDiagnostics diagnostics;
        n = EssentialXSlitInfinite10pt(lines1, lines2, options.xslit_parameters_known ? &params : nullptr,
                                       &solutions, &diagnostics);
        if (n == 0) return diagnostics.status;
      }
      *essential = solutions.front();
      PoseFromXSlitEssentialOptions pose_options;
      pose_options.estimate_parameters = !options.xslit_parameters_known;
      PoseFromXSlitEssential(*essential, pose_options, candidates, &status);
      break;
    }
    case CameraClass::kCentralFinite:
    case CameraClass::kCentralInfinite: {
      const int n = camera_class == CameraClass::kCentralFinite
                        ? EssentialCentral8pt(lines1, lines2, &solutions, &status)
                        : EssentialCentralInfinite4pt(lines1, lines2, &solutions, &status);
      if (n == 0) return status;
      *essential = solutions.front();
      if (camera_class == CameraClass::kCentralFinite) {
        PoseFromCentralFiniteEssential(*essential, candidates, &status);
      } else {
        PoseFromCentralInfiniteEssential(*essential, candidates, &status);
      }
      break;
    }
  }
  if (candidates->empty()) {
    return Status(StatusCode::kNoSolution, std::string("no pose could be extracted from the ") +
                                               CameraClassName(camera_class) + " essential matrix" +
                                               (status.ok() ? "" : ": " + status.message()));
  }
  return Status::Ok();
}

}  // namespace ncsfm
