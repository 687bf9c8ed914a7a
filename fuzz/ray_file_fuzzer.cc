// libFuzzer target: the ray-correspondence reader (io/ray_file.h) on arbitrary bytes.
//
// Contract checked on every input:
//  - the in-memory reader (ParseRayText) and the file reader (ReadRayFile, chunked) agree: both fail
//    with the same message, or both succeed with the same rows, line numbers and metadata;
//  - a failure leaves the output empty and reports "<name>: <reason>" or "<name>:<line>: <reason>" with
//    a line number inside the input;
//  - a success has at least one row, equal-length arrays, only finite numbers, directions that are
//    nonzero and normalisable, strictly increasing line numbers that point at data lines whose tokens
//    strtod reads to the same bits, and metadata as documented (valid keys, trimmed values, known keys
//    once, a valid camera hint);
//  - whatever the reader accepts the writer writes, and it reads back bit for bit (WriteRayFile, then
//    ReadRayFile).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "ncsfm/io/ray_file.h"

namespace ncsfm {
namespace fuzzing {
namespace {

void CheckSame(const RayCorrespondences& a, const RayCorrespondences& b, bool compare_line_numbers,
               const std::string& what) {
  NCSFM_FUZZ_CHECK(a.rays1.size() == b.rays1.size() && a.rays2.size() == b.rays2.size(), what + ": row counts");
  for (std::size_t i = 0; i < a.rays1.size(); ++i) {
    NCSFM_FUZZ_CHECK(SameRay(a.rays1[i], b.rays1[i]) && SameRay(a.rays2[i], b.rays2[i]),
                     what + ": row " + std::to_string(i) + " differs");
  }
  NCSFM_FUZZ_CHECK(a.metadata == b.metadata, what + ": metadata differs");
  if (compare_line_numbers) NCSFM_FUZZ_CHECK(a.line_numbers == b.line_numbers, what + ": line numbers differ");
}

void CheckAccepted(const RayCorrespondences& data, const std::vector<std::string_view>& lines) {
  NCSFM_FUZZ_CHECK(!data.empty(), "success without a row");
  NCSFM_FUZZ_CHECK(data.rays2.size() == data.size() && data.line_numbers.size() == data.size(), "array sizes");
  int previous_line = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const std::string row = "row " + std::to_string(i);
    const Ray* rays[2] = {&data.rays1[i], &data.rays2[i]};
    double values[12];
    for (int view = 0; view < 2; ++view) {
      const Ray& ray = *rays[view];
      NCSFM_FUZZ_CHECK(ray.origin.allFinite() && ray.direction.allFinite(), row + ": not finite");
      const double squared_norm = ray.direction.squaredNorm();
      NCSFM_FUZZ_CHECK(squared_norm > 0.0 && std::isfinite(squared_norm),
                       row + ": direction " + ToText(ray.direction) + " cannot be normalised");
      NCSFM_FUZZ_CHECK(ray.direction.normalized().allFinite(), row + ": normalized() is not finite");
      for (int k = 0; k < 3; ++k) {
        values[6 * view + k] = ray.origin[k];
        values[6 * view + 3 + k] = ray.direction[k];
      }
    }
    std::string reason;
    NCSFM_FUZZ_CHECK(ValidateRayPair(data.rays1[i], data.rays2[i], &reason), row + ": " + reason);
    const int line = data.line_numbers[i];
    NCSFM_FUZZ_CHECK(line > previous_line && static_cast<std::size_t>(line) <= lines.size(),
                     row + ": line number " + std::to_string(line));
    previous_line = line;
    CheckDataLine(lines[static_cast<std::size_t>(line - 1)], line == 1, values, 12);
  }
  CheckMetadata(data.metadata, {"units", "camera", "source"});
  if (const auto hint = data.camera_hint()) NCSFM_FUZZ_CHECK(IsValidCameraHint(*hint), "camera hint '" + *hint + "'");
}

void FuzzRayFile(const uint8_t* data, std::size_t size) {
  static const std::string input_path = ScratchPath("input.rays");
  static const std::string output_path = ScratchPath("output.rays");
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string_view> lines = SplitLines(text);

  RayCorrespondences parsed;
  parsed.metadata.emplace_back("stale", "must be cleared");
  std::string error;
  const bool ok = ParseRayText(text, input_path, &parsed, &error);

  WriteBytes(input_path, data, size);
  RayCorrespondences from_file;
  std::string file_error;
  const bool file_ok = ReadRayFile(input_path, &from_file, &file_error);
  NCSFM_FUZZ_CHECK(ok == file_ok, "ParseRayText says " + std::string(ok ? "ok" : error) + ", ReadRayFile says " +
                                      (file_ok ? "ok" : file_error));
  if (!ok) {
    NCSFM_FUZZ_CHECK(error == file_error, "text: " + error + "\nfile: " + file_error);
    NCSFM_FUZZ_CHECK(parsed.empty() && parsed.rays2.empty() && parsed.metadata.empty() && parsed.line_numbers.empty(),
                     "a failed parse left data behind: " + error);
    CheckErrorMessage(error, input_path, lines.size());
    return;
  }
  CheckSame(parsed, from_file, /*compare_line_numbers=*/true, "text vs file");
  CheckAccepted(parsed, lines);

  std::string write_error;
  NCSFM_FUZZ_CHECK(WriteRayFile(output_path, parsed, &write_error), "the writer refuses what the reader accepted: " + write_error);
  RayCorrespondences again;
  std::string again_error;
  NCSFM_FUZZ_CHECK(ReadRayFile(output_path, &again, &again_error), "the written file does not read back: " + again_error);
  CheckSame(parsed, again, /*compare_line_numbers=*/false, "round trip");
  for (std::size_t i = 0; i < again.size(); ++i) {
    // The writer puts the metadata lines, one comment line, then one line per row.
    NCSFM_FUZZ_CHECK(again.line_numbers[i] == static_cast<int>(parsed.metadata.size() + 2 + i), "written line numbers");
  }
}

}  // namespace
}  // namespace fuzzing
}  // namespace ncsfm

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ncsfm::fuzzing::FuzzRayFile(data, size);
  return 0;
}
