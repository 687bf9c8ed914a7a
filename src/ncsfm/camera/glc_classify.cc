#include "ncsfm/camera/glc_classify.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "ncsfm/camera/param_check.h"

namespace ncsfm {
namespace {

// |a b 1| over the three generators (rows), in the translation-invariant difference form.
double Det3(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a(0) - a(2)) * (b(1) - b(2)) - (a(1) - a(2)) * (b(0) - b(2));
}

Eigen::Vector3d Column(const GlcGenerators& g, int k) { return Eigen::Vector3d(g[0](k), g[1](k), g[2](k)); }

// Generator i's point on the plane z = lambda.
Eigen::Vector2d PointAtDepth(const Eigen::Vector4d& r, double lambda) {
  return lambda * r.head<2>() + (1.0 - lambda) * r.tail<2>();
}

// Direction (s - u, t - v, 1) of a generator.
Eigen::Vector3d Direction(const Eigen::Vector4d& r) { return Eigen::Vector3d(r(0) - r(2), r(1) - r(3), 1.0); }

// The line on z = lambda through the generators' (collinear) points, through the two furthest apart.
bool LineAtDepth(const GlcGenerators& g, double lambda, PluckerLine* line) {
  Eigen::Vector2d best_p = Eigen::Vector2d::Zero(), best_q = Eigen::Vector2d::Zero();
  double best = -1.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const Eigen::Vector2d p = PointAtDepth(g[i], lambda), q = PointAtDepth(g[j], lambda);
      if ((q - p).norm() > best) best = (q - p).norm(), best_p = p, best_q = q;
    }
  }
  if (!(best > 0.0)) return false;
  *line = PluckerLine::FromTwoPoints(Eigen::Vector3d(best_p.x(), best_p.y(), lambda),
                                     Eigen::Vector3d(best_q.x(), best_q.y(), lambda));
  return true;
}

// Unit normal of the plane the generator directions span (A = 0), from the most independent pair.
Eigen::Vector3d DirectionPlaneNormal(const GlcGenerators& g) {
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const Eigen::Vector3d n = Direction(g[i]).cross(Direction(g[j]));
      if (n.norm() > best.norm()) best = n;
    }
  }
  return best.normalized();
}

}  // namespace

const char* GlcTypeName(GlcType type) {
  switch (type) {
    case GlcType::kXSlit: return "xslit";
    case GlcType::kPencil: return "pencil";
    case GlcType::kPinhole: return "pinhole";
    case GlcType::kBilinear: return "bilinear";
    case GlcType::kPushbroom: return "pushbroom";
    case GlcType::kTwistedOrthographic: return "twisted-orthographic";
    case GlcType::kOrthographic: return "orthographic";
    case GlcType::kEpi: return "epi";
  }
  return "unknown";
}

std::optional<CameraClass> SturmClassOfGlcType(GlcType type) {
  switch (type) {
    case GlcType::kPinhole: return CameraClass::kCentralFinite;
    case GlcType::kOrthographic: return CameraClass::kCentralInfinite;
    case GlcType::kXSlit: return CameraClass::kXSlitFiniteFinite;
    case GlcType::kPushbroom: return CameraClass::kXSlitFiniteInfinite;
    case GlcType::kPencil: return CameraClass::kAxialFinite;
    case GlcType::kTwistedOrthographic: return CameraClass::kAxialInfinite;
    case GlcType::kBilinear: return CameraClass::kNonCentral;
    case GlcType::kEpi: return std::nullopt;
  }
  return std::nullopt;
}

GlcCharacteristic GlcCharacteristicEquation(const GlcGenerators& g) {
  const Eigen::Vector3d s = Column(g, 0), t = Column(g, 1), u = Column(g, 2), v = Column(g, 3);
  GlcCharacteristic ch;
  ch.a = Det3(s - u, t - v);
  ch.b = Det3(s, v) + Det3(u, t) - 2.0 * Det3(u, v);
  ch.c = Det3(u, v);
  ch.discriminant = ch.b * ch.b - 4.0 * ch.a * ch.c;
  double longest = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) longest = std::max(longest, (g[i] - g[j]).norm());
  }
  ch.scale = longest * longest;
  return ch;
}

bool GlcEdgeParallel(const GlcGenerators& g, double relative_tolerance) {
  const double scale = GlcCharacteristicEquation(g).scale;
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const Eigen::Vector4d e = g[i] - g[j];  // (ds, dt, du, dv)
      if (std::abs(e(0) * e(3) - e(1) * e(2)) > relative_tolerance * scale) return false;
    }
  }
  return true;
}

bool GlcOptions::IsValid(std::string* error) const {
  if (!(relative_tolerance >= 0.0 && relative_tolerance < 1.0)) {
    return internal::Fail(error, "relative_tolerance: must be in [0, 1)");
  }
  return true;
}

bool ClassifyGlc(const GlcGenerators& g, const GlcOptions& options, GlcClassification* result, std::string* error) {
  if (!options.IsValid(error)) return false;
  for (int i = 0; i < 3; ++i) {
    if (!g[i].allFinite()) {
      return internal::Fail(error, "generators[" + std::to_string(i) + "]: (s, t, u, v) must be finite");
    }
  }
  Eigen::Matrix<double, 4, 2> span;
  span << g[0] - g[2], g[1] - g[2];
  const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix<double, 4, 2>>(span).singularValues();
  if (!(sv(1) > options.relative_tolerance * sv(0))) {
    return internal::Fail(error, "generators: the three rays are affinely dependent in (s, t, u, v) and do not "
                                 "span a 2-D family of rays");
  }
  const double tol = options.relative_tolerance;
  GlcClassification out;
  out.characteristic = GlcCharacteristicEquation(g);
  out.edge_parallel = GlcEdgeParallel(g, tol);
  const GlcCharacteristic& ch = out.characteristic;
  const double zero = tol * ch.scale;
  if (std::abs(ch.a) <= zero) {
    if (std::abs(ch.b) <= zero) {
      if (std::abs(ch.c) <= zero) {
        out.type = GlcType::kEpi;
      } else {
        out.type = out.edge_parallel ? GlcType::kOrthographic : GlcType::kTwistedOrthographic;
      }
    } else {
      out.type = GlcType::kPushbroom;
      out.line_depths = {-ch.c / ch.b};
    }
  } else if (std::abs(ch.discriminant) <= tol * ch.scale * ch.scale) {
    out.type = out.edge_parallel ? GlcType::kPinhole : GlcType::kPencil;
    out.line_depths = {-ch.b / (2.0 * ch.a)};
  } else if (ch.discriminant > 0.0) {
    out.type = GlcType::kXSlit;
    // Stable quadratic roots.
    const double q = -0.5 * (ch.b + std::copysign(std::sqrt(ch.discriminant), ch.b));
    out.line_depths = {q / ch.a, ch.c / q};
    std::sort(out.line_depths.begin(), out.line_depths.end());
  } else {
    out.type = GlcType::kBilinear;
  }
  *result = out;
  return true;
}

bool GlcCanonicalFrame(const GlcGenerators& g, const GlcClassification& c, CanonicalFrame* frame, std::string* error) {
  const auto fail = [error](const std::string& what) {
    return internal::Fail(error, std::string("GLC canonical frame: ") + what);
  };
  PluckerLine line_a, line_b;
  switch (c.type) {
    case GlcType::kXSlit:
      if (c.line_depths.size() != 2 || !LineAtDepth(g, c.line_depths[0], &line_a) ||
          !LineAtDepth(g, c.line_depths[1], &line_b) || !CanonicalFrameXSlit(line_a, line_b, frame)) {
        return fail("the two slits of the XSlit GLC are degenerate");
      }
      return true;
    case GlcType::kPencil:
      if (c.line_depths.size() != 1 || !LineAtDepth(g, c.line_depths[0], &line_a) ||
          !CanonicalFrameAxialFinite(line_a, frame)) {
        return fail("the axis of the pencil GLC is degenerate");
      }
      return true;
    case GlcType::kPinhole: {
      if (c.line_depths.size() != 1) return fail("the pinhole GLC has no centre depth");
      const double depth = c.line_depths[0];
      const Eigen::Vector2d p = (PointAtDepth(g[0], depth) + PointAtDepth(g[1], depth) + PointAtDepth(g[2], depth)) / 3.0;
      if (!CanonicalFrameCentralFinite(Eigen::Vector3d(p.x(), p.y(), depth), frame)) return fail("bad centre");
      return true;
    }
    case GlcType::kPushbroom:
      if (c.line_depths.size() != 1 || !LineAtDepth(g, c.line_depths[0], &line_a) ||
          !CanonicalFrameXSlitInfinite(line_a, DirectionPlaneNormal(g), frame)) {
        return fail("the slits of the pushbroom GLC are degenerate");
      }
      return true;
    case GlcType::kOrthographic: {
      const Eigen::Vector3d d =
          Direction(g[0]).normalized() + Direction(g[1]).normalized() + Direction(g[2]).normalized();
      if (!CanonicalFrameCentralInfinite(d, frame)) return fail("bad direction");
      return true;
    }
    case GlcType::kTwistedOrthographic:
      if (!CanonicalFrameAxialInfinite(DirectionPlaneNormal(g), frame)) return fail("bad direction plane");
      return true;
    case GlcType::kBilinear:
      *frame = CanonicalFrameNonCentral();
      return true;
    case GlcType::kEpi:
      return fail("EPI (all rays lie in one plane) is degenerate and has no Sturm class");
  }
  return fail("unknown GLC type");
}

Ray GlcRayAt(const GlcGenerators& g, double alpha, double beta) {
  const Eigen::Vector4d r = alpha * g[0] + beta * g[1] + (1.0 - alpha - beta) * g[2];
  return Ray(Eigen::Vector3d(r(2), r(3), 0.0), Direction(r).normalized());
}

bool GlcRayCoordinates(const Ray& ray, Eigen::Vector4d* stuv) {
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  if (!o.allFinite() || !d.allFinite() || !(std::abs(d.z()) > 1e-15 * d.norm())) return false;
  const Eigen::Vector3d p0 = o - (o.z() / d.z()) * d;
  const Eigen::Vector3d p1 = o + ((1.0 - o.z()) / d.z()) * d;
  *stuv = Eigen::Vector4d(p1.x(), p1.y(), p0.x(), p0.y());
  return true;
}

}  // namespace ncsfm
