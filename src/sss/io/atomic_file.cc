#include "sss/io/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <stdexcept>
#include <exception>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "sss/core/error.h"

namespace sss::io {
namespace {

namespace fs = std::filesystem;

std::string ErrnoText(int error) { return std::generic_category().message(error); }

// Flushes the file's (or folder's) data to the device so the rename below never exposes an empty
// file after a power loss.
// Errors name `destination`, not the temporary file the user never asked for.
void SyncFile(const fs::path& temp_path, const fs::path& destination, int flags = O_RDONLY) {
  const int fd = ::open(temp_path.c_str(), flags | O_CLOEXEC);
  if (fd < 0)
    throw InputError(destination.string(), "", "cannot reopen to flush: " + ErrnoText(errno));
  const int result = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (result != 0) throw InputError(destination.string(), "", "cannot flush: " + ErrnoText(error));
}

// `path` as an absolute, normalised string (without a trailing separator).
std::string Normalised(const fs::path& path) {
  std::string s = fs::absolute(path).lexically_normal().string();
  while (s.size() > 1 && s.back() == fs::path::preferred_separator) s.pop_back();
  return s;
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
  if (::close(fd) != 0)  // flushed by WriteFileAtomicallyWith (now, or by a DeferredFlush)
    throw InputError(destination.string(), "", "cannot write file: " + ErrnoText(errno));
}

void RemoveQuietly(const fs::path& path) {
  std::error_code ignored;
  fs::remove(path, ignored);
}

}  // namespace

struct DeferredFlush::State {
  std::string folder;  // Normalised
  mutable std::mutex mutex;
  std::condition_variable changed;  // a file queued, one flushed, or stop
  std::vector<fs::path> files;      // written and renamed since the last Flush
  std::deque<fs::path> queue;       // of those, the ones the flusher has not reached yet
  bool flushing = false;            // the flusher is inside an fsync
  bool stop = false;
  bool on_a_thread = true;          // else no flusher: Flush does it all
  std::exception_ptr error;         // the flusher's first failure since the last Flush
  std::thread flusher;

  // The flusher: each file as soon as it is queued (the first fsync after much writing waits
  // for the device, e.g. a virtual disk whose host flushes its cache: ~0.1 s for `paper`'s
  // files, off the threads that compute).
  void Run() {
    std::unique_lock lock(mutex);
    for (;;) {
      changed.wait(lock, [&] { return stop || !queue.empty(); });
      if (stop) return;
      const fs::path file = std::move(queue.front());
      queue.pop_front();
      flushing = true;
      lock.unlock();
      std::exception_ptr failure;
      try {
        SyncFile(file, file);
      } catch (...) {
        failure = std::current_exception();
      }
      lock.lock();
      flushing = false;
      if (!error) error = failure;
      changed.notify_all();
    }
  }
};

namespace {

// The live DeferredFlush scopes.
std::mutex registry_mutex;
std::vector<std::shared_ptr<DeferredFlush::State>>& Registry() {
  static std::vector<std::shared_ptr<DeferredFlush::State>> registry;
  return registry;
}

// The scope whose folder holds `path`, or null.
std::shared_ptr<DeferredFlush::State> DeferredFor(const fs::path& path) {
  std::lock_guard lock(registry_mutex);
  if (Registry().empty()) return nullptr;
  const std::string file = Normalised(path);
  for (const std::shared_ptr<DeferredFlush::State>& state : Registry())
    if (file.size() > state->folder.size() && file.compare(0, state->folder.size(), state->folder) == 0 &&
        file[state->folder.size()] == fs::path::preferred_separator)
      return state;
  return nullptr;
}

}  // namespace

DeferredFlush::DeferredFlush(const fs::path& folder, bool on_a_thread) : state_(std::make_shared<State>()) {
  state_->folder = Normalised(folder);
  state_->on_a_thread = on_a_thread;
  if (on_a_thread) state_->flusher = std::thread([state = state_.get()] { state->Run(); });
  std::lock_guard lock(registry_mutex);
  Registry().push_back(state_);
}

DeferredFlush::~DeferredFlush() {
  {
    std::lock_guard lock(registry_mutex);
    std::erase(Registry(), state_);
  }
  {
    std::lock_guard lock(state_->mutex);
    state_->stop = true;  // the files not reached yet are not flushed (a folder given up)
  }
  state_->changed.notify_all();
  if (state_->flusher.joinable()) state_->flusher.join();
}

void DeferredFlush::Flush() {
  std::vector<fs::path> files;
  std::exception_ptr error;
  {
    std::unique_lock lock(state_->mutex);
    state_->changed.wait(lock, [&] { return state_->queue.empty() && !state_->flushing; });
    files.swap(state_->files);
    error.swap(state_->error);
  }
  if (error) std::rethrow_exception(error);
  // Each file once more, here: quick when the flusher has written it (nothing is dirty), and an
  // error that happened to it since (e.g. the file is gone) names it, whatever the timing.
  std::set<fs::path> folders;
  for (const fs::path& file : files) {
    SyncFile(file, file);
    folders.insert(file.parent_path());
  }
  for (const fs::path& folder : folders) FlushFolder(folder);
}

size_t DeferredFlush::Pending() const {
  std::lock_guard lock(state_->mutex);
  return state_->files.size();
}

void FlushFolder(const fs::path& path) { SyncFile(path, path, O_RDONLY | O_DIRECTORY); }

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

AtomicFile::AtomicFile(const fs::path& path)
    : path_(path), temp_path_(UniqueSiblingPath(path, "tmp")) {}

AtomicFile::~AtomicFile() {
  if (!committed_) RemoveQuietly(temp_path_);
}

void AtomicFile::Commit() {
  if (committed_) throw std::logic_error("AtomicFile::Commit: " + path_.string() + " is committed already");
  const std::shared_ptr<DeferredFlush::State> deferred = DeferredFor(path_);
  if (!fs::exists(temp_path_)) throw InputError(path_.string(), "", "cannot write file (is the directory writable?)");
  if (!deferred) SyncFile(temp_path_, path_);  // else flushed after the rename, by the flusher
  std::error_code error;
  fs::rename(temp_path_, path_, error);
  if (error) throw InputError(path_.string(), "", "cannot replace file: " + error.message());
  committed_ = true;
  if (deferred) {
    {
      std::lock_guard lock(deferred->mutex);
      deferred->files.push_back(path_);
      if (deferred->on_a_thread) deferred->queue.push_back(path_);
    }
    deferred->changed.notify_all();
  }
}

void WriteFileAtomicallyWith(const fs::path& path,
                             const std::function<bool(const fs::path& temp_path)>& write) {
  AtomicFile file(path);
  if (!write(file.temp_path())) throw InputError(path.string(), "", "cannot write file (is the directory writable?)");
  file.Commit();
}

}  // namespace sss::io
