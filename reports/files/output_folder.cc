#include "reports/files/output_folder.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "reports/files/output_files.h"

namespace perch {
namespace fs = std::filesystem;
namespace {

constexpr const char* kManifestComment =
    "# perch output manifest: every file and folder (name/) perch wrote here; --force removes exactly these\n";

// The fixed names of a perch before the manifest, taken as perch's in a folder that has none.
constexpr const char* kLegacyResultFiles[] = {"records.csv", "records.chunks", "summary.json", "run_info.json",
                                              "study.resolved.yaml", "shard.json", "rare.json", "sweep.json",
                                              "sweep_cells.csv", "cases.csv", "cases.json", "sensitivity.json"};
constexpr const char* kLegacyReport[] = {"index.html", "figures/", "traces/", "paper/"};

bool IsFolderEntry(const std::string& entry) { return !entry.empty() && entry.back() == '/'; }
std::string WithoutSlash(const std::string& entry) {
  return IsFolderEntry(entry) ? entry.substr(0, entry.size() - 1) : entry;
}
// A listed folder named .perch-*.tmp.* is perch's staging folder (the figures): all of it is perch's.
bool IsStagingFolder(const std::string& entry) {
  return IsFolderEntry(entry) && entry.starts_with(".perch-") && entry.find(".tmp.") != std::string::npos;
}

// A manifest line perch can have written: relative, no "..", not perch's bookkeeping.
bool IsSafeEntry(const std::string& entry) {
  const std::string path = WithoutSlash(entry);
  if (path.empty() || path.front() == '/' || path.starts_with(".perch-files") || path == kLockFileName) return false;
  for (const fs::path& part : fs::path(path)) {
    if (part == ".." || part == ".") return false;
  }
  return true;
}

std::string Hostname() {
  char host[256] = {};
  if (::gethostname(host, sizeof(host) - 1) != 0) return "unknown-host";
  return host;
}

std::string KindOf(const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return "a folder";
  if (S_ISLNK(st.st_mode)) return "a symlink";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "a device";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "a regular file";
}

// A path's canonical form, made absolute even when it does not exist yet.
fs::path Canonical(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? fs::absolute(path).lexically_normal() : p;
}

// True when `inner` is `outer` or lies inside it (both canonical).
bool Within(const fs::path& inner, const fs::path& outer) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end() && i != inner.end(); ++o, ++i) {
    if (o->empty() && std::next(o) == outer.end()) return true;  // a trailing "/"
    if (*o != *i) return false;
  }
  return o == outer.end() || (o->empty() && std::next(o) == outer.end());
}

Status BadPath(const std::string& option, const std::string& path, const std::string& why) {
  return Status::BadInput(option + " " + path + ": " + why);
}

}  // namespace

Status CheckNotAnInput(const std::string& path, const std::string& option, const std::vector<std::string>& inputs) {
  const fs::path out = Canonical(path);
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    const fs::path in = Canonical(input);
    std::error_code ec;
    const bool folder = fs::is_directory(in, ec);
    if (out == in) return BadPath(option, path, "is an input of this command (" + input + "); choose another path");
    if (folder && Within(out, in)) {
      return BadPath(option, path, "lies inside the input folder " + input + "; choose a path outside it");
    }
    if (Within(in, out)) return BadPath(option, path, "contains the input " + input + "; choose another path");
  }
  return Status::Ok();
}

std::string FileSignature(const std::string& content) {
  const std::size_t end = content.find('\n');
  std::string first = content.substr(0, end);
  if (first == "{" && end != std::string::npos) {
    const std::size_t colon = content.find(':', end + 1);
    const std::size_t line_end = content.find('\n', end + 1);
    if (colon != std::string::npos && colon < line_end) first += "\n" + content.substr(end + 1, colon - end);
  }
  return first;
}

bool IsPerchFile(const std::string& path, const std::string& signature) {
  std::ifstream in(path, std::ios::binary);
  std::string head(signature.size() + 512, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return !signature.empty() && FileSignature(head) == signature;
}

namespace {

// A failure (exit 3) when the nearest existing folder above `path` cannot be written (a read-only
// mount, permissions): found before anything else is written.
Status CheckWritableParent(const std::string& path, const std::string& option) {
  fs::path parent = fs::absolute(path).parent_path();
  std::error_code ec;
  while (!parent.empty() && !fs::exists(parent, ec) && parent != parent.parent_path()) parent = parent.parent_path();
  if (::access(parent.c_str(), W_OK) != 0) {
    return Status::Failure(option + " " + path + ": cannot write into " + parent.string() + ": " +
                           std::strerror(errno));
  }
  return Status::Ok();
}

}  // namespace

Status CheckOutputFile(const std::string& path, const std::string& option, const std::vector<std::string>& inputs,
                       bool force, const std::string& signature) {
  if (path.empty()) return Status::BadInput(option + " \"\": expected a file path");
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      return BadPath(option, path, "exists and is " + KindOf(st) + ", not a regular file: perch writes only "
                                   "regular files and does not replace anything else");
    }
    if (Status s = CheckNotAnInput(path, option, inputs); !s.ok()) return s;
    if (!force && !IsPerchFile(path, signature)) {
      return BadPath(option, path, "exists and perch did not write it (its first line is not perch's \"" +
                                   signature.substr(0, signature.find('\n')) +
                                   "\"): pass --force to replace it, or choose another path");
    }
    return CheckWritableParent(path, option);
  }
  if (errno != ENOENT) return BadPath(option, path, std::string("cannot be checked: ") + std::strerror(errno));
  if (Status s = CheckNotAnInput(path, option, inputs); !s.ok()) return s;
  return CheckWritableParent(path, option);
}

OutputFolder::~OutputFolder() {
  if (lock_fd_ >= 0) {
    if (::ftruncate(lock_fd_, 0) != 0) {}  // no holder named any more; the lock itself ends with close
    ::close(lock_fd_);
  }
  if (folder_fd_ >= 0) ::close(folder_fd_);
}

Status OutputFolder::Open(const OutputFolderOptions& options) {
  dir_ = options.dir;
  bool exists = false;
  if (Status s = CheckPath(options, &exists); !s.ok()) return s;
  // Checked before the lock too, so that a refused folder gets no lock file.
  if (exists) {
    if (Status s = CheckContents(options); !s.ok()) return s;
  }
  if (Status s = EnsureDirectory(dir_); !s.ok()) return s;
  if (Status s = Lock(options); !s.ok()) return s;
  if (Status s = LoadManifest(); !s.ok()) return s;
  if (Status s = CheckContents(options); !s.ok()) return s;  // again, now that no one else can write
  if (Status s = CheckWrites(options); !s.ok()) return s;
  return options.force && options.remove_on_open ? RemovePerchFiles() : Status::Ok();
}

Status OutputFolder::CheckPath(const OutputFolderOptions& options, bool* exists) const {
  const std::string& option = options.option;
  if (dir_.empty()) return Status::BadInput(option + " \"\": expected a folder path");
  if (options.force && options.resume) {
    return Status::BadInput("--resume and --force exclude each other: --resume continues the run in " + dir_ +
                            ", --force replaces it");
  }
  struct stat st {};
  *exists = ::lstat(dir_.c_str(), &st) == 0;
  if (*exists && !S_ISDIR(st.st_mode)) {
    struct stat target {};
    if (!S_ISLNK(st.st_mode) || ::stat(dir_.c_str(), &target) != 0 || !S_ISDIR(target.st_mode)) {
      return BadPath(option, dir_, "exists and is " + KindOf(st) +
                                       (S_ISLNK(st.st_mode) ? " that does not lead to a folder" : "") +
                                       ", not a folder");
    }
  } else if (!*exists && options.in_place) {
    return BadPath(option, dir_, "no such folder");
  } else if (!*exists && errno != ENOENT) {
    return BadPath(option, dir_, std::string("cannot be checked: ") + std::strerror(errno));
  }
  if (!options.in_place) {
    if (Status s = CheckNotAnInput(dir_, option, options.inputs); !s.ok()) return s;
  }
  return CheckWritableParent(dir_ + "/.", option);
}

Status OutputFolder::Lock(const OutputFolderOptions& options) {
  const std::string lock = Path(kLockFileName);
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (lock_fd_ < 0) return Status::Failure(lock + ": cannot open the lock file: " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int why = errno;
    std::string holder(256, '\0');
    const ssize_t n = ::pread(lock_fd_, holder.data(), holder.size(), 0);
    holder.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0')) holder.pop_back();
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (why != EWOULDBLOCK) return Status::Failure(lock + ": cannot lock: " + std::strerror(why));
    return Status::Failure(dir_ + " is being written by another perch (" +
                           (holder.empty() ? std::string("holder unknown") : "pid host command: " + holder) +
                           ", lock " + lock + "): wait for it to end, or choose another " + options.option);
  }
  // The folder is locked too: the lock file can be unlinked under its holder (rm .perch-lock), and a
  // second writer would then create and lock a new one; the folder's own lock holds regardless.
  folder_fd_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (folder_fd_ < 0) return Status::Failure(dir_ + ": cannot open the folder to lock it: " + std::strerror(errno));
  if (::flock(folder_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int why = errno;
    ::close(folder_fd_);
    folder_fd_ = -1;
    if (why != EWOULDBLOCK) return Status::Failure(dir_ + ": cannot lock: " + std::strerror(why));
    return Status::Failure(dir_ + " is being written by another perch (holder unknown: its lock file " + lock +
                           " was removed): wait for it to end, or choose another " + options.option);
  }
  const std::string me = std::to_string(::getpid()) + " " + Hostname() + " " + options.command + "\n";
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    return Status::Failure(lock + ": cannot write the lock holder: " + std::strerror(errno));
  }
  return Status::Ok();
}

Status OutputFolder::LoadManifest() {
  entries_.clear();
  const std::string file = Path(kManifestFileName);
  struct stat st {};
  if (::lstat(file.c_str(), &st) != 0) {
    AdoptLegacyNames();
    return Status::Ok();
  }
  if (!S_ISREG(st.st_mode)) return Status::BadInput(file + ": exists and is " + KindOf(st) + ", not perch's manifest");
  std::ifstream manifest(file);
  for (std::string line; std::getline(manifest, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (!IsSafeEntry(line)) {
      return Status::BadInput(file + ": line \"" + line +
                              "\" is not a path inside the folder: the manifest is damaged; remove the folder's "
                              "perch files by hand");
    }
    if (!Listed(line)) entries_.push_back(line);
  }
  return Status::Ok();
}

void OutputFolder::AdoptLegacyNames() {
  std::error_code ec;
  for (const char* name : kLegacyResultFiles) {
    if (fs::is_regular_file(fs::symlink_status(Path(name), ec))) entries_.push_back(name);
  }
  if (!fs::exists(Path("summary.json"), ec) && !fs::exists(Path("sweep.json"), ec)) return;
  for (const char* name : kLegacyReport) {
    const std::string path = Path(WithoutSlash(name));
    if (!IsFolderEntry(name)) {
      if (fs::is_regular_file(fs::symlink_status(path, ec))) entries_.push_back(name);
      continue;
    }
    if (!fs::is_directory(fs::symlink_status(path, ec))) continue;
    entries_.push_back(name);
    for (const auto& e : fs::recursive_directory_iterator(path, ec)) {
      const std::string rel = fs::relative(e.path(), dir_, ec).string();
      entries_.push_back(e.is_directory() ? rel + "/" : rel);
    }
  }
}

Status OutputFolder::CheckWrites(const OutputFolderOptions& options) const {
  for (const std::string& name : options.writes) {
    struct stat w {};
    if (::lstat(Path(WithoutSlash(name)).c_str(), &w) != 0) continue;
    const bool clash = IsFolderEntry(name) ? !S_ISDIR(w.st_mode) : !Listed(name);
    if (clash) {
      return Status::BadInput(Path(WithoutSlash(name)) + ": exists and perch did not write it (" +
                              std::string(kManifestFileName) + " does not list it), so perch will not replace it; "
                              "move it away or choose another " + options.option);
    }
  }
  return Status::Ok();
}

Status OutputFolder::CheckContents(const OutputFolderOptions& options) const {
  if (options.force || options.resume || options.in_place) return Status::Ok();
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    if (name == kLockFileName || name == kManifestFileName) continue;
    return Status::BadInput(dir_ + " is not empty: pass " +
                            (options.resumable ? "--resume to continue the run there, " : "") +
                            "--force to replace perch's files in it (nothing else is removed), or choose another " +
                            options.option + " (it holds " + name + ")");
  }
  return Status::Ok();
}

bool OutputFolder::WithoutSymlinkedFolders(const std::string& relative) const {
  fs::path at = dir_;
  const fs::path parent = fs::path(relative).parent_path();
  for (const fs::path& part : parent) {
    at /= part;
    std::error_code ec;
    if (fs::is_symlink(fs::symlink_status(at, ec))) return false;
  }
  return true;
}

bool OutputFolder::Listed(const std::string& relative) const {
  return std::find(entries_.begin(), entries_.end(), relative) != entries_.end();
}

bool OutputFolder::HoldsOnlyPerchFiles() const {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir_, ec); it != fs::recursive_directory_iterator(); ++it) {
    const std::string rel = fs::relative(it->path(), dir_, ec).string();
    if (rel == kLockFileName || rel.starts_with(kManifestFileName)) continue;
    const bool folder = it->is_directory(ec) && !it->is_symlink(ec);
    if (folder && IsStagingFolder(rel + "/") && Listed(rel + "/")) {
      it.disable_recursion_pending();
      continue;
    }
    if (Listed(folder ? rel + "/" : rel)) continue;
    const std::size_t tmp = rel.rfind(".tmp.");
    if (!folder && tmp != std::string::npos && Listed(rel.substr(0, tmp))) continue;
    return false;
  }
  return true;
}

Status OutputFolder::RemovePerchFiles() {
  std::error_code ec;
  std::vector<std::string> folders, kept;
  for (const std::string& entry : entries_) {
    if (IsFolderEntry(entry)) {
      folders.push_back(entry);
      continue;
    }
    if (!WithoutSymlinkedFolders(entry)) continue;  // never follow a symlink out of the folder
    const fs::path path = Path(entry);
    fs::remove(path, ec);
    if (ec) return Status::Failure(path.string() + ": cannot remove: " + ec.message());
    // Its temporaries (WriteFileAtomically's NAME.tmp.PID), left by a killed writer.
    const std::string prefix = path.filename().string() + ".tmp.";
    for (const auto& sibling : fs::directory_iterator(path.parent_path(), ec)) {
      if (sibling.path().filename().string().starts_with(prefix)) fs::remove(sibling.path(), ec);
    }
  }
  // Folders deepest first, each only once empty: a user's file inside keeps its folder.
  std::sort(folders.begin(), folders.end(), [](const std::string& a, const std::string& b) { return a > b; });
  for (const std::string& folder : folders) {
    if (!WithoutSymlinkedFolders(WithoutSlash(folder))) continue;
    const fs::path path = Path(WithoutSlash(folder));
    if (IsStagingFolder(folder) && fs::is_directory(fs::symlink_status(path, ec))) fs::remove_all(path, ec);
    if (fs::is_directory(fs::symlink_status(path, ec)) && fs::is_empty(path, ec)) fs::remove(path, ec);
    if (fs::exists(fs::symlink_status(path, ec))) kept.push_back(folder);
  }
  for (const auto& stray : fs::directory_iterator(dir_, ec)) {
    if (stray.path().filename().string().starts_with(std::string(kManifestFileName) + ".tmp.")) {
      fs::remove(stray.path(), ec);
    }
  }
  entries_ = kept;
  return SaveManifest();
}

Status OutputFolder::SaveManifest() const {
  std::string text = kManifestComment;
  for (const std::string& entry : entries_) text += entry + "\n";
  return WriteFileAtomically(Path(kManifestFileName), text);
}

Status OutputFolder::ClaimAll(const std::vector<std::string>& relatives) {
  bool changed = false;
  for (const std::string& relative : relatives) {
    if (!IsSafeEntry(relative)) {
      return Status::Internal(Path(relative) + ": not a path inside the output folder");
    }
    if (Listed(relative)) continue;
    struct stat st {};
    if (::lstat(Path(WithoutSlash(relative)).c_str(), &st) == 0 &&
        !(IsFolderEntry(relative) && S_ISDIR(st.st_mode))) {
      // The user's file in the folder: theirs to move, so bad input (exit 2), as CheckWrites says up front.
      return Status::BadInput(Path(relative) + ": exists and perch did not write it (" +
                              std::string(kManifestFileName) + " does not list it), so perch will not replace it; "
                              "move it away");
    }
    entries_.push_back(relative);
    changed = true;
  }
  return changed ? SaveManifest() : Status::Ok();
}

Status OutputFolder::Release(const std::string& relative) {
  const auto it = std::find(entries_.begin(), entries_.end(), relative);
  if (it == entries_.end()) return Status::Ok();
  entries_.erase(it);
  return SaveManifest();
}

Status OutputFolder::WriteFile(const std::string& relative, const std::string& content) {
  if (Status s = Claim(relative); !s.ok()) return s;
  return WriteFileAtomically(Path(relative), content);
}

Status OutputFolder::WriteTable(const std::string& relative, const std::string& csv, const TableSchema& schema) {
  const std::string sidecar = SchemaSidecarPath(relative);
  if (Status s = ClaimAll({sidecar, relative}); !s.ok()) return s;
  if (Status s = WriteFileAtomically(Path(sidecar), TableSchemaJson(schema)); !s.ok()) return s;
  return WriteFileAtomically(Path(relative), csv);
}

Status OutputFolder::MakeFolder(const std::string& relative) {
  if (Status s = Claim(relative + "/"); !s.ok()) return s;
  return EnsureDirectory(Path(relative));
}

}  // namespace perch
