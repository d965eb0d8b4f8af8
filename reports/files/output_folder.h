// The output folder of every command that writes one (mc, merge, rare --out, cases, sweep,
// sensitivity, report) and the checks of a single output file (replay, simulate, gate): one rule
// for all, checked before anything is written or removed.
//  - The path: not empty; an existing path must be a folder (or a symlink to one), never a file, a
//    FIFO, a device or a dangling symlink; it may not be, contain or lie inside an input folder.
//  - A lock: flock(2) on DIR/.perch-lock, which holds "pid host command" of the writer. A second
//    writer is refused at once (exit 3, naming them); the kernel releases the lock when the process
//    ends, however it ends. The folder itself is flock(2)ed as well, so that deleting the lock file
//    during a run lets no second writer in. Under mpirun only rank 0 opens the folder.
//  - A manifest, DIR/.perch-files: every file and folder perch writes into DIR is recorded there
//    (rewritten atomically) before it is created, the Table Schema sidecar of each CSV
//    (records.schema.json beside records.csv) included, so a kill never leaves an unrecorded perch file.
//    --force removes exactly the manifest's entries (and their temporaries), never anything else.
//    perch never replaces an existing file that the manifest does not list.
//  - A non-empty folder (anything besides .perch-lock and an empty manifest) needs --force, or
//    --resume where the command resumes; --resume and --force exclude each other.
//  - A folder of a perch before the manifest has none: its top-level result files by their fixed
//    names (records.csv, summary.json, ...) and, when it holds summary.json or sweep.json, its
//    report (index.html, figures/, traces/, paper/) are taken as perch's; nothing else is.
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "reports/forms/table_schema.h"

namespace perch {

inline constexpr const char* kManifestFileName = ".perch-files";
inline constexpr const char* kLockFileName = ".perch-lock";

struct OutputFolderOptions {
  std::string dir;
  std::string option = "--out";  // how the user gave dir, for messages
  std::string command;           // "perch mc", written into the lock file
  bool force = false;            // a non-empty dir: remove perch's files there first
  // With force: remove them in Open (default), or leave that to the caller's RemovePerchFiles once
  // its own checks have passed (perch rare, whose estimate can still refuse the study).
  bool remove_on_open = true;
  bool resume = false;           // the command continues what dir holds (perch mc --resume)
  bool resumable = false;        // the command has --resume (said in the message of a non-empty dir)
  bool in_place = false;         // perch report: writes into the run folder it reads; no emptiness rule
  std::vector<std::string> inputs;  // files and folders the command reads
  // Top-level names the command will write ("summary.json", "figures/"): refused up front when one
  // exists and is not perch's, so that a run is not lost to a clash at its end.
  std::vector<std::string> writes;
};

class OutputFolder {
 public:
  OutputFolder() = default;
  ~OutputFolder();  // releases the lock
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // Every check, then the folder created, locked and (force) cleared of perch's files. Bad input for
  // a path, rule or clash; a failure (exit 3) when another writer holds the lock or I/O fails.
  Status Open(const OutputFolderOptions& options);
  bool is_open() const { return lock_fd_ >= 0; }
  const std::string& dir() const { return dir_; }
  std::string Path(const std::string& relative) const { return dir_ + "/" + relative; }

  // True when everything in the folder is perch's (listed in the manifest, or its temporaries).
  bool HoldsOnlyPerchFiles() const;
  // Removes every manifest entry and its temporaries, and nothing else.
  Status RemovePerchFiles();

  // Records paths relative to dir ("records.csv", a folder as "figures/") in the manifest before
  // the caller creates them. Bad input when one exists and is not perch's, a failure on I/O.
  Status ClaimAll(const std::vector<std::string>& relatives);
  Status Claim(const std::string& relative) { return ClaimAll(std::vector{relative}); }
  // Takes an entry out of the manifest (a temporary folder that is gone).
  Status Release(const std::string& relative);
  // Claim, then WriteFileAtomically / EnsureDirectory.
  Status WriteFile(const std::string& relative, const std::string& content);
  Status MakeFolder(const std::string& relative);
  // A CSV and its Table Schema sidecar (reports/forms/table_schema.h: "a/b.csv" beside "a/b.schema.json"),
  // both claimed first.
  Status WriteTable(const std::string& relative, const std::string& csv, const TableSchema& schema);

 private:
  Status CheckPath(const OutputFolderOptions& options, bool* exists) const;
  Status Lock(const OutputFolderOptions& options);
  Status LoadManifest();
  void AdoptLegacyNames();  // a folder without a manifest: an older perch's fixed names
  Status CheckContents(const OutputFolderOptions& options) const;
  Status CheckWrites(const OutputFolderOptions& options) const;
  // False when a folder on the way to `relative` is a symlink (which could lead out of dir).
  bool WithoutSymlinkedFolders(const std::string& relative) const;
  bool Listed(const std::string& relative) const;
  Status SaveManifest() const;

  std::string dir_;
  int lock_fd_ = -1;
  int folder_fd_ = -1;  // flock(2) on the folder itself, which survives an unlinked lock file
  std::vector<std::string> entries_;  // the manifest, in the order written
};

// The checks of a single output file (replay --out/--records, simulate --out, gate --report and
// --update-baseline), before anything runs: `path` not empty, not a folder, FIFO, device or symlink,
// not one of `inputs` and not inside an input folder; an existing regular file only when perch wrote
// it (IsPerchFile) or with `force`. `option` names it in messages.
Status CheckOutputFile(const std::string& path, const std::string& option, const std::vector<std::string>& inputs,
                       bool force, const std::string& signature);

// What marks a file as perch's: its first line, and for JSON (first line "{") the first key too.
// `content` is what perch writes into such a file; compare with the same of the existing file.
std::string FileSignature(const std::string& content);
bool IsPerchFile(const std::string& path, const std::string& signature);

// Bad input when `path` is, contains or lies inside one of `inputs` (canonical paths compared).
Status CheckNotAnInput(const std::string& path, const std::string& option, const std::vector<std::string>& inputs);

}  // namespace perch
