#ifndef NCSFM_IO_RAY_FILE_H_
#define NCSFM_IO_RAY_FILE_H_

// Two-view ray-correspondence files, format 1 (shared/RAYFILE.md), usually named `*.rays`.
//
// Format. One correspondence per data line, 12 numbers:
//     o1x o1y o1z  d1x d1y d1z   o2x o2y o2z  d2x d2y d2z
// o1, d1: origin and direction of the ray in view 1, in the camera's local frame at view 1;
// o2, d2 likewise for view 2. The ray is the half-line o + s d, s > 0; directions need not be
// unit length and are kept exactly as written (the reader does not normalise them).
// Lexical rules (io/text_table.h has the full statement):
//  - separators are blanks (spaces, tabs) and single commas, in any mix: "1 2", "1,2", "1 , 2";
//    an empty field (",,", or a comma at the start or end of a line) is an error;
//  - "\n" or "\r\n" line ends; a UTF-8 byte-order mark at the start is skipped;
//  - empty/blank lines and lines whose first non-blank character is '#' are ignored;
//  - `# key: value` lines before the first data line are metadata, kept in file order (known keys:
//    `units`, `camera`, `source`; unknown keys are kept too); after the first data line a '#' line
//    is only a comment;
//  - numbers are decimal literals read with std::from_chars (locale-independent); a literal too
//    small for a double ("1e-999") reads as 0, subnormals are kept.
// Errors (the reader stops at the first and reads nothing further):
//  - a data line with a count other than 12 ("expected 12 numbers, found 11");
//  - a field that is not a number ("field 5 (d1y): not a number '1.0x'") or not finite
//    ("field 5 (d1y): not a finite number 'nan'", 'inf', '1e999');
//  - a zero direction ("view 2 direction is zero"), or one whose squared length underflows or
//    overflows a double, so that it cannot be normalised (e.g. (1e-200, 0, 0));
//  - metadata `camera` not one of central, axial, x-slit, non-central; a known key given twice; a
//    metadata value containing a carriage return other than the line end;
//  - a line longer than 1 MiB; the file missing or unreadable; no data line at all
//    ("no correspondences").
// Messages are "<path>:<line>: <reason>" (1-based line number of the offending line, counting
// every line) or "<path>: <reason>" for the file as a whole ("cannot open: No such file or
// directory", "no correspondences (the file is empty)").
//
// The library never prints, throws or exits; every function reports through its return value.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/io/file_metadata.h"

namespace ncsfm {

// The contents of a ray file. Row i is rays1[i] <-> rays2[i], read from file line line_numbers[i]
// (1-based, counting every line, as in error messages). Row indices are the 0-based data-line
// indices used by result files ("inliers").
struct RayCorrespondences {
  std::vector<Ray> rays1;  // view 1, local frame of view 1
  std::vector<Ray> rays2;  // view 2, local frame of view 2
  FileMetadata metadata;   // `# key: value` lines in file order, unknown keys included
  std::vector<int> line_numbers;

  std::size_t size() const { return rays1.size(); }
  bool empty() const { return rays1.empty(); }
  void clear();

  // Known metadata keys (std::nullopt when absent).
  std::optional<std::string> units() const { return FindMetadata(metadata, "units"); }
  // "central", "axial", "x-slit" or "non-central" (validated by the reader and the writer).
  std::optional<std::string> camera_hint() const { return FindMetadata(metadata, "camera"); }
  std::optional<std::string> source() const { return FindMetadata(metadata, "source"); }
};

// Whether `value` is an allowed `camera` hint: "central", "axial", "x-slit" or "non-central".
bool IsValidCameraHint(const std::string& value);

// Checks one correspondence the way the reader does: finite numbers, directions that are nonzero
// and can be normalised. On failure *reason names the view ("view 2 direction is zero").
bool ValidateRayPair(const Ray& ray1, const Ray& ray2, std::string* reason);

// Reads the whole file. On success *out holds every row and the metadata. On failure returns
// false, sets *error ("<path>:<line>: <reason>") and leaves *out empty: nothing is half-read.
bool ReadRayFile(const std::string& path, RayCorrespondences* out, std::string* error);

// The same for text in memory (tests, fuzzers, embedded data); `name` replaces the path in messages.
bool ParseRayText(const std::string& text, const std::string& name, RayCorrespondences* out,
                  std::string* error);

// Called once per valid row, in file order; line_number as in RayCorrespondences. Return false to
// stop: StreamRayFile then fails with "<path>:<line>: <*reason>" ("row rejected" if left empty).
using RayRowCallback =
    std::function<bool(const Ray& ray1, const Ray& ray2, int line_number, std::string* reason)>;

// Streaming reader for large files: reads the file in chunks and hands over one row at a time, so
// memory stays independent of the file size. *metadata (may be nullptr) is cleared and is complete
// before the first call of on_row. Errors as for ReadRayFile, but rows before the offending line
// have already been delivered: a caller that must not act on partial data collects and commits
// only when this returns true.
bool StreamRayFile(const std::string& path, const RayRowCallback& on_row, FileMetadata* metadata,
                   std::string* error);

// Writes `data` as a format-1 file: the metadata lines in order, a "# o1x ... d2z" comment, then
// one line per row with the numbers in shortest round-trip form (std::to_chars; reads back bit
// for bit, independent of the locale). Atomic (util/atomic_file.h): `path` ends up either
// untouched or completely written. line_numbers is ignored. Refuses, with *error =
// "<path>: cannot write: <reason>", rays1/rays2 of different sizes, zero rows, rows that fail
// ValidateRayPair ("row 7: view 1 direction is zero"; 0-based row index), and metadata that
// would not read back identically (invalid key, line break or surrounding blanks in a value,
// invalid `camera` hint, a known key twice).
bool WriteRayFile(const std::string& path, const RayCorrespondences& data, std::string* error);

}  // namespace ncsfm

#endif  // NCSFM_IO_RAY_FILE_H_
