#ifndef NCSFM_UTIL_ATOMIC_FILE_H_
#define NCSFM_UTIL_ATOMIC_FILE_H_

#include <string>

namespace ncsfm {

// Writes `contents` to `path` atomically: the data go to a temporary file in the same directory
// ("<path>.tmp.<pid>.<n>"), which is flushed to disk (fsync) and then renamed over `path`, so readers see
// either the old file or the complete new one, never a partial write. On failure returns false with a
// message naming the path and the system error, removes the temporary file and leaves `path` untouched.
bool WriteFileAtomically(const std::string& path, const std::string& contents, std::string* error);

// Reads a whole file into *contents. False with a message naming the path if it cannot be opened or read.
bool ReadFileToString(const std::string& path, std::string* contents, std::string* error);

}  // namespace ncsfm

#endif  // NCSFM_UTIL_ATOMIC_FILE_H_
