#include "engine/core/text_file.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace perch {
namespace {

// "a FIFO", "a folder", ...: what a non-regular file is, for messages.
const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string SizeText(std::uint64_t bytes) {
  if (bytes >= (std::uint64_t{1} << 30) && bytes % (std::uint64_t{1} << 30) == 0) {
    return std::to_string(bytes >> 30) + " GiB";
  }
  if (bytes >= (std::uint64_t{1} << 20) && bytes % (std::uint64_t{1} << 20) == 0) {
    return std::to_string(bytes >> 20) + " MiB";
  }
  return std::to_string(bytes) + " bytes";
}

// Opens `path` for reading without blocking; -1 and *result set when it is not a regular file.
int OpenRegular(const std::string& path, FileRead* result, struct stat* info) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    // A folder opens; a FIFO without writer opens too (O_NONBLOCK). What fails here is missing or denied.
    *result = FileRead::kCannotOpen;
    return -1;
  }
  if (::fstat(fd, info) != 0) {
    ::close(fd);
    *result = FileRead::kReadError;
    return -1;
  }
  if (!S_ISREG(info->st_mode)) {
    ::close(fd);
    *result = FileRead::kNotRegular;
    return -1;
  }
  *result = FileRead::kOk;
  return fd;
}

}  // namespace

FileRead ReadFile(const std::string& path, std::uint64_t limit_bytes, std::string* text) {
  FileRead result = FileRead::kOk;
  struct stat info {};
  const int fd = OpenRegular(path, &result, &info);
  if (fd < 0) return result;
  if (static_cast<std::uint64_t>(info.st_size) > limit_bytes) {
    ::close(fd);
    return FileRead::kTooLarge;
  }
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      return FileRead::kReadError;
    }
    // The file may grow while it is read (or be a /proc file that reports size 0).
    if (bytes.size() + static_cast<std::size_t>(n) > limit_bytes) {
      ::close(fd);
      return FileRead::kTooLarge;
    }
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  *text = std::move(bytes);
  return FileRead::kOk;
}

FileRead CheckRegularFile(const std::string& path) {
  FileRead result = FileRead::kOk;
  struct stat info {};
  const int fd = OpenRegular(path, &result, &info);
  if (fd >= 0) ::close(fd);
  return result;
}

std::string OpenFailureReason(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd >= 0) {
    ::close(fd);
    return "";
  }
  return std::strerror(errno);
}

std::string FileReadMessage(FileRead result, const std::string& path, std::uint64_t limit_bytes) {
  switch (result) {
    case FileRead::kOk:
      return path + ": read";
    case FileRead::kCannotOpen: {
      struct stat info {};
      return path + (::stat(path.c_str(), &info) == 0 ? ": cannot open for reading (" + OpenFailureReason(path) + ")"
                                                      : std::string(": no such file"));
    }
    case FileRead::kNotRegular: {
      struct stat info {};
      const char* kind = ::stat(path.c_str(), &info) == 0 ? KindOf(info.st_mode) : "not a regular file";
      return path + ": is " + std::string(kind) + ". Expected a regular file";
    }
    case FileRead::kTooLarge:
      return path + ": larger than " + SizeText(limit_bytes) + ", the limit for this file. Expected a file of at most " +
             SizeText(limit_bytes);
    case FileRead::kReadError:
      return path + ": read error";
  }
  return path + ": unreadable";
}

}  // namespace perch
