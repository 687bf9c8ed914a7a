#ifndef NCSFM_IO_MATCH_FILE_H_
#define NCSFM_IO_MATCH_FILE_H_

// Pixel-match files: one match per data line, 4 numbers
//     x1 y1 x2 y2
// the pixel (x1, y1) in image 1 and (x2, y2) in image 2, in the coordinates of the camera model
// that will turn them into rays (the file does not define a pixel convention; say it in metadata,
// e.g. `# pixel_origin: corner`).
// Lexical rules, metadata and error messages are those of ray files (io/ray_file.h,
// io/text_table.h): blanks and single commas separate fields, "\r\n" is accepted, empty and '#'
// lines are ignored, `# key: value` before the first data line is metadata (no key is special
// here), "<path>:<line>: <reason>" such as "field 3 (x2): not a finite number 'inf'" or
// "expected 4 numbers, found 5". A file without a data line is an error ("no matches"). Any
// finite number is a valid coordinate (negative and sub-pixel values included).
// The library never prints, throws or exits.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/io/file_metadata.h"

namespace ncsfm {

// Row i is pixels1[i] <-> pixels2[i], read from file line line_numbers[i] (1-based, every line
// counted); rows are numbered 0, 1, ... in file order.
struct PixelMatches {
  std::vector<Eigen::Vector2d> pixels1;  // (x1, y1), image 1
  std::vector<Eigen::Vector2d> pixels2;  // (x2, y2), image 2
  FileMetadata metadata;                 // `# key: value` lines in file order
  std::vector<int> line_numbers;

  std::size_t size() const { return pixels1.size(); }
  bool empty() const { return pixels1.empty(); }
  void clear();
};

// Reads the whole file. On failure returns false with *error = "<path>:<line>: <reason>" (or
// "<path>: <reason>") and leaves *out empty.
bool ReadMatchFile(const std::string& path, PixelMatches* out, std::string* error);

// The same for text in memory; `name` replaces the path in messages.
bool ParseMatchText(const std::string& text, const std::string& name, PixelMatches* out,
                    std::string* error);

// Called once per row in file order; return false (and optionally set *reason) to stop reading.
using MatchRowCallback = std::function<bool(const Eigen::Vector2d& pixel1, const Eigen::Vector2d& pixel2,
                                            int line_number, std::string* reason)>;

// Streaming reader (memory independent of the file size). *metadata (may be nullptr) is complete
// before the first call of on_row. Rows before an offending line have already been delivered.
bool StreamMatchFile(const std::string& path, const MatchRowCallback& on_row, FileMetadata* metadata,
                     std::string* error);

// Writes metadata lines, a "# x1 y1 x2 y2" comment and one line per match (shortest round-trip
// numbers), atomically. Refuses with "<path>: cannot write: <reason>" pixels1/pixels2 of different
// sizes, zero matches, non-finite coordinates ("row 3, field 2 (y1): not a finite number (nan)")
// and metadata that would not read back identically. line_numbers is ignored.
bool WriteMatchFile(const std::string& path, const PixelMatches& data, std::string* error);

}  // namespace ncsfm

#endif  // NCSFM_IO_MATCH_FILE_H_
