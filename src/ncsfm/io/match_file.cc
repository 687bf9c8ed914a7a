#include "ncsfm/io/match_file.h"

#include <utility>

#include "ncsfm/io/text_table.h"
#include "ncsfm/util/atomic_file.h"

namespace ncsfm {
namespace {

constexpr int kMatchFields = 4;
constexpr const char* kMatchFieldNames[kMatchFields] = {"x1", "y1", "x2", "y2"};

const internal::TableSchema& MatchSchema() {
  static const internal::TableSchema* const schema = [] {
    auto* s = new internal::TableSchema;
    s->num_fields = kMatchFields;
    s->field_names = kMatchFieldNames;
    s->no_rows_reason = "no matches";
    return s;
  }();
  return *schema;
}

bool ParseMatches(const std::string* path, const std::string* text, const std::string& name,
                  PixelMatches* out, std::string* error) {
  PixelMatches data;
  const internal::TableRowHandler on_row = [&data](const double* v, int line, std::string*) {
    data.pixels1.emplace_back(v[0], v[1]);
    data.pixels2.emplace_back(v[2], v[3]);
    data.line_numbers.push_back(line);
    return true;
  };
  const bool ok = path != nullptr
                      ? internal::ParseTableFile(*path, MatchSchema(), on_row, &data.metadata, error)
                      : internal::ParseTableText(*text, name, MatchSchema(), on_row, &data.metadata, error);
  if (!ok) {
    out->clear();
    return false;
  }
  *out = std::move(data);
  return true;
}

}  // namespace

void PixelMatches::clear() {
  pixels1.clear();
  pixels2.clear();
  metadata.clear();
  line_numbers.clear();
}

bool ReadMatchFile(const std::string& path, PixelMatches* out, std::string* error) {
  return ParseMatches(&path, nullptr, path, out, error);
}

bool ParseMatchText(const std::string& text, const std::string& name, PixelMatches* out,
                    std::string* error) {
  return ParseMatches(nullptr, &text, name, out, error);
}

bool StreamMatchFile(const std::string& path, const MatchRowCallback& on_row, FileMetadata* metadata,
                     std::string* error) {
  FileMetadata local_metadata;
  const internal::TableRowHandler handler = [&on_row](const double* v, int line, std::string* reason) {
    return on_row(Eigen::Vector2d(v[0], v[1]), Eigen::Vector2d(v[2], v[3]), line, reason);
  };
  return internal::ParseTableFile(path, MatchSchema(), handler,
                                  metadata != nullptr ? metadata : &local_metadata, error);
}

bool WriteMatchFile(const std::string& path, const PixelMatches& data, std::string* error) {
  std::string reason;
  std::string text;
  bool ok = true;
  if (data.pixels1.size() != data.pixels2.size()) {
    reason = "pixels1 has " + std::to_string(data.pixels1.size()) + " points but pixels2 has " +
             std::to_string(data.pixels2.size());
    ok = false;
  } else {
    const internal::TableRowSource rows = [&data](std::size_t i, double* v, std::string*) {
      v[0] = data.pixels1[i].x();
      v[1] = data.pixels1[i].y();
      v[2] = data.pixels2[i].x();
      v[3] = data.pixels2[i].y();
      return true;
    };
    ok = internal::FormatTableText(MatchSchema(), data.metadata, data.pixels1.size(), rows, &text, &reason);
  }
  if (!ok) {
    if (error != nullptr) *error = path + ": cannot write: " + reason;
    return false;
  }
  return WriteFileAtomically(path, text, error);
}

}  // namespace ncsfm
