#include "core/fs.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/errors.h"

namespace pr {
namespace {
std::atomic<unsigned> g_temp_counter{0};
}

namespace {

bool is_out_of_space(int error) { return error == ENOSPC || error == EDQUOT; }

// Every refused write is a StorageError naming the file, so callers stop a long run at once; a full
// disk or quota says so ("no space left on device").
[[noreturn]] void fail_write(const std::filesystem::path& path, const std::string& what, int error) {
  if (is_out_of_space(error))
    throw StorageError(path.string() + ": no space left on device (" + what + ": " + std::strerror(error) +
                       "); nothing was written, free space and run again");
  throw StorageError(path.string() + ": " + what + ": " + std::strerror(error));
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path, std::string_view contents) {
  namespace fs = std::filesystem;
  if (path.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    if (ec) fail_write(path, "cannot create its folder", ec.value());
  }
  const fs::path temp = path.string() + ".tmp." + std::to_string(::getpid()) + "." +
                        std::to_string(g_temp_counter.fetch_add(1));
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) fail_write(path, "cannot create " + temp.filename().string(), errno);
  // Every failure below removes the temporary file: a failed write leaves nothing behind.
  const auto abandon = [&](const std::string& what, int error) {
    ::close(fd);
    ::unlink(temp.c_str());
    fail_write(path, what, error);
  };
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      abandon("write failed", errno);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  // Delayed allocation (NFS, quotas, some file systems) reports a full disk only here.
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) abandon("fsync failed", errno);
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    fail_write(path, "close failed", error);
  }
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    ::unlink(temp.c_str());
    fail_write(path, "rename failed", ec.value());
  }
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInputError(path.string() + ": cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace pr
