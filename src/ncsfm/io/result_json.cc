#include "ncsfm/io/result_json.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <exception>
#include <system_error>
#include <utility>

#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include "ncsfm/util/atomic_file.h"

namespace ncsfm {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

constexpr int kSupportedFormat = 1;
constexpr int kPoseParameters = 6;

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

bool Fail(const std::string& key, const std::string& what, std::string* reason) {
  *reason = "key " + Quoted(key) + ": " + what;
  return false;
}

// RFC 3629 UTF-8: no overlong forms, no surrogates, nothing above U+10FFFF.
bool IsValidUtf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const auto* const end = p + s.size();
  while (p < end) {
    const unsigned c = *p;
    int extra;
    unsigned min_code;
    unsigned code;
    if (c < 0x80) {
      ++p;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1, min_code = 0x80, code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2, min_code = 0x800, code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3, min_code = 0x10000, code = c & 0x07;
    } else {
      return false;
    }
    if (end - p <= extra) return false;
    for (int i = 1; i <= extra; ++i) {
      if ((p[i] & 0xC0) != 0x80) return false;
      code = (code << 6) | (p[i] & 0x3F);
    }
    if (code < min_code || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    p += extra + 1;
  }
  return true;
}

bool CheckText(const std::string& key, const std::string& value, std::string* reason) {
  return IsValidUtf8(value) || Fail(key, "not valid UTF-8", reason);
}

// Essential-matrix size of a family name, 0 if the name is not a family.
int FamilyEssentialSize(const std::string& family) {
  for (const CameraClass c : kAllCameraClasses) {
    if (family == CameraFamilyName(c)) return EssentialMatrixSize(c);
  }
  return 0;
}

bool CheckFinite(const std::string& key, const Eigen::MatrixXd& m, std::string* reason) {
  return m.allFinite() || Fail(key, "contains a number that is not finite", reason);
}

bool CheckFinite(const std::string& key, double v, std::string* reason) {
  return std::isfinite(v) || Fail(key, "not a finite number", reason);
}

// ---- Writing.

OrderedJson MatrixToJson(const Eigen::MatrixXd& m) {
  OrderedJson rows = OrderedJson::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    OrderedJson row = OrderedJson::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

OrderedJson ToJson(const CalibrationResult& r) {
  OrderedJson j;
  j["format"] = r.format;
  j["camera_class"] = r.camera_class;
  if (!r.camera_class_detail.empty()) j["camera_class_detail"] = r.camera_class_detail;
  j["essential_size"] = r.essential_size;
  j["rotation"] = MatrixToJson(r.rotation);
  j["translation"] = OrderedJson::array({r.translation.x(), r.translation.y(), r.translation.z()});
  j["num_correspondences"] = r.num_correspondences;
  j["num_inliers"] = r.num_inliers;
  j["inliers"] = r.inliers;
  j["rms_angular_error_deg"] = r.rms_angular_error_deg;
  if (r.translation_scale_observable.has_value()) {
    j["translation_scale_observable"] = *r.translation_scale_observable;
  }
  if (!r.unobservable.empty()) j["unobservable"] = r.unobservable;
  if (r.covariance.has_value()) j["covariance"] = MatrixToJson(*r.covariance);
  if (r.reduced_essential.has_value()) j["reduced_essential"] = MatrixToJson(*r.reduced_essential);
  if (r.xslit.has_value()) {
    OrderedJson x;
    x["w1"] = r.xslit->w1;
    x["y1"] = r.xslit->y1;
    x["w2"] = r.xslit->w2;
    x["y2"] = r.xslit->y2;
    j["xslit"] = std::move(x);
  }
  if (r.scene_plane.has_value()) {
    OrderedJson p;
    const Eigen::Vector3d& n = r.scene_plane->normal;
    p["normal"] = OrderedJson::array({n.x(), n.y(), n.z()});
    p["distance"] = r.scene_plane->distance;
    j["scene_plane"] = std::move(p);
  }
  if (!r.timings_ms.empty()) {
    OrderedJson t = OrderedJson::object();
    for (const auto& [stage, ms] : r.timings_ms) t[stage] = ms;
    j["timings_ms"] = std::move(t);
  }
  if (!r.version.empty()) j["version"] = r.version;
  if (!r.message.empty()) j["message"] = r.message;
  return j;
}

// Pretty printer: like dump(2), but an array of scalars stays on one line ("[1.0, 0.0, 0.0]"), so
// a rotation reads as three rows. Scalars (and their escaping, and number formatting) come from
// nlohmann's own dump.
bool IsScalarArray(const OrderedJson& j) {
  if (!j.is_array()) return false;
  for (const OrderedJson& x : j) {
    if (x.is_structured()) return false;
  }
  return true;
}

void AppendPretty(const OrderedJson& j, int indent, std::string* out) {
  constexpr int kIndent = 2;
  const std::string inner(static_cast<std::size_t>(indent + kIndent), ' ');
  const std::string outer(static_cast<std::size_t>(indent), ' ');
  if (j.is_object() && !j.empty()) {
    *out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) *out += ",\n";
      first = false;
      *out += inner + OrderedJson(it.key()).dump() + ": ";
      AppendPretty(it.value(), indent + kIndent, out);
    }
    *out += "\n" + outer + "}";
  } else if (j.is_array() && !j.empty() && !IsScalarArray(j)) {
    *out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i > 0) *out += ",\n";
      *out += inner;
      AppendPretty(j[i], indent + kIndent, out);
    }
    *out += "\n" + outer + "]";
  } else if (j.is_array()) {
    *out += "[";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i > 0) *out += ", ";
      *out += j[i].dump();
    }
    *out += "]";
  } else {
    *out += j.dump();
  }
}

// "[json.exception.parse_error.101] parse error at ..." -> "parse error at ...".
std::string WithoutExceptionId(const std::string& what) {
  const std::string::size_type bracket = what.find("] ");
  return what.compare(0, 1, "[") == 0 && bracket != std::string::npos ? what.substr(bracket + 2) : what;
}

// ---- Reading.

const Json* Find(const Json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

bool GetInt(const Json& v, const std::string& key, int* out, std::string* reason) {
  if (v.is_number_unsigned()) {
    const std::uint64_t u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(INT_MAX)) return Fail(key, "integer out of range", reason);
    *out = static_cast<int>(u);
    return true;
  }
  if (v.is_number_integer()) {
    const std::int64_t i = v.get<std::int64_t>();
    if (i < INT_MIN || i > INT_MAX) return Fail(key, "integer out of range", reason);
    *out = static_cast<int>(i);
    return true;
  }
  return Fail(key, "expected an integer", reason);
}

bool GetNumber(const Json& v, const std::string& key, double* out, std::string* reason) {
  if (!v.is_number()) return Fail(key, "expected a number", reason);
  *out = v.get<double>();
  return CheckFinite(key, *out, reason);
}

bool GetString(const Json& v, const std::string& key, std::string* out, std::string* reason) {
  if (!v.is_string()) return Fail(key, "expected a string", reason);
  *out = v.get<std::string>();
  return true;
}

// rows x cols numbers as a list of rows; rows < 0 means "square, any size from 1 to 6".
bool GetMatrix(const Json& v, const std::string& key, int rows, int cols, Eigen::MatrixXd* out,
               std::string* reason) {
  const std::string shape = rows < 0 ? std::string("a square list of rows of numbers")
                                     : std::to_string(rows) + " rows of " + std::to_string(cols) + " numbers";
  if (!v.is_array()) return Fail(key, "expected " + shape, reason);
  const int n = static_cast<int>(v.size());
  if (rows < 0) {
    constexpr int kMaxSquareSize = 6;
    if (n < 1 || n > kMaxSquareSize) return Fail(key, "expected " + shape + " (1 to 6 rows)", reason);
    rows = cols = n;
  }
  if (n != rows) return Fail(key, "expected " + shape + ", found " + std::to_string(n) + " rows", reason);
  out->resize(rows, cols);
  for (int i = 0; i < rows; ++i) {
    const Json& row = v[static_cast<std::size_t>(i)];
    if (!row.is_array() || static_cast<int>(row.size()) != cols) {
      return Fail(key, "expected " + shape + " (row " + std::to_string(i + 1) + " is not a list of " +
                           std::to_string(cols) + ")",
                  reason);
    }
    for (int j = 0; j < cols; ++j) {
      const Json& x = row[static_cast<std::size_t>(j)];
      if (!x.is_number()) {
        return Fail(key, "row " + std::to_string(i + 1) + ", column " + std::to_string(j + 1) +
                             ": expected a number", reason);
      }
      (*out)(i, j) = x.get<double>();
    }
  }
  return CheckFinite(key, *out, reason);
}

bool FromJson(const Json& j, CalibrationResult* r, std::string* reason) {
  if (!j.is_object()) {
    *reason = "expected a JSON object at the top level";
    return false;
  }
  const char* const kRequired[] = {"format",      "camera_class",        "essential_size",
                                   "rotation",    "translation",         "num_correspondences",
                                   "num_inliers", "inliers",             "rms_angular_error_deg"};
  for (const char* key : kRequired) {
    if (Find(j, key) == nullptr) return Fail(key, "missing", reason);
  }
  if (!GetInt(j["format"], "format", &r->format, reason)) return false;
  if (r->format != kSupportedFormat) {
    return Fail("format", "unsupported format " + std::to_string(r->format) + " (this reader knows " +
                              std::to_string(kSupportedFormat) + ")",
                reason);
  }
  if (!GetString(j["camera_class"], "camera_class", &r->camera_class, reason)) return false;
  if (!GetInt(j["essential_size"], "essential_size", &r->essential_size, reason)) return false;
  Eigen::MatrixXd m;
  if (!GetMatrix(j["rotation"], "rotation", 3, 3, &m, reason)) return false;
  r->rotation = m;
  const Json& translation = j["translation"];
  if (!translation.is_array() || translation.size() != 3) {
    return Fail("translation", "expected a list of 3 numbers", reason);
  }
  for (int i = 0; i < 3; ++i) {
    if (!GetNumber(translation[static_cast<std::size_t>(i)], "translation", &r->translation[i], reason)) {
      return false;
    }
  }
  if (!GetInt(j["num_correspondences"], "num_correspondences", &r->num_correspondences, reason)) return false;
  if (!GetInt(j["num_inliers"], "num_inliers", &r->num_inliers, reason)) return false;
  const Json& inliers = j["inliers"];
  if (!inliers.is_array()) return Fail("inliers", "expected a list of integers", reason);
  r->inliers.resize(inliers.size());
  for (std::size_t i = 0; i < inliers.size(); ++i) {
    if (!GetInt(inliers[i], "inliers", &r->inliers[i], reason)) {
      return Fail("inliers", "entry " + std::to_string(i) + ": expected an integer", reason);
    }
  }
  if (!GetNumber(j["rms_angular_error_deg"], "rms_angular_error_deg", &r->rms_angular_error_deg, reason)) {
    return false;
  }

  if (const Json* v = Find(j, "camera_class_detail")) {
    if (!GetString(*v, "camera_class_detail", &r->camera_class_detail, reason)) return false;
  }
  if (const Json* v = Find(j, "translation_scale_observable")) {
    if (!v->is_boolean()) return Fail("translation_scale_observable", "expected true or false", reason);
    r->translation_scale_observable = v->get<bool>();
  }
  if (const Json* v = Find(j, "unobservable")) {
    if (!v->is_array()) return Fail("unobservable", "expected a list of strings", reason);
    for (const Json& s : *v) {
      if (!s.is_string()) return Fail("unobservable", "expected a list of strings", reason);
      r->unobservable.push_back(s.get<std::string>());
    }
  }
  if (const Json* v = Find(j, "covariance")) {
    if (!GetMatrix(*v, "covariance", kPoseParameters, kPoseParameters, &m, reason)) return false;
    r->covariance = m;
  }
  if (const Json* v = Find(j, "reduced_essential")) {
    if (!GetMatrix(*v, "reduced_essential", -1, -1, &m, reason)) return false;
    r->reduced_essential = m;
  }
  if (const Json* v = Find(j, "xslit")) {
    if (!v->is_object()) return Fail("xslit", "expected an object with w1, y1, w2, y2", reason);
    CalibrationResult::XSlit x;
    const std::pair<const char*, double*> fields[] = {{"w1", &x.w1}, {"y1", &x.y1}, {"w2", &x.w2}, {"y2", &x.y2}};
    for (const auto& [name, dst] : fields) {
      const std::string key = std::string("xslit.") + name;
      const Json* f = Find(*v, name);
      if (f == nullptr) return Fail(key, "missing", reason);
      if (!GetNumber(*f, key, dst, reason)) return false;
    }
    r->xslit = x;
  }
  if (const Json* v = Find(j, "scene_plane")) {
    if (!v->is_object()) return Fail("scene_plane", "expected an object with normal and distance", reason);
    CalibrationResult::Plane p;
    const Json* normal = Find(*v, "normal");
    if (normal == nullptr) return Fail("scene_plane.normal", "missing", reason);
    if (!normal->is_array() || normal->size() != 3) return Fail("scene_plane.normal", "expected 3 numbers", reason);
    for (int k = 0; k < 3; ++k) {
      if (!GetNumber((*normal)[k], "scene_plane.normal", &p.normal(k), reason)) return false;
    }
    const Json* distance = Find(*v, "distance");
    if (distance == nullptr) return Fail("scene_plane.distance", "missing", reason);
    if (!GetNumber(*distance, "scene_plane.distance", &p.distance, reason)) return false;
    r->scene_plane = p;
  }
  if (const Json* v = Find(j, "timings_ms")) {
    if (!v->is_object()) return Fail("timings_ms", "expected an object of numbers", reason);
    for (auto it = v->begin(); it != v->end(); ++it) {
      double ms = 0.0;
      if (!GetNumber(it.value(), "timings_ms." + it.key(), &ms, reason)) return false;
      r->timings_ms[it.key()] = ms;
    }
  }
  if (const Json* v = Find(j, "version")) {
    if (!GetString(*v, "version", &r->version, reason)) return false;
  }
  if (const Json* v = Find(j, "message")) {
    if (!GetString(*v, "message", &r->message, reason)) return false;
  }
  return ValidateCalibrationResult(*r, reason);
}

bool ReadWholeFile(const std::string& path, std::string* contents, std::string* error) {
  int fd;
  do {
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) {
    *error = path + ": cannot open: " + std::system_category().message(errno);
    return false;
  }
  contents->clear();
  constexpr std::size_t kChunk = std::size_t{1} << 16;
  char buffer[kChunk];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, kChunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      *error = path + ": read error: " + std::system_category().message(errno);
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    contents->append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return true;
}

}  // namespace

void CalibrationResult::SetCameraClass(CameraClass c) {
  camera_class = CameraFamilyName(c);
  camera_class_detail = CameraClassName(c);
  essential_size = EssentialMatrixSize(c);
}

std::optional<CameraClass> CalibrationResult::DetailedCameraClass() const {
  return CameraClassFromName(camera_class_detail);
}

bool ValidateCalibrationResult(const CalibrationResult& r, std::string* reason) {
  if (r.format != kSupportedFormat) {
    return Fail("format", "must be " + std::to_string(kSupportedFormat) + ", not " + std::to_string(r.format),
                reason);
  }
  const int family_size = FamilyEssentialSize(r.camera_class);
  if (family_size == 0) {
    return Fail("camera_class",
                "unknown camera family " + Quoted(r.camera_class) +
                    " (expected central, axial, x-slit or non-central)",
                reason);
  }
  if (!r.camera_class_detail.empty()) {
    const std::optional<CameraClass> detail = CameraClassFromName(r.camera_class_detail);
    if (!detail.has_value()) {
      return Fail("camera_class_detail", "unknown camera class " + Quoted(r.camera_class_detail), reason);
    }
    if (r.camera_class != CameraFamilyName(*detail)) {
      return Fail("camera_class_detail", Quoted(r.camera_class_detail) + " is not of family " +
                                             Quoted(r.camera_class), reason);
    }
  }
  if (r.essential_size != family_size) {
    return Fail("essential_size", std::to_string(r.essential_size) + ", but the " + Quoted(r.camera_class) +
                                      " family has a " + std::to_string(family_size) + "x" +
                                      std::to_string(family_size) + " essential matrix",
                reason);
  }
  if (!CheckFinite("rotation", r.rotation, reason)) return false;
  const double orthonormality_error = (r.rotation.transpose() * r.rotation - Eigen::Matrix3d::Identity())
                                          .cwiseAbs()
                                          .maxCoeff();
  if (orthonormality_error > kRotationTolerance || r.rotation.determinant() <= 0.0) {
    return Fail("rotation", "not a rotation matrix (max |R^T R - I| = " + std::to_string(orthonormality_error) +
                                ", det = " + std::to_string(r.rotation.determinant()) + ")",
                reason);
  }
  if (!CheckFinite("translation", r.translation, reason)) return false;
  if (r.num_correspondences < 0) return Fail("num_correspondences", "negative", reason);
  if (r.num_inliers < 0 || r.num_inliers > r.num_correspondences) {
    return Fail("num_inliers", std::to_string(r.num_inliers) + " is not in [0, num_correspondences = " +
                                   std::to_string(r.num_correspondences) + "]",
                reason);
  }
  if (static_cast<std::size_t>(r.num_inliers) != r.inliers.size()) {
    return Fail("num_inliers", std::to_string(r.num_inliers) + ", but 'inliers' has " +
                                   std::to_string(r.inliers.size()) + " entries",
                reason);
  }
  for (std::size_t i = 0; i < r.inliers.size(); ++i) {
    const int index = r.inliers[i];
    if (index < 0 || index >= r.num_correspondences) {
      return Fail("inliers", "entry " + std::to_string(i) + " = " + std::to_string(index) +
                                 " is not a data-line index in [0, " + std::to_string(r.num_correspondences) +
                                 ")",
                  reason);
    }
    if (i > 0 && index <= r.inliers[i - 1]) {
      return Fail("inliers", "not strictly increasing at entry " + std::to_string(i), reason);
    }
  }
  if (!CheckFinite("rms_angular_error_deg", r.rms_angular_error_deg, reason)) return false;
  if (r.rms_angular_error_deg < 0.0) return Fail("rms_angular_error_deg", "negative", reason);
  for (const std::string& u : r.unobservable) {
    if (u.empty()) return Fail("unobservable", "empty string", reason);
    if (!CheckText("unobservable", u, reason)) return false;
  }
  if (r.covariance.has_value() && !CheckFinite("covariance", *r.covariance, reason)) return false;
  if (r.reduced_essential.has_value()) {
    const Eigen::MatrixXd& e = *r.reduced_essential;
    if (e.rows() != r.essential_size || e.cols() != r.essential_size) {
      return Fail("reduced_essential", "is " + std::to_string(e.rows()) + "x" + std::to_string(e.cols()) +
                                           ", expected essential_size x essential_size = " +
                                           std::to_string(r.essential_size) + "x" +
                                           std::to_string(r.essential_size),
                  reason);
    }
    if (!CheckFinite("reduced_essential", e, reason)) return false;
  }
  if (r.xslit.has_value()) {
    const CalibrationResult::XSlit& x = *r.xslit;
    if (!std::isfinite(x.w1) || !std::isfinite(x.y1) || !std::isfinite(x.w2) || !std::isfinite(x.y2)) {
      return Fail("xslit", "contains a number that is not finite", reason);
    }
  }
  if (r.scene_plane.has_value()) {
    const CalibrationResult::Plane& p = *r.scene_plane;
    if (!p.normal.allFinite() || !std::isfinite(p.distance)) {
      return Fail("scene_plane", "contains a number that is not finite", reason);
    }
    if (std::abs(p.normal.norm() - 1.0) > kRotationTolerance) {
      return Fail("scene_plane.normal", "is not of unit length (|n| = " + std::to_string(p.normal.norm()) + ")",
                  reason);
    }
  }
  for (const auto& [stage, ms] : r.timings_ms) {
    if (stage.empty()) return Fail("timings_ms", "empty stage name", reason);
    if (!CheckText("timings_ms", stage, reason)) return false;
    if (!std::isfinite(ms) || ms < 0.0) {
      return Fail("timings_ms." + stage, "not a finite number >= 0", reason);
    }
  }
  return CheckText("version", r.version, reason) && CheckText("message", r.message, reason);
}

bool FormatCalibrationResult(const CalibrationResult& result, std::string* json, std::string* error) {
  std::string reason;
  if (!ValidateCalibrationResult(result, &reason)) {
    if (error != nullptr) *error = reason;
    return false;
  }
  std::string text;
  try {
    AppendPretty(ToJson(result), 0, &text);
  } catch (const std::exception& e) {  // not expected after validation; never let it escape
    if (error != nullptr) *error = std::string("cannot serialise: ") + WithoutExceptionId(e.what());
    return false;
  }
  *json = std::move(text) + "\n";
  return true;
}

bool WriteCalibrationResult(const std::string& path, const CalibrationResult& result, std::string* error) {
  std::string json, reason;
  if (!FormatCalibrationResult(result, &json, &reason)) {
    if (error != nullptr) *error = path + ": cannot write: " + reason;
    return false;
  }
  return WriteFileAtomically(path, json, error);
}

bool ParseCalibrationResult(const std::string& json, const std::string& name, CalibrationResult* out,
                            std::string* error) {
  *out = CalibrationResult();
  Json root;
  try {
    root = Json::parse(json);
  } catch (const std::exception& e) {  // parse_error (with line and column), out_of_range (overflow)
    if (error != nullptr) *error = name + ": invalid JSON: " + WithoutExceptionId(e.what());
    return false;
  }
  CalibrationResult result;
  std::string reason;
  bool ok = false;
  try {
    ok = FromJson(root, &result, &reason);
  } catch (const std::exception& e) {  // FromJson checks types first; this is a last line of defence
    reason = "unexpected JSON content: " + WithoutExceptionId(e.what());
  }
  if (!ok) {
    if (error != nullptr) *error = name + ": " + reason;
    return false;
  }
  *out = std::move(result);
  return true;
}

bool ReadCalibrationResult(const std::string& path, CalibrationResult* out, std::string* error) {
  std::string text, local_error;
  std::string* const err = error != nullptr ? error : &local_error;
  if (!ReadWholeFile(path, &text, err)) {
    *out = CalibrationResult();
    return false;
  }
  return ParseCalibrationResult(text, path, out, error);
}

}  // namespace ncsfm
