// Where a command writes. Checking the location before any long work (a run that would fail at its last step
// fails at once instead), and writing an output directory or a set of files as a whole or not at all.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace t3tune {

// `dir` is an existing writable directory, or can be created: its nearest existing ancestor is a writable
// directory. Probes by creating (and removing) a temporary file, so it is right for root and read-only
// mounts too; creates nothing that stays. Throws InputError("OPTION: 'DIR' ...") naming the reason.
void CheckOutputDirectory(const std::string& dir, const std::string& option);

// `path` is not a directory, and its parent passes CheckOutputDirectory.
void CheckOutputFile(const std::string& path, const std::string& option);

// One run's output directory DIR, written as a whole or not at all. Everything is written into the sibling
// DIR.partial (path()); Commit() then renames it to DIR. When DIR already exists, each entry of DIR.partial
// replaces the entry of that name in DIR (a subdirectory as a whole) and DIR's other files stay: an output
// directory may hold a user's own files (logs, inputs), which a run never deletes. Without Commit (an error
// unwound the stack) DIR.partial is removed and DIR stays as it was. A killed run leaves DIR.partial behind:
// the next run into DIR clears it or, constructed with `keep_leftover` (tune --resume), continues in it.
//
// Lock: from construction to destruction the object holds an exclusive flock on the directory DIR.partial
// (and on DIR when it exists; on the inodes, so the lock follows the rename), and a second run into DIR fails
// at once with InputError("OPTION: 'DIR' is in use by another t3tune run").
class OutputDirectory {
 public:
  OutputDirectory(const std::string& dir, const std::string& option, bool keep_leftover = false);
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  const std::string& path() const { return staging_; }    // write here
  const std::string& final_path() const { return dir_; }  // name it in messages
  // A path under path() as it will be named after Commit (for "wrote ..." messages).
  std::string FinalName(const std::string& staged_path) const;
  void Commit();
  // A run that fails keeps DIR.partial (tune: its checkpoint is where --resume continues).
  void KeepOnFailure() { keep_on_failure_ = true; }

 private:
  std::string dir_, staging_, option_;
  std::vector<int> lock_fds_;
  bool committed_ = false, keep_on_failure_ = false;
};

// The lock of a set of output files named after one of them, PATH (identify's model file, its report, table
// and progress beside it): from construction to destruction an exclusive flock on the file PATH.lock, so a
// second run writing PATH fails at once with InputError("OPTION: 'PATH' is in use by another t3tune run").
// The flock dies with its process (also on SIGKILL): a PATH.lock a killed run left holds nothing and the next
// run takes it. The file is removed on release.
class OutputFileLock {
 public:
  OutputFileLock(const std::string& path, const std::string& option);
  ~OutputFileLock();
  OutputFileLock(const OutputFileLock&) = delete;
  OutputFileLock& operator=(const OutputFileLock&) = delete;

 private:
  std::string lock_path_;
  int fd_ = -1;
};

// A set of output files at arbitrary paths (a model file and its report), written as a whole: Stage(path)
// names the file to write instead (PATH.partial), Commit() renames every staged file into place after all of
// them were written. Without Commit every staged file is removed, so no file of the set appears.
class OutputFiles {
 public:
  OutputFiles() = default;
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  std::string Stage(const std::string& final_path);
  void Commit();

 private:
  std::vector<std::pair<std::string, std::string>> staged_;  // (staged, final)
  bool committed_ = false;
};

}  // namespace t3tune
