#include "bench/runner/csv.h"

#include <cmath>
#include <cstdio>

namespace ncsfm {
namespace bench {

std::string CsvField(const std::string& field) {
  if (field.find_first_of(",\"\r\n") == std::string::npos) return field;
  std::string quoted = "\"";
  for (char c : field) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string CsvRecord(const std::vector<std::string>& fields) {
  std::string line;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line += ',';
    line += CsvField(fields[i]);
  }
  return line + "\n";
}

std::string FormatNumber(double value, int significant_digits) {
  if (std::isnan(value)) return "";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", significant_digits, value);
  return buffer;
}

bool ParseCsv(const std::string& text, std::vector<std::vector<std::string>>* rows, std::string* error) {
  rows->clear();
  std::vector<std::string> row;
  std::string field;
  bool in_quotes = false, after_quote = false, row_has_content = false;
  int line = 1;
  auto end_field = [&] {
    row.push_back(field);
    field.clear();
    after_quote = false;
  };
  auto end_row = [&] {
    end_field();
    rows->push_back(row);
    row.clear();
    row_has_content = false;
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          in_quotes = false;
          after_quote = true;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == ',') {
      end_field();
      row_has_content = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      end_row();
      ++line;
    } else if (c == '"' && field.empty() && !after_quote) {
      in_quotes = true;
      row_has_content = true;
    } else if (after_quote) {
      *error = "line " + std::to_string(line) + ": character after a closing quote";
      return false;
    } else {
      field += c;
      row_has_content = true;
    }
  }
  if (in_quotes) {
    *error = "line " + std::to_string(line) + ": unterminated quoted field";
    return false;
  }
  if (row_has_content || !field.empty() || !row.empty()) end_row();
  return true;
}

}  // namespace bench
}  // namespace ncsfm
