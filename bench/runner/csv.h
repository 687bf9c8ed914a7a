#ifndef NCSFM_BENCH_RUNNER_CSV_H_
#define NCSFM_BENCH_RUNNER_CSV_H_

#include <string>
#include <vector>

namespace ncsfm {
namespace bench {

// CSV as in RFC 4180: fields separated by commas, records by "\n"; a field containing a comma, a double quote,
// CR or LF is enclosed in double quotes with inner quotes doubled.
std::string CsvField(const std::string& field);
std::string CsvRecord(const std::vector<std::string>& fields);  // fields joined, followed by "\n"

// Numbers for CSV and tables: NaN -> "" (not computed), +-inf -> "inf" / "-inf", otherwise printf("%.*g").
std::string FormatNumber(double value, int significant_digits = 6);

// Parses RFC 4180 text (LF or CRLF line ends, quoted fields) into rows of fields. Returns false with
// *error = "line L: reason" on an unterminated quote or a character after a closing quote.
bool ParseCsv(const std::string& text, std::vector<std::vector<std::string>>* rows, std::string* error);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_CSV_H_
