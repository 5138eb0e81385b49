// Regular-file reading with a size limit and atomic, fully checked writing (see safe_file.h).
#include "core/safe_file.h"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "core/error.h"

namespace restir {
namespace {

namespace fs = std::filesystem;

std::string errnoText(int savedErrno) { return std::strerror(savedErrno); }

[[noreturn]] void cannotWrite(const std::string& path, const std::string& reason) {
  throw Error(path + ": cannot write (" + reason + ")");
}

// What a non-regular file is, for messages.
const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISFIFO(mode)) return "is a FIFO, not a regular file";
  if (S_ISCHR(mode)) return "is a character device, not a regular file";
  if (S_ISBLK(mode)) return "is a block device, not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  return "is not a regular file";
}

// Closes a descriptor on scope exit unless released.
struct FdGuard {
  int fd = -1;
  ~FdGuard() {
    if (fd >= 0) ::close(fd);
  }
  int release() {
    const int f = fd;
    fd = -1;
    return f;
  }
};

// write(2) until every byte is out; false with errno set on failure (0 bytes written counts as
// a full device).
bool writeAll(int fd, const unsigned char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) {
      errno = ENOSPC;
      return false;
    }
    data += n;
    size -= size_t(n);
  }
  return true;
}

// The file writeFileAtomic really replaces: the target of a symbolic link (so the link stays),
// else the path itself.
std::string resolvedTarget(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    if (char* real = ::realpath(path.c_str(), nullptr)) {
      std::string resolved = real;
      std::free(real);
      return resolved;
    }
  }
  return path;
}

// A name beside `target` that no other writer uses: ".<name>.tmp-<pid>-<n>".
std::string temporaryName(const std::string& target, const char* kind) {
  static std::atomic<uint64_t> counter{0};
  const fs::path p(target);
  const std::string name = fmt::format(".{}.{}-{}-{}", p.filename().string(), kind, ::getpid(), counter.fetch_add(1));
  return (p.parent_path() / name).string();
}

}  // namespace

bool readRegularFile(const std::string& path, uint64_t maxBytes, std::vector<unsigned char>& bytes,
                     std::string& error) {
  bytes.clear();
  // stat first, so that a device is never opened; then fstat the opened file, so that a file
  // swapped in between is caught too. O_NONBLOCK: opening a FIFO cannot wait for a writer.
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    error = errnoText(errno);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    error = kindOf(st.st_mode);
    return false;
  }
  FdGuard file;
  file.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (file.fd < 0) {
    error = errnoText(errno);
    return false;
  }
  if (::fstat(file.fd, &st) != 0) {
    error = errnoText(errno);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    error = kindOf(st.st_mode);
    return false;
  }
  const uint64_t size = uint64_t(st.st_size);
  if (size > maxBytes) {
    error = fmt::format("is {} bytes, more than the limit of {}", size, maxBytes);
    return false;
  }
  // Exactly the size fstat reported: a file that grows while being read is read as it was.
  bytes.resize(size_t(size));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(file.fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errnoText(errno);
      bytes.clear();
      return false;
    }
    if (n == 0) break;  // it shrank
    done += size_t(n);
  }
  bytes.resize(done);
  return true;
}

void createParentDirectories(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw Error(path + ": cannot create directory " + parent.string() + " (" + ec.message() + ")");
}

void writeFileAtomic(const std::string& path, const void* data, size_t size) {
  createParentDirectories(path);
  const std::string target = resolvedTarget(path);
  const auto* bytes = static_cast<const unsigned char*>(data);
  struct stat st;
  if (::stat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (!S_ISCHR(st.st_mode)) cannotWrite(path, kindOf(st.st_mode));
    // A device: no rename possible, and nothing partial to clean up. Every write checked.
    FdGuard device;
    device.fd = ::open(target.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (device.fd < 0) cannotWrite(path, errnoText(errno));
    if (!writeAll(device.fd, bytes, size)) cannotWrite(path, errnoText(errno));
    if (::close(device.release()) != 0) cannotWrite(path, errnoText(errno));
    return;
  }

  const std::string temporary = temporaryName(target, "tmp");
  FdGuard file;
  file.fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOCTTY | O_CLOEXEC, 0666);
  if (file.fd < 0) cannotWrite(path, errnoText(errno));
  auto failAndRemove = [&](int savedErrno) {
    if (file.fd >= 0) ::close(file.release());
    ::unlink(temporary.c_str());
    cannotWrite(path, errnoText(savedErrno));
  };
  if (!writeAll(file.fd, bytes, size)) failAndRemove(errno);
  // fsync and close report delayed errors (a full disk on NFS, an I/O error).
  if (::fsync(file.fd) != 0) failAndRemove(errno);
  if (::close(file.release()) != 0) failAndRemove(errno);
  if (::rename(temporary.c_str(), target.c_str()) != 0) failAndRemove(errno);
}

void checkWritable(const std::string& path) {
  createParentDirectories(path);
  const std::string target = resolvedTarget(path);
  struct stat st;
  if (::stat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (!S_ISCHR(st.st_mode)) cannotWrite(path, kindOf(st.st_mode));
    FdGuard device;
    device.fd = ::open(target.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (device.fd < 0) cannotWrite(path, errnoText(errno));
    return;
  }
  // The write will create a file in this folder and rename it: try exactly that much.
  const std::string probe = temporaryName(target, "probe");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOCTTY | O_CLOEXEC, 0600);
  if (fd < 0) cannotWrite(path, errnoText(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace restir
