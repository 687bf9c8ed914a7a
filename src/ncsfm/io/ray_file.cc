#include "ncsfm/io/ray_file.h"

#include <cmath>
#include <utility>

#include "ncsfm/io/text_table.h"
#include "ncsfm/util/atomic_file.h"

namespace ncsfm {
namespace {

constexpr int kRayFields = 12;
constexpr const char* kRayFieldNames[kRayFields] = {"o1x", "o1y", "o1z", "d1x", "d1y", "d1z",
                                                    "o2x", "o2y", "o2z", "d2x", "d2y", "d2z"};

bool CheckRayMetadata(const std::string& key, const std::string& value, std::string* reason) {
  if (key == "camera" && !IsValidCameraHint(value)) {
    *reason = "unknown camera family " + internal::QuoteForMessage(value) +
              " (expected central, axial, x-slit or non-central)";
    return false;
  }
  return true;
}

const internal::TableSchema& RaySchema() {
  static const internal::TableSchema* const schema = [] {
    auto* s = new internal::TableSchema;
    s->num_fields = kRayFields;
    s->field_names = kRayFieldNames;
    s->no_rows_reason = "no correspondences";
    s->known_metadata_keys = {"units", "camera", "source"};
    s->check_metadata_value = &CheckRayMetadata;
    return s;
  }();
  return *schema;
}

std::string VectorText(const Eigen::Vector3d& v) {
  std::string s = "(";
  for (int i = 0; i < 3; ++i) {
    if (i > 0) s += ", ";
    internal::AppendNumber(v[i], &s);
  }
  return s + ")";
}

bool CheckDirection(const Eigen::Vector3d& d, int view, std::string* reason) {
  const double squared_norm = d.squaredNorm();
  if (squared_norm > 0.0 && std::isfinite(squared_norm)) return true;  // the hot path: no strings
  const std::string name = "view " + std::to_string(view) + " direction";
  if (d.isZero(0.0)) {
    *reason = name + " is zero";
  } else {
    *reason = name + " " + VectorText(d) + " is too " + (squared_norm == 0.0 ? "short" : "long") +
              " to normalise (its squared length " + (squared_norm == 0.0 ? "underflows" : "overflows") +
              " a double)";
  }
  return false;
}

Ray RayFromValues(const double* v) {
  return Ray(Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5]));
}

bool ParseRays(const std::string* path, const std::string* text, const std::string& name,
               RayCorrespondences* out, std::string* error) {
  RayCorrespondences data;
  const internal::TableRowHandler on_row = [&data](const double* v, int line, std::string* reason) {
    Ray ray1 = RayFromValues(v);
    Ray ray2 = RayFromValues(v + 6);
    if (!ValidateRayPair(ray1, ray2, reason)) return false;
    data.rays1.push_back(ray1);
    data.rays2.push_back(ray2);
    data.line_numbers.push_back(line);
    return true;
  };
  const bool ok = path != nullptr
                      ? internal::ParseTableFile(*path, RaySchema(), on_row, &data.metadata, error)
                      : internal::ParseTableText(*text, name, RaySchema(), on_row, &data.metadata, error);
  if (!ok) {
    out->clear();
    return false;
  }
  *out = std::move(data);
  return true;
}

}  // namespace

void RayCorrespondences::clear() {
  rays1.clear();
  rays2.clear();
  metadata.clear();
  line_numbers.clear();
}

bool IsValidCameraHint(const std::string& value) {
  return value == "central" || value == "axial" || value == "x-slit" || value == "non-central";
}

bool ValidateRayPair(const Ray& ray1, const Ray& ray2, std::string* reason) {
  const Ray* rays[2] = {&ray1, &ray2};
  for (int view = 1; view <= 2; ++view) {
    const Ray& ray = *rays[view - 1];
    if (!ray.origin.allFinite()) {
      *reason = "view " + std::to_string(view) + " origin is not finite";
      return false;
    }
    if (!ray.direction.allFinite()) {
      *reason = "view " + std::to_string(view) + " direction is not finite";
      return false;
    }
  }
  return CheckDirection(ray1.direction, 1, reason) && CheckDirection(ray2.direction, 2, reason);
}

bool ReadRayFile(const std::string& path, RayCorrespondences* out, std::string* error) {
  return ParseRays(&path, nullptr, path, out, error);
}

bool ParseRayText(const std::string& text, const std::string& name, RayCorrespondences* out,
                  std::string* error) {
  return ParseRays(nullptr, &text, name, out, error);
}

bool StreamRayFile(const std::string& path, const RayRowCallback& on_row, FileMetadata* metadata,
                   std::string* error) {
  FileMetadata local_metadata;
  FileMetadata* const md = metadata != nullptr ? metadata : &local_metadata;
  const internal::TableRowHandler handler = [&on_row](const double* v, int line, std::string* reason) {
    const Ray ray1 = RayFromValues(v);
    const Ray ray2 = RayFromValues(v + 6);
    if (!ValidateRayPair(ray1, ray2, reason)) return false;
    return on_row(ray1, ray2, line, reason);
  };
  return internal::ParseTableFile(path, RaySchema(), handler, md, error);
}

bool WriteRayFile(const std::string& path, const RayCorrespondences& data, std::string* error) {
  std::string reason;
  std::string text;
  bool ok = true;
  if (data.rays1.size() != data.rays2.size()) {
    reason = "rays1 has " + std::to_string(data.rays1.size()) + " rays but rays2 has " +
             std::to_string(data.rays2.size());
    ok = false;
  } else {
    const internal::TableRowSource rows = [&data](std::size_t i, double* v, std::string* why) {
      const Ray& r1 = data.rays1[i];
      const Ray& r2 = data.rays2[i];
      if (!ValidateRayPair(r1, r2, why)) return false;
      for (int k = 0; k < 3; ++k) {
        v[k] = r1.origin[k];
        v[3 + k] = r1.direction[k];
        v[6 + k] = r2.origin[k];
        v[9 + k] = r2.direction[k];
      }
      return true;
    };
    ok = internal::FormatTableText(RaySchema(), data.metadata, data.rays1.size(), rows, &text, &reason);
  }
  if (!ok) {
    if (error != nullptr) *error = path + ": cannot write: " + reason;
    return false;
  }
  return WriteFileAtomically(path, text, error);
}

}  // namespace ncsfm
