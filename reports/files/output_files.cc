#include "reports/files/output_files.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace perch {

bool EnsureDirectory(const std::string& dir, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    *error = dir + ": cannot create the output folder: " + ec.message();
    return false;
  }
  if (!std::filesystem::is_directory(dir, ec)) {
    *error = dir + ": exists and is not a folder";
    return false;
  }
  return true;
}

bool WriteFileAtomically(const std::string& path, const std::string& content, std::string* error) {
  AtomicFileWriter writer;
  return writer.Open(path, error) && writer.Append(content, error) && writer.Commit(error);
}

AtomicFileWriter::~AtomicFileWriter() { Discard(); }

void AtomicFileWriter::Discard() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(temporary_.c_str());
  fd_ = -1;
}

bool AtomicFileWriter::Open(const std::string& path, std::string* error) {
  Discard();
  // The rename in Commit would replace a FIFO, a device or a symlink (or an empty folder) with a
  // regular file: refuse anything at `path` that is not one.
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    *error = path + ": exists and is not a regular file (" +
             (S_ISDIR(st.st_mode)    ? "a folder"
              : S_ISLNK(st.st_mode)  ? "a symlink"
              : S_ISFIFO(st.st_mode) ? "a FIFO"
                                     : "a device or socket") +
             "): perch does not write through it or replace it";
    return false;
  }
  path_ = path;
  temporary_ = path + ".tmp." + std::to_string(::getpid());
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    *error = path + ": cannot write: " + std::strerror(errno);
    return false;
  }
  return true;
}

bool AtomicFileWriter::Append(std::string_view bytes, std::string* error) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      *error = path_ + ": write failed: " + std::strerror(errno);
      Discard();
      return false;
    }
    written += static_cast<std::size_t>(n);
  }
  return true;
}

bool AtomicFileWriter::Commit(std::string* error) {
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    *error = path_ + ": write failed: " + std::strerror(errno);
    ::unlink(temporary_.c_str());
    return false;
  }
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    *error = path_ + ": cannot rename into place: " + std::strerror(errno);
    ::unlink(temporary_.c_str());
    return false;
  }
  return true;
}

}  // namespace perch
