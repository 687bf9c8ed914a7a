#include "ncsfm/classify/camera_class.h"

namespace ncsfm {

const char* CameraClassName(CameraClass c) {
  switch (c) {
    case CameraClass::kCentralFinite: return "central-finite";
    case CameraClass::kCentralInfinite: return "central-infinite";
    case CameraClass::kAxialFinite: return "axial-finite";
    case CameraClass::kAxialInfinite: return "axial-infinite";
    case CameraClass::kXSlitFiniteFinite: return "x-slit-finite-finite";
    case CameraClass::kXSlitFiniteInfinite: return "x-slit-finite-infinite";
    case CameraClass::kNonCentral: return "non-central";
  }
  return "unknown";
}

std::optional<CameraClass> CameraClassFromName(const std::string& name) {
  for (CameraClass c : kAllCameraClasses) {
    if (name == CameraClassName(c)) return c;
  }
  return std::nullopt;
}

const char* CameraFamilyName(CameraClass c) {
  switch (c) {
    case CameraClass::kCentralFinite:
    case CameraClass::kCentralInfinite: return "central";
    case CameraClass::kAxialFinite:
    case CameraClass::kAxialInfinite: return "axial";
    case CameraClass::kXSlitFiniteFinite:
    case CameraClass::kXSlitFiniteInfinite: return "x-slit";
    case CameraClass::kNonCentral: return "non-central";
  }
  return "unknown";
}

int EssentialMatrixSize(CameraClass c) {
  switch (c) {
    case CameraClass::kCentralFinite:
    case CameraClass::kCentralInfinite: return 3;
    case CameraClass::kAxialFinite:
    case CameraClass::kAxialInfinite: return 5;
    case CameraClass::kXSlitFiniteFinite:
    case CameraClass::kXSlitFiniteInfinite: return 4;
    case CameraClass::kNonCentral: return 6;
  }
  return 0;
}

int NumEssentialUnknowns(CameraClass c) {
  switch (c) {
    case CameraClass::kCentralFinite: return 9;
    case CameraClass::kCentralInfinite: return 5;
    case CameraClass::kAxialFinite: return 17;
    case CameraClass::kAxialInfinite: return 12;
    case CameraClass::kXSlitFiniteFinite: return 14;
    case CameraClass::kXSlitFiniteInfinite: return 11;
    case CameraClass::kNonCentral: return 18;
  }
  return 0;
}

bool IsScaleObservable(CameraClass c) {
  return c != CameraClass::kCentralFinite && c != CameraClass::kCentralInfinite;
}

}  // namespace ncsfm
