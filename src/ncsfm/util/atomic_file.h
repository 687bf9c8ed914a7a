#ifndef NCSFM_UTIL_ATOMIC_FILE_H_
#define NCSFM_UTIL_ATOMIC_FILE_H_

#include <string>

namespace ncsfm {

// Replaces the file at `path` with `contents` so that a reader (or a crash) sees either the old
// file or the complete new one, never a partial file.
//
// The bytes go to a new temporary file in the same directory (named ".<basename>.tmp-<pid>-<n>",
// created with O_EXCL and the usual 0666 & ~umask permissions), which is written in full, fsync'ed
// and closed, and then rename()d over `path`; finally the directory is fsync'ed so that the rename
// itself is durable. If `path` is a symbolic link, the link is replaced, not its target.
//
// Returns false on any failure (directory missing or not writable, disk full, `path` is a
// directory, ...) with *error = "<path>: <what failed>: <system reason>". The temporary file is
// removed on every failure path and an existing file at `path` is left untouched.
// Never throws; thread-safe (distinct temporary names per call).
bool WriteFileAtomically(const std::string& path, const std::string& contents, std::string* error);

// Reads a whole file into *contents (binary). On failure returns false with "<path>: <what>: <reason>"
// and leaves *contents untouched.
bool ReadFileToString(const std::string& path, std::string* contents, std::string* error);

}  // namespace ncsfm

#endif  // NCSFM_UTIL_ATOMIC_FILE_H_
