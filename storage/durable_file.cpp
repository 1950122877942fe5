// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: crash-safe files — the only place that calls write / fsync / rename for the store.
#include "storage/durable_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <vector>

#include "core/common/errors.h"

namespace topomorph::storage {
namespace fs = std::filesystem;
namespace {

std::string why() { return std::strerror(errno); }

/// Writes every byte of `bytes` to `fd`, retrying on EINTR. \return false on error (errno set)
bool write_all(int fd, std::string_view bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void fsync_path(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(path.string() + ": cannot reopen for fsync (" + why() + ")");
  const int rc = ::fsync(fd);
  const std::string err = rc != 0 ? why() : std::string();
  ::close(fd);
  if (rc != 0) throw IoError(path.string() + ": fsync failed (" + err + ")");
}

}  // namespace

fs::path temporary_path(const fs::path& final_path) {
  return final_path.parent_path() / ("." + final_path.filename().string() + ".tmp");
}

void write_file_atomically(const fs::path& path, std::string_view bytes) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw CannotCreate(dir.string() + ": cannot create folder (" + ec.message() + ")");
  // The process id keeps two writers of one name (two ranks, two runs) off each other's file.
  const fs::path tmp = dir / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw CannotCreate(path.string() + ": cannot create (" + why() + ")");
  if (!write_all(fd, bytes)) {
    const std::string err = why();
    ::close(fd);
    ::unlink(tmp.c_str());
    throw IoError(path.string() + ": write failed (" + err + ")");
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string err = why();
    ::unlink(tmp.c_str());
    throw IoError(path.string() + ": flush failed (" + err + ")");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = why();
    ::unlink(tmp.c_str());
    throw IoError(path.string() + ": cannot replace (" + err + ")");
  }
  sync_dir(dir);
}

void publish_file(const fs::path& tmp, const fs::path& final_path) {
  try {
    fsync_path(tmp);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  if (::rename(tmp.c_str(), final_path.c_str()) != 0) {
    const std::string err = why();
    ::unlink(tmp.c_str());
    throw IoError(final_path.string() + ": cannot rename into place (" + err + ")");
  }
  sync_dir(final_path.has_parent_path() ? final_path.parent_path() : fs::path("."));
}

void append_durably(const fs::path& path, std::string_view text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(path.string() + ": cannot open for appending (" + why() + ")");
  if (!write_all(fd, text)) {
    const std::string err = why();
    ::close(fd);
    throw IoError(path.string() + ": append failed (" + err + ")");
  }
  if (::fsync(fd) != 0) {
    const std::string err = why();
    ::close(fd);
    throw IoError(path.string() + ": fsync failed (" + err + ")");
  }
  ::close(fd);
}

void truncate_durably(const fs::path& path, std::uintmax_t size) {
  if (::truncate(path.c_str(), static_cast<off_t>(size)) != 0)
    throw IoError(path.string() + ": cannot cut to " + std::to_string(size) + " bytes (" + why() + ")");
  fsync_path(path);
}

void sync_dir(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // some filesystems refuse directory descriptors; the rename itself stands
  (void)::fsync(fd);
  ::close(fd);
}

std::string content_hash(std::string_view bytes) { return fmt::format("{:016x}", XXH3_64bits(bytes.data(), bytes.size())); }

std::string file_hash(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw MissingInput(path.string() + ": cannot open (" + why() + ")");
  struct stat st {};
  if (::fstat(fd, &st) == 0 && st.st_size > 0) {
    // Mapped: the bytes are hashed where the page cache holds them (a batch just written is
    // there), without copying them out first; the digest is the same as the streamed one.
    const auto size = static_cast<std::size_t>(st.st_size);
    void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (map != MAP_FAILED) {
      ::madvise(map, size, MADV_SEQUENTIAL);
      const XXH64_hash_t h = XXH3_64bits(map, size);
      ::munmap(map, size);
      ::close(fd);
      return fmt::format("{:016x}", h);
    }
  }
  const std::unique_ptr<XXH3_state_t, decltype(&XXH3_freeState)> state(XXH3_createState(), XXH3_freeState);
  XXH3_64bits_reset(state.get());
  std::vector<char> buffer(std::size_t{1} << 20);
  while (true) {
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string err = why();
      ::close(fd);
      throw IoError(path.string() + ": read failed (" + err + ")");
    }
    if (n == 0) break;
    XXH3_64bits_update(state.get(), buffer.data(), static_cast<std::size_t>(n));
  }
  ::close(fd);
  return fmt::format("{:016x}", XXH3_64bits_digest(state.get()));
}

}  // namespace topomorph::storage
