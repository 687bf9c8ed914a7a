#ifndef NCSFM_IO_TEXT_TABLE_H_
#define NCSFM_IO_TEXT_TABLE_H_

// Internal: the lexical layer shared by the ray-correspondence files (io/ray_file.h) and the
// pixel-match files (io/match_file.h). Not part of the API; use those headers.
//
// A table file is text made of lines ending in "\n" or "\r\n" (a final line needs no newline;
// a UTF-8 byte-order mark at the very start is skipped). Per line, after dropping a trailing '\r':
//  - empty or blank (spaces and tabs only): ignored;
//  - first non-blank character '#': before the first data line, a `# key: value` line is metadata
//    (see io/file_metadata.h) and any other `#` line a comment; after it, every `#` line is a comment;
//    a metadata value that still contains a '\r' (a line ending in "\r\r\n") is an error, since it could
//    not be written back;
//  - anything else is a data line of exactly schema.num_fields numbers.
// Separators: a run of blanks (spaces, tabs), optionally containing ONE comma ("1 2", "1,2",
// "1 ,\t2" are all two fields). Leading and trailing blanks are ignored. An empty field -- two commas
// with only blanks between them, or a comma at the start or end of the line -- is an error.
// A number is a decimal floating-point literal: optional sign ('+' or '-'), digits with an optional
// '.', optional exponent ("1", "-0.5", ".5", "5.", "+1e-3", "2E+08"); std::from_chars, so the C
// locale's '.' whatever the process locale. NaN, infinities ("nan", "inf", "infinity") and literals
// too large for a double ("1e999") are errors; literals too small for a double ("1e-999") read as
// zero of the same sign, like strtod, and subnormal values are kept. Anything else in a field is an
// error ("1.0x", "0x1p3", "1,5" is two fields, "1d0", "#" inside a data line).
// Lines longer than kMaxTableLineLength characters are an error.
//
// The first problem is reported and parsing stops: problems inside fields left to right, then a
// wrong count, then what the row handler rejects. Messages are "<name>:<line>: <reason>" for a line
// (1-based line numbers counting every line), "<name>: <reason>" for the whole file (cannot open,
// read error, no data line).

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "ncsfm/io/file_metadata.h"

namespace ncsfm {
namespace internal {

inline constexpr int kMaxTableFields = 16;
inline constexpr std::size_t kMaxTableLineLength = std::size_t{1} << 20;

struct TableSchema {
  int num_fields = 0;                        // numbers per data line, 1..kMaxTableFields
  const char* const* field_names = nullptr;  // num_fields names, used in messages ("d1y")
  const char* no_rows_reason = "no data";    // reported when a file has no data line
  // Known metadata keys: each may appear at most once per file, and check_metadata_value (when
  // set) must accept its value. Other keys are kept unchecked.
  std::vector<std::string> known_metadata_keys;
  bool (*check_metadata_value)(const std::string& key, const std::string& value,
                               std::string* reason) = nullptr;
};

// Called once per data line, in file order, with schema.num_fields parsed values. Returning false
// rejects the line: parsing stops with "<name>:<line>: <*reason>".
using TableRowHandler = std::function<bool(const double* values, int line_number, std::string* reason)>;

// Parses the file at `path` in chunks (memory independent of the file size). *metadata is cleared
// and receives the metadata in file order; it is complete before the first call of on_row. On
// failure *error is set and *metadata may hold what was read before the problem.
bool ParseTableFile(const std::string& path, const TableSchema& schema, const TableRowHandler& on_row,
                    FileMetadata* metadata, std::string* error);
// The same for text in memory; `name` stands in for the path in messages.
bool ParseTableText(std::string_view text, const std::string& name, const TableSchema& schema,
                    const TableRowHandler& on_row, FileMetadata* metadata, std::string* error);

enum class NumberParse { kOk, kNotANumber, kNotFinite, kOutOfRange };
// Parses one whole field by the rules above.
NumberParse ParseFiniteNumber(std::string_view token, double* value);

// 'token' for a message: non-printable bytes as \xNN, cut to 40 characters with "...".
std::string QuoteForMessage(std::string_view token);

// Appends the shortest decimal text that reads back to exactly `value` (std::to_chars: round-trip
// exact like "%.17g", locale-independent, without %.17g's noise digits: 0.1 is "0.1").
void AppendNumber(double value, std::string* out);

// Fills values[0..num_fields) for row `row`; returns false with *reason to refuse the row.
using TableRowSource = std::function<bool(std::size_t row, double* values, std::string* reason)>;

// The text of a table file: one "# key: value" line per metadata entry, a "# <field names>"
// comment, then num_rows lines of numbers (AppendNumber) separated by single spaces, each ending
// in "\n". Refuses (false, *reason set, nothing written to *text) invalid metadata keys, values
// with line breaks or surrounding blanks (they would not read back identically), repeated or
// rejected known keys, non-finite numbers, rows the source refuses, and num_rows == 0.
bool FormatTableText(const TableSchema& schema, const FileMetadata& metadata, std::size_t num_rows,
                     const TableRowSource& row_source, std::string* text, std::string* reason);

}  // namespace internal
}  // namespace ncsfm

#endif  // NCSFM_IO_TEXT_TABLE_H_
