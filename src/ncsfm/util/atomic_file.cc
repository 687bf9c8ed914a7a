#include "ncsfm/util/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace ncsfm {
namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

std::string SystemError() { return std::strerror(errno); }

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

bool WriteFileAtomically(const std::string& path, const std::string& contents, std::string* error) {
  static std::atomic<unsigned> counter{0};
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return Fail(error, path + ": cannot create temporary file " + tmp + ": " + SystemError());
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = SystemError();
      ::close(fd);
      ::unlink(tmp.c_str());
      return Fail(error, path + ": write failed: " + reason);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const std::string reason = SystemError();
    ::close(fd);
    ::unlink(tmp.c_str());
    return Fail(error, path + ": fsync failed: " + reason);
  }
  if (::close(fd) != 0) {
    const std::string reason = SystemError();
    ::unlink(tmp.c_str());
    return Fail(error, path + ": close failed: " + reason);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = SystemError();
    ::unlink(tmp.c_str());
    return Fail(error, path + ": rename from " + tmp + " failed: " + reason);
  }
  // Make the rename itself durable (best effort: some file systems do not support fsync on directories).
  const int dir = ::open(DirectoryOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return true;
}

bool ReadFileToString(const std::string& path, std::string* contents, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Fail(error, path + ": cannot open: " + SystemError());
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Fail(error, path + ": read failed");
  *contents = buffer.str();
  return true;
}

}  // namespace ncsfm
