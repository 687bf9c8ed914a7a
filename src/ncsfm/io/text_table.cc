#include "ncsfm/io/text_table.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>
#include <utility>

namespace ncsfm {
namespace internal {
namespace {

constexpr std::size_t kReadChunk = std::size_t{1} << 20;
constexpr std::size_t kMaxQuotedLength = 40;

inline bool IsBlank(char c) { return c == ' ' || c == '\t'; }
inline bool IsSeparator(char c) { return c == ' ' || c == '\t' || c == ','; }
inline bool IsDigit(char c) { return c >= '0' && c <= '9'; }

std::string ErrnoText(int err) { return std::system_category().message(err); }

std::size_t SkipBlanks(std::string_view s, std::size_t p) {
  while (p < s.size() && IsBlank(s[p])) ++p;
  return p;
}

std::string_view TrimBlanks(std::string_view s) {
  std::size_t b = SkipBlanks(s, 0);
  std::size_t e = s.size();
  while (e > b && IsBlank(s[e - 1])) --e;
  return s.substr(b, e - b);
}

// A literal that std::from_chars found out of range: true if it is too small (|x| < 1e-300 or so),
// false if too large. `b..e` is the literal after its optional '+', fully matched by from_chars.
bool IsUnderflowLiteral(const char* b, const char* e) {
  const char* p = b;
  if (p != e && *p == '-') ++p;
  // Decimal order of magnitude of the mantissa: value in [10^(order-1), 10^order).
  long order = 0;
  bool nonzero_seen = false;
  for (; p != e && IsDigit(*p); ++p) {
    if (*p != '0') nonzero_seen = true;
    if (nonzero_seen) ++order;
  }
  if (p != e && *p == '.') {
    for (++p; p != e && IsDigit(*p); ++p) {
      if (nonzero_seen) continue;
      if (*p != '0') {
        nonzero_seen = true;
      } else {
        --order;
      }
    }
  }
  long exponent = 0;
  if (p != e && (*p == 'e' || *p == 'E')) {
    ++p;
    bool negative = false;
    if (p != e && (*p == '+' || *p == '-')) negative = *p++ == '-';
    constexpr long kSaturation = 1000000;
    for (; p != e && IsDigit(*p); ++p) {
      if (exponent < kSaturation) exponent = exponent * 10 + (*p - '0');
    }
    if (negative) exponent = -exponent;
  }
  return order + exponent < 0;
}

std::string FieldLabel(const TableSchema& schema, int field) {  // field is 1-based
  std::string label = "field " + std::to_string(field);
  if (field <= schema.num_fields && schema.field_names != nullptr) {
    label += " (";
    label += schema.field_names[field - 1];
    label += ")";
  }
  return label;
}

bool IsKnownKey(const TableSchema& schema, const std::string& key) {
  for (const std::string& k : schema.known_metadata_keys) {
    if (k == key) return true;
  }
  return false;
}

// Splits "key: value" (the text after '#'); false if the line is not metadata-shaped.
bool SplitMetadata(std::string_view text, std::string_view* key, std::string_view* value) {
  std::size_t p = SkipBlanks(text, 0);
  const std::size_t key_begin = p;
  while (p < text.size() && text[p] != ':' && !IsBlank(text[p])) ++p;
  *key = text.substr(key_begin, p - key_begin);
  if (!IsValidMetadataKey(*key)) return false;
  p = SkipBlanks(text, p);
  if (p == text.size() || text[p] != ':') return false;
  *value = TrimBlanks(text.substr(p + 1));
  return true;
}

// Reads lines from a file descriptor through a growing buffer of about kReadChunk bytes.
class FileLineSource {
 public:
  enum Result { kLine, kEnd, kLineTooLong, kReadError };
  explicit FileLineSource(int fd) : fd_(fd), buffer_(kReadChunk) {}

  Result Next(std::string_view* line, std::string* reason) {
    for (;;) {
      const char* data = buffer_.data();
      const void* nl = std::memchr(data + begin_, '\n', end_ - begin_);
      if (nl != nullptr) {
        const std::size_t pos = static_cast<const char*>(nl) - data;
        if (pos - begin_ > kMaxTableLineLength) return kLineTooLong;
        *line = std::string_view(data + begin_, pos - begin_);
        begin_ = pos + 1;
        return kLine;
      }
      if (end_ - begin_ > kMaxTableLineLength) return kLineTooLong;
      if (eof_) {
        if (begin_ == end_) return kEnd;
        *line = std::string_view(data + begin_, end_ - begin_);
        begin_ = end_;
        return kLine;
      }
      // Keep the partial line and read more behind it.
      if (begin_ > 0) {
        std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
        end_ -= begin_;
        begin_ = 0;
      }
      if (buffer_.size() - end_ < kReadChunk / 2) buffer_.resize(end_ + kReadChunk);
      ssize_t n;
      do {
        n = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
      } while (n < 0 && errno == EINTR);
      if (n < 0) {
        *reason = "read error: " + ErrnoText(errno);
        return kReadError;
      }
      if (n == 0) eof_ = true;
      end_ += static_cast<std::size_t>(n);
    }
  }

 private:
  int fd_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;
  bool eof_ = false;
};

class TextLineSource {
 public:
  enum Result { kLine, kEnd, kLineTooLong, kReadError };
  explicit TextLineSource(std::string_view text) : text_(text) {}

  Result Next(std::string_view* line, std::string* /*reason*/) {
    if (pos_ >= text_.size()) return kEnd;
    std::size_t nl = text_.find('\n', pos_);
    if (nl == std::string_view::npos) nl = text_.size();
    if (nl - pos_ > kMaxTableLineLength) return kLineTooLong;
    *line = text_.substr(pos_, nl - pos_);
    pos_ = nl + 1;
    return kLine;
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
};

class TableParser {
 public:
  TableParser(const std::string& name, const TableSchema& schema, const TableRowHandler& on_row,
              FileMetadata* metadata, std::string* error)
      : name_(name), schema_(schema), on_row_(on_row), metadata_(metadata), error_(error) {
    metadata_->clear();
  }

  template <typename Source>
  bool Run(Source* source) {
    std::string_view line;
    std::string reason;
    for (;;) {
      const auto result = source->Next(&line, &reason);
      if (result == Source::kEnd) break;
      if (line_number_ == INT_MAX) return FileError("more than " + std::to_string(INT_MAX) + " lines");
      ++line_number_;
      if (result == Source::kLineTooLong) {
        return LineError("line longer than " + std::to_string(kMaxTableLineLength) + " characters");
      }
      if (result == Source::kReadError) return FileError(reason);
      if (!ParseLine(line)) return false;
    }
    if (num_rows_ == 0) {
      return FileError(std::string(schema_.no_rows_reason) +
                       (line_number_ == 0 ? " (the file is empty)"
                                          : " (" + std::to_string(line_number_) +
                                                (line_number_ == 1 ? " line" : " lines") +
                                                ", none of them a data line)"));
    }
    return true;
  }

  bool FileError(const std::string& reason) {
    if (error_ != nullptr) *error_ = name_ + ": " + reason;
    return false;
  }

 private:
  bool LineError(const std::string& reason) {
    if (error_ != nullptr) *error_ = name_ + ":" + std::to_string(line_number_) + ": " + reason;
    return false;
  }

  bool ParseLine(std::string_view line) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_number_ == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
    const std::size_t p = SkipBlanks(line, 0);
    if (p == line.size()) return true;
    if (line[p] == '#') return num_rows_ > 0 || ParseComment(line.substr(p + 1));
    return ParseDataLine(line, p);
  }

  bool ParseComment(std::string_view text) {
    std::string_view key_view, value_view;
    if (!SplitMetadata(text, &key_view, &value_view)) return true;
    std::string key(key_view), value(value_view);
    // Only one '\r' before the '\n' is a line end. Another one (a file converted to CRLF twice: "\r\r\n")
    // would stay in the value, where the writer cannot put it back ("contains a line break").
    if (value.find('\r') != std::string::npos) {
      return LineError("metadata '" + key + "': the value contains a carriage return " + QuoteForMessage(value) +
                       " (lines end in \\n or \\r\\n)");
    }
    if (IsKnownKey(schema_, key)) {
      for (const auto& [k, line] : known_key_lines_) {
        if (k == key) {
          return LineError("metadata key '" + key + "' given twice (first on line " +
                           std::to_string(line) + ")");
        }
      }
      known_key_lines_.emplace_back(key, line_number_);
      std::string reason;
      if (schema_.check_metadata_value != nullptr && !schema_.check_metadata_value(key, value, &reason)) {
        return LineError("metadata '" + key + "': " + reason);
      }
    }
    metadata_->emplace_back(std::move(key), std::move(value));
    return true;
  }

  bool ParseDataLine(std::string_view line, std::size_t p) {
    double values[kMaxTableFields];
    const std::size_t n = line.size();
    int count = 0;
    for (;;) {
      // p is at a non-blank character or at the end of the line.
      if (p == n || line[p] == ',') {
        return LineError(FieldLabel(schema_, count + 1) +
                         ": empty (two commas in a row, or a comma at the start or end of the line)");
      }
      std::size_t q = p;
      while (q < n && !IsSeparator(line[q])) ++q;
      ++count;
      if (count <= schema_.num_fields) {
        const std::string_view token = line.substr(p, q - p);
        switch (ParseFiniteNumber(token, &values[count - 1])) {
          case NumberParse::kOk:
            break;
          case NumberParse::kNotANumber:
            return LineError(FieldLabel(schema_, count) + ": not a number " + QuoteForMessage(token));
          case NumberParse::kNotFinite:
            return LineError(FieldLabel(schema_, count) + ": not a finite number " + QuoteForMessage(token));
          case NumberParse::kOutOfRange:
            return LineError(FieldLabel(schema_, count) + ": not a finite number " + QuoteForMessage(token) +
                             " (too large for a double)");
        }
      }
      p = SkipBlanks(line, q);
      if (p == n) break;
      if (line[p] == ',') p = SkipBlanks(line, p + 1);
    }
    if (count != schema_.num_fields) {
      return LineError("expected " + std::to_string(schema_.num_fields) + " numbers, found " +
                       std::to_string(count));
    }
    std::string reason;
    if (!on_row_(values, line_number_, &reason)) {
      return LineError(reason.empty() ? std::string("row rejected") : reason);
    }
    ++num_rows_;
    return true;
  }

  const std::string& name_;
  const TableSchema& schema_;
  const TableRowHandler& on_row_;
  FileMetadata* metadata_;
  std::string* error_;
  int line_number_ = 0;
  long num_rows_ = 0;
  std::vector<std::pair<std::string, int>> known_key_lines_;
};

bool CheckSchema(const TableSchema& schema, const std::string& name, std::string* error) {
  if (schema.num_fields < 1 || schema.num_fields > kMaxTableFields) {
    if (error != nullptr) *error = name + ": internal error: bad table schema";
    return false;
  }
  return true;
}

}  // namespace

NumberParse ParseFiniteNumber(std::string_view token, double* value) {
  const char* b = token.data();
  const char* const e = b + token.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && (*b == '+' || *b == '-')) return NumberParse::kNotANumber;
  }
  const char* m = (b != e && *b == '-') ? b + 1 : b;
  if (m == e) return NumberParse::kNotANumber;
  double v = 0.0;
  if (!IsDigit(*m) && *m != '.') {
    // from_chars also reads "inf", "infinity" and "nan(...)": name those precisely.
    const auto r = std::from_chars(b, e, v, std::chars_format::general);
    if (r.ec == std::errc() && r.ptr == e && !std::isfinite(v)) return NumberParse::kNotFinite;
    return NumberParse::kNotANumber;
  }
  const auto [ptr, ec] = std::from_chars(b, e, v, std::chars_format::general);
  if (ec == std::errc::invalid_argument || ptr != e) return NumberParse::kNotANumber;
  if (ec == std::errc::result_out_of_range) {
    if (!IsUnderflowLiteral(b, e)) return NumberParse::kOutOfRange;
    v = (*b == '-') ? -0.0 : 0.0;
  }
  if (!std::isfinite(v)) return NumberParse::kNotFinite;
  *value = v;
  return NumberParse::kOk;
}

std::string QuoteForMessage(std::string_view token) {
  std::string out = "'";
  const std::size_t shown = token.size() > kMaxQuotedLength ? kMaxQuotedLength : token.size();
  for (std::size_t i = 0; i < shown; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02X", c);
      out += hex;
    }
  }
  if (shown < token.size()) out += "...";
  out += "'";
  return out;
}

void AppendNumber(double value, std::string* out) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, r.ptr);
}

bool ParseTableFile(const std::string& path, const TableSchema& schema, const TableRowHandler& on_row,
                    FileMetadata* metadata, std::string* error) {
  if (!CheckSchema(schema, path, error)) return false;
  int fd;
  do {
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  } while (fd < 0 && errno == EINTR);
  TableParser parser(path, schema, on_row, metadata, error);
  if (fd < 0) return parser.FileError("cannot open: " + ErrnoText(errno));
  FileLineSource source(fd);
  const bool ok = parser.Run(&source);
  ::close(fd);
  return ok;
}

bool ParseTableText(std::string_view text, const std::string& name, const TableSchema& schema,
                    const TableRowHandler& on_row, FileMetadata* metadata, std::string* error) {
  if (!CheckSchema(schema, name, error)) return false;
  TableParser parser(name, schema, on_row, metadata, error);
  TextLineSource source(text);
  return parser.Run(&source);
}

bool FormatTableText(const TableSchema& schema, const FileMetadata& metadata, std::size_t num_rows,
                     const TableRowSource& row_source, std::string* text, std::string* reason) {
  if (schema.num_fields < 1 || schema.num_fields > kMaxTableFields) {
    *reason = "internal error: bad table schema";
    return false;
  }
  if (num_rows == 0) {
    *reason = std::string(schema.no_rows_reason) + " to write (a file without data lines cannot be read back)";
    return false;
  }
  std::string out;
  constexpr std::size_t kTypicalNumberLength = 20;
  out.reserve(num_rows * static_cast<std::size_t>(schema.num_fields) * kTypicalNumberLength + 256);

  std::vector<std::string> known_seen;
  for (const auto& [key, value] : metadata) {
    if (!IsValidMetadataKey(key)) {
      *reason = "metadata key '" + key + "' is not valid (use one or more of A-Z a-z 0-9 _ . -)";
      return false;
    }
    if (value.find_first_of("\r\n") != std::string::npos) {
      *reason = "metadata '" + key + "': the value contains a line break";
      return false;
    }
    if (TrimBlanks(value).size() != value.size()) {
      *reason = "metadata '" + key + "': the value has leading or trailing blanks, which would not read back";
      return false;
    }
    if (IsKnownKey(schema, key)) {
      for (const std::string& k : known_seen) {
        if (k == key) {
          *reason = "metadata key '" + key + "' given twice";
          return false;
        }
      }
      known_seen.push_back(key);
      std::string why;
      if (schema.check_metadata_value != nullptr && !schema.check_metadata_value(key, value, &why)) {
        *reason = "metadata '" + key + "': " + why;
        return false;
      }
    }
    out += "# ";
    out += key;
    out += ':';
    if (!value.empty()) {
      out += ' ';
      out += value;
    }
    out += '\n';
  }
  out += '#';
  for (int f = 0; f < schema.num_fields; ++f) {
    out += ' ';
    out += schema.field_names[f];
  }
  out += '\n';

  double values[kMaxTableFields];
  for (std::size_t row = 0; row < num_rows; ++row) {
    std::string why;
    if (!row_source(row, values, &why)) {
      *reason = "row " + std::to_string(row) + ": " + why;
      return false;
    }
    for (int f = 0; f < schema.num_fields; ++f) {
      if (!std::isfinite(values[f])) {
        char shown[32];
        std::snprintf(shown, sizeof(shown), "%g", values[f]);
        *reason = "row " + std::to_string(row) + ", " + FieldLabel(schema, f + 1) + ": not a finite number (" +
                  shown + ")";
        return false;
      }
      if (f > 0) out += ' ';
      AppendNumber(values[f], &out);
    }
    out += '\n';
  }
  *text = std::move(out);
  return true;
}

}  // namespace internal
}  // namespace ncsfm
