#include "sss/io/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <random>
#include <string>
#include <system_error>

#include "sss/core/error.h"

namespace sss::io {
namespace {

namespace fs = std::filesystem;

std::string ErrnoText(int error) { return std::generic_category().message(error); }

// Flushes the file's data to the device so the rename below never exposes an empty file after a
// power loss.
// Errors name `destination`, not the temporary file the user never asked for.
void SyncFile(const fs::path& temp_path, const fs::path& destination) {
  const int fd = ::open(temp_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw InputError(destination.string(), "", "cannot reopen to flush: " + ErrnoText(errno));
  const int result = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (result != 0) throw InputError(destination.string(), "", "cannot flush: " + ErrnoText(error));
}

void WriteAll(const fs::path& temp_path, const fs::path& destination, std::string_view content) {
  const int fd = ::open(temp_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw InputError(destination.string(), "", "cannot create file: " + ErrnoText(errno));
  }
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw InputError(destination.string(), "", "cannot write file: " + ErrnoText(error));
    }
    written += static_cast<std::size_t>(n);
  }
  const int result = ::fsync(fd);
  const int error = errno;
  if (::close(fd) != 0 || result != 0) {
    throw InputError(destination.string(), "", "cannot flush file: " + ErrnoText(error));
  }
}

void RemoveQuietly(const fs::path& path) {
  std::error_code ignored;
  fs::remove(path, ignored);
}

}  // namespace

void CreateOutputFolder(const fs::path& path, const std::string& where) {
  std::error_code error;
  fs::create_directories(path, error);
  if (error || !fs::is_directory(path))
    throw InputError(path.string(), where,
                     "cannot create the folder: " + (error ? error.message() : std::string("a file is in the way")));
}

fs::path UniqueSiblingPath(const fs::path& path, std::string_view tag) {
  static std::atomic<unsigned> counter{0};
  static const unsigned long long process_salt = [] {
    std::random_device device;
    return (static_cast<unsigned long long>(device()) << 32) ^ device();
  }();
  const std::string unique =
      fmt::format("{}-{:x}-{}", ::getpid(), process_salt, counter.fetch_add(1));
  const std::string filename = path.filename().string();
  const std::string name =
      fmt::format(".{}.{}-{}{}", filename, tag, unique, path.extension().string());
  return path.parent_path() / name;
}

void WriteFileAtomically(const fs::path& path, std::string_view content) {
  WriteFileAtomicallyWith(path, [&](const fs::path& temp_path) {
    WriteAll(temp_path, path, content);
    return true;
  });
}

void WriteFileAtomicallyWith(const fs::path& path,
                             const std::function<bool(const fs::path& temp_path)>& write) {
  const fs::path temp_path = UniqueSiblingPath(path, "tmp");
  try {
    if (!write(temp_path) || !fs::exists(temp_path)) {
      throw InputError(path.string(), "", "cannot write file (is the directory writable?)");
    }
    SyncFile(temp_path, path);
  } catch (...) {
    RemoveQuietly(temp_path);
    throw;
  }
  std::error_code error;
  fs::rename(temp_path, path, error);
  if (error) {
    RemoveQuietly(temp_path);
    throw InputError(path.string(), "", "cannot replace file: " + error.message());
  }
}

}  // namespace sss::io
