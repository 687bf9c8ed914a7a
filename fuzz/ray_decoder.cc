#include "ray_decoder.h"

#include <cmath>

namespace ncsfm {
namespace fuzzing {
namespace {

// v - n (v.n) / (n.n): the part of v perpendicular to n (v itself if n is zero).
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& v, const Eigen::Vector3d& n) {
  const double nn = n.squaredNorm();
  return nn > 0.0 ? Eigen::Vector3d(v - n * (v.dot(n) / nn)) : v;
}

}  // namespace

CameraGeometry DecodeGeometry(FuzzedDataReader* in) {
  CameraGeometry g;
  g.structure = static_cast<RayStructure>(in->Below(kNumRayStructures));
  g.p = in->Vector3();
  g.u = in->Vector3();
  g.q = in->Vector3();
  g.v = in->Vector3();
  return g;
}

Ray RayThrough(const CameraGeometry& g, const Eigen::Vector3d& x, FuzzedDataReader* in) {
  const double s = in->Double();  // origin = x - s * direction, or the origin's place along an axis
  Eigen::Vector3d direction;
  switch (g.structure) {
    case RayStructure::kFree: {
      const Eigen::Vector3d origin = in->Vector3();
      return Ray(origin, x - origin);
    }
    case RayStructure::kThroughPoint:
      return Ray(g.p, x - g.p);
    case RayStructure::kParallel:
      direction = g.u;
      break;
    case RayStructure::kMeetLine: {
      const Eigen::Vector3d origin = g.p + s * g.u;
      return Ray(origin, x - origin);
    }
    case RayStructure::kPerpendicular:
      direction = Perpendicular(in->Vector3(), g.v);
      break;
    case RayStructure::kMeetTwoLines:
      // The ray through x meeting both lines: the planes through x containing each line meet in it.
      direction = g.u.cross(x - g.p).cross(g.v.cross(x - g.q));
      break;
    case RayStructure::kMeetLineAndInfinite:
      direction = g.u.cross(x - g.p).cross(g.v);
      break;
    case RayStructure::kInPlane: {
      const Eigen::Vector3d in_plane = g.p + Perpendicular(x - g.p, g.u.cross(g.v));
      const double a = in->Double();
      const double b = in->Double();
      direction = a * g.u + b * g.v;
      return Ray(in_plane - s * direction, direction);
    }
    case RayStructure::kOneLine: {
      const double scale = in->Double();
      return Ray(g.p + s * g.u, scale * g.u);
    }
  }
  return Ray(x - s * direction, direction);
}

std::vector<Ray> DecodeRays(const CameraGeometry& geometry, std::size_t max_rays, FuzzedDataReader* in) {
  std::vector<Ray> rays;
  while (!in->empty() && rays.size() < max_rays) {
    const int op = in->Below(16);
    if (op <= 2 && !rays.empty()) {
      const Ray& base = rays[static_cast<std::size_t>(in->Byte()) % rays.size()];
      Ray ray = base;
      if (op == 1) {
        const double shift = in->Double();
        ray = Ray(base.origin + shift * base.direction, std::abs(in->Double()) * base.direction);
      } else if (op == 2) {
        const double amount = in->Double();
        const Eigen::Vector3d origin_change = in->Vector3();
        const Eigen::Vector3d direction_change = in->Vector3();
        ray = Ray(base.origin + amount * origin_change, base.direction + amount * direction_change);
      }
      rays.push_back(ray);
    } else if (op == 3) {
      const Eigen::Vector3d origin = in->Vector3();
      rays.emplace_back(origin, in->Vector3());
    } else {
      rays.push_back(RayThrough(geometry, in->Vector3(), in));
    }
  }
  return rays;
}

}  // namespace fuzzing
}  // namespace ncsfm
