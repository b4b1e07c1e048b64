#pragma once
/// @file
/// OutputFolder: a command's results appear whole, or not at all.

#include <string>

#include "safedock/common/output_lock.h"

namespace safedock {

/// What OutputFolder::Folder does when its folder already exists.
enum class ExistingOutput {
  /// Commit replaces the old folder whole (in one rename); the old folder stays as it
  /// was if the command fails. Only an empty folder or one of safedock's results (it
  /// holds OutputFolder::kMarker) is replaced; any other folder is refused at
  /// construction, so that `--out` naming, say, a training run or a home folder
  /// never deletes it.
  kReplace,
  /// Construction refuses a path that exists.
  kRefuse,
};

/// The results of one command, built in a temporary sibling folder "<final>.tmp.<pid>"
/// and moved into place by Commit: a command that fails (an exception, a return
/// without Commit) leaves no results, no temporary folder and no lock file behind,
/// and the previous results, if any, untouched. The final path is locked
/// (OutputLock) from construction to destruction, so a second command on the same
/// path is refused while this one runs; temporary folders of processes that no
/// longer run (killed ones) are removed at construction.
///
///     OutputFolder out = OutputFolder::Folder(options.out_dir);
///     WriteFileAtomically(out.File("summary.json"), json);   // into the temporary folder
///     out.Commit();                                          // now options.out_dir holds it
class OutputFolder {
 public:
  /// The file every folder of results holds (what kReplace may replace).
  static constexpr const char* kMarker = ".safedock-results";

  /// Results that are the folder `folder` (see ExistingOutput). Throws
  /// std::runtime_error naming the folder if it is in use, exists and may not be
  /// replaced, is a file or a symbolic link, or cannot be created.
  static OutputFolder Folder(const std::string& folder, ExistingOutput existing = ExistingOutput::kReplace);
  /// Results that are files beside `main_file` in its folder (`plan`: REF.yaml with
  /// REF.csv and figures): written into the temporary folder, Commit moves each into
  /// the folder of `main_file`, replacing files of the same names, `main_file` last.
  /// Throws std::runtime_error if `main_file` names a folder.
  static OutputFolder FilesBeside(const std::string& main_file);

  /// Removes the temporary folder unless Commit succeeded, then releases the lock.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// The temporary folder to write into.
  const std::string& path() const { return temporary_; }
  /// path() + "/" + `name`.
  std::string File(const std::string& name) const { return temporary_ + "/" + name; }
  /// Where the results go (the folder, or `main_file`), without trailing slashes.
  const std::string& final_path() const { return lock_.folder(); }

  /// Moves the results into place (see Folder and FilesBeside) and syncs the folder
  /// holding them. Throws std::runtime_error with the path and the system's reason
  /// on failure; the results are then not in place (files already moved are removed).
  void Commit();

 private:
  OutputFolder(const std::string& path, bool files_beside, ExistingOutput existing);
  void CommitFolder();
  void CommitFiles();

  OutputLock lock_;
  bool files_beside_;
  std::string temporary_;
  bool committed_ = false;
};

}  // namespace safedock
