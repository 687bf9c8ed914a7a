#ifndef NCSFM_IO_FILE_METADATA_H_
#define NCSFM_IO_FILE_METADATA_H_

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ncsfm {

// Metadata of the text formats in io/ (ray files, match files; shared/RAYFILE.md): the lines
//   # key: value
// before a file's first data line, as (key, value) pairs in file order. A key is one or more of
// [A-Za-z0-9_.-] and is case-sensitive; the value is the rest of the line without the blanks
// (spaces, tabs) around it and may be empty. A `#` line that does not have this shape (for
// example "# written by numpy") is an ordinary comment and not part of the metadata.
using FileMetadata = std::vector<std::pair<std::string, std::string>>;

// The value of the first entry with `key`, or std::nullopt.
std::optional<std::string> FindMetadata(const FileMetadata& metadata, const std::string& key);

// Whether `key` is a valid metadata key (one or more of [A-Za-z0-9_.-]).
bool IsValidMetadataKey(std::string_view key);

}  // namespace ncsfm

#endif  // NCSFM_IO_FILE_METADATA_H_
