#include "reports/files/output_files.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace perch {

Status EnsureDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::Failure(dir + ": cannot create the output folder: " + ec.message());
  if (!std::filesystem::is_directory(dir, ec)) return Status::BadInput(dir + ": exists and is not a folder");
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicFileWriter writer;
  if (Status s = writer.Open(path); !s.ok()) return s;
  if (Status s = writer.Append(content); !s.ok()) return s;
  return writer.Commit();
}

AtomicFileWriter::~AtomicFileWriter() { Discard(); }

void AtomicFileWriter::Discard() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(temporary_.c_str());
  fd_ = -1;
}

Status AtomicFileWriter::Open(const std::string& path) {
  Discard();
  // The rename in Commit would replace a FIFO, a device or a symlink (or an empty folder) with a
  // regular file: refuse anything at `path` that is not one.
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    return Status::BadInput(path + ": exists and is not a regular file (" +
             (S_ISDIR(st.st_mode)    ? "a folder"
              : S_ISLNK(st.st_mode)  ? "a symlink"
              : S_ISFIFO(st.st_mode) ? "a FIFO"
                                     : "a device or socket") +
             "): perch does not write through it or replace it");
  }
  path_ = path;
  temporary_ = path + ".tmp." + std::to_string(::getpid());
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) return Status::Failure(path + ": cannot write: " + std::strerror(errno));
  return Status::Ok();
}

Status AtomicFileWriter::Append(std::string_view bytes) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const Status failed = Status::Failure(path_ + ": write failed: " + std::strerror(errno));
      Discard();
      return failed;
    }
    written += static_cast<std::size_t>(n);
  }
  return Status::Ok();
}

Status AtomicFileWriter::Commit() {
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const Status failed = Status::Failure(path_ + ": write failed: " + std::strerror(errno));
    ::unlink(temporary_.c_str());
    return failed;
  }
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const Status failed = Status::Failure(path_ + ": cannot rename into place: " + std::strerror(errno));
    ::unlink(temporary_.c_str());
    return failed;
  }
  return Status::Ok();
}

}  // namespace perch
