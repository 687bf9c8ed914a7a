// libFuzzer target: the pixel-match reader (io/match_file.h) on arbitrary bytes.
//
// Contract checked on every input (as for ray files, fuzz/ray_file_fuzzer.cc):
//  - ParseMatchText and the chunked file reader ReadMatchFile agree (same message, or the same rows,
//    line numbers and metadata);
//  - a failure leaves the output empty and names the input and, for a line, a line inside the input;
//  - a success has at least one match, equal-length arrays, only finite coordinates, strictly increasing
//    line numbers of data lines whose tokens strtod reads to the same bits, and trimmed metadata;
//  - whatever the reader accepts the writer writes, and it reads back bit for bit.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "ncsfm/io/match_file.h"

namespace ncsfm {
namespace fuzzing {
namespace {

bool SamePixel(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return SameBits(a.x(), b.x()) && SameBits(a.y(), b.y());
}

void CheckSame(const PixelMatches& a, const PixelMatches& b, bool compare_line_numbers, const std::string& what) {
  NCSFM_FUZZ_CHECK(a.pixels1.size() == b.pixels1.size() && a.pixels2.size() == b.pixels2.size(),
                   what + ": match counts");
  for (std::size_t i = 0; i < a.pixels1.size(); ++i) {
    NCSFM_FUZZ_CHECK(SamePixel(a.pixels1[i], b.pixels1[i]) && SamePixel(a.pixels2[i], b.pixels2[i]),
                     what + ": match " + std::to_string(i) + " differs");
  }
  NCSFM_FUZZ_CHECK(a.metadata == b.metadata, what + ": metadata differs");
  if (compare_line_numbers) NCSFM_FUZZ_CHECK(a.line_numbers == b.line_numbers, what + ": line numbers differ");
}

void CheckAccepted(const PixelMatches& data, const std::vector<std::string_view>& lines) {
  NCSFM_FUZZ_CHECK(!data.empty(), "success without a match");
  NCSFM_FUZZ_CHECK(data.pixels2.size() == data.size() && data.line_numbers.size() == data.size(), "array sizes");
  int previous_line = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const std::string row = "match " + std::to_string(i);
    NCSFM_FUZZ_CHECK(data.pixels1[i].allFinite() && data.pixels2[i].allFinite(), row + ": not finite");
    const int line = data.line_numbers[i];
    NCSFM_FUZZ_CHECK(line > previous_line && static_cast<std::size_t>(line) <= lines.size(),
                     row + ": line number " + std::to_string(line));
    previous_line = line;
    const double values[4] = {data.pixels1[i].x(), data.pixels1[i].y(), data.pixels2[i].x(), data.pixels2[i].y()};
    CheckDataLine(lines[static_cast<std::size_t>(line - 1)], line == 1, values, 4);
  }
  CheckMetadata(data.metadata, {});
}

void FuzzMatchFile(const uint8_t* data, std::size_t size) {
  static const std::string input_path = ScratchPath("input.matches");
  static const std::string output_path = ScratchPath("output.matches");
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string_view> lines = SplitLines(text);

  PixelMatches parsed;
  parsed.metadata.emplace_back("stale", "must be cleared");
  std::string error;
  const bool ok = ParseMatchText(text, input_path, &parsed, &error);

  WriteBytes(input_path, data, size);
  PixelMatches from_file;
  std::string file_error;
  const bool file_ok = ReadMatchFile(input_path, &from_file, &file_error);
  NCSFM_FUZZ_CHECK(ok == file_ok, "ParseMatchText says " + std::string(ok ? "ok" : error) +
                                      ", ReadMatchFile says " + (file_ok ? "ok" : file_error));
  if (!ok) {
    NCSFM_FUZZ_CHECK(error == file_error, "text: " + error + "\nfile: " + file_error);
    NCSFM_FUZZ_CHECK(parsed.empty() && parsed.pixels2.empty() && parsed.metadata.empty() && parsed.line_numbers.empty(),
                     "a failed parse left data behind: " + error);
    CheckErrorMessage(error, input_path, lines.size());
    return;
  }
  CheckSame(parsed, from_file, /*compare_line_numbers=*/true, "text vs file");
  CheckAccepted(parsed, lines);

  std::string write_error;
  NCSFM_FUZZ_CHECK(WriteMatchFile(output_path, parsed, &write_error),
                   "the writer refuses what the reader accepted: " + write_error);
  PixelMatches again;
  std::string again_error;
  NCSFM_FUZZ_CHECK(ReadMatchFile(output_path, &again, &again_error), "the written file does not read back: " + again_error);
  CheckSame(parsed, again, /*compare_line_numbers=*/false, "round trip");
  for (std::size_t i = 0; i < again.size(); ++i) {
    NCSFM_FUZZ_CHECK(again.line_numbers[i] == static_cast<int>(parsed.metadata.size() + 2 + i), "written line numbers");
  }
}

}  // namespace
}  // namespace fuzzing
}  // namespace ncsfm

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ncsfm::fuzzing::FuzzMatchFile(data, size);
  return 0;
}
