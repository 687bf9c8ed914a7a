#include "ncsfm/util/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <fstream>
#include <sstream>
#include <system_error>

namespace ncsfm {
namespace {

std::string ErrnoText(int err) { return std::system_category().message(err); }

void SetError(std::string* error, const std::string& path, const std::string& what, int err) {
  if (error != nullptr) *error = path + ": " + what + ": " + ErrnoText(err);
}

// Directory part of `path` ("." for a bare file name, "/" for "/name").
std::string DirectoryOf(const std::string& path) {
  const std::string::size_type slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// ".<basename>.tmp-<pid>-<counter>" next to `path`.
std::string TemporaryNameFor(const std::string& path, unsigned long counter) {
  const std::string::size_type slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  return dir + "." + base + ".tmp-" + std::to_string(static_cast<long>(::getpid())) + "-" +
         std::to_string(counter);
}

bool WriteAll(int fd, const char* data, size_t size, int* err) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      *err = errno;
      return false;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

bool WriteFileAtomically(const std::string& path, const std::string& contents, std::string* error) {
  if (path.empty()) {
    if (error != nullptr) *error = "(empty path): cannot write a file without a name";
    return false;
  }
  if (path.back() == '/') {
    SetError(error, path, "cannot write", EISDIR);
    return false;
  }

  static std::atomic<unsigned long> counter{0};
  constexpr int kMaxAttempts = 100;
  std::string tmp;
  int fd = -1;
  int open_errno = 0;
  for (int attempt = 0; attempt < kMaxAttempts && fd < 0; ++attempt) {
    tmp = TemporaryNameFor(path, counter.fetch_add(1));
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    open_errno = errno;
    if (fd < 0 && open_errno != EEXIST) break;
  }
  if (fd < 0) {
    SetError(error, path, "cannot create a temporary file in '" + DirectoryOf(path) + "'", open_errno);
    return false;
  }

  int err = 0;
  std::string what;
  if (!WriteAll(fd, contents.data(), contents.size(), &err)) {
    what = "cannot write temporary file '" + tmp + "'";
  } else if (::fsync(fd) != 0) {
    err = errno;
    what = "cannot sync temporary file '" + tmp + "'";
  }
  if (::close(fd) != 0 && what.empty()) {
    err = errno;
    what = "cannot close temporary file '" + tmp + "'";
  }
  if (what.empty() && ::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    what = "cannot rename temporary file '" + tmp + "' over it";
  }
  if (!what.empty()) {
    ::unlink(tmp.c_str());
    SetError(error, path, what, err);
    return false;
  }

  // Make the rename durable. Some file systems refuse fsync on a directory (EINVAL); the new file
  // is complete and in place either way, so this is best effort.
  const int dir_fd = ::open(DirectoryOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
  return true;
}

bool ReadFileToString(const std::string& path, std::string* contents, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    SetError(error, path, "cannot open", errno);
    return false;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) {
    SetError(error, path, "read failed", errno);
    return false;
  }
  *contents = buffer.str();
  return true;
}

}  // namespace ncsfm
