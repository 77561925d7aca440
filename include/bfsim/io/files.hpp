// Output files: how bfsim writes into folders it may not own.
//
// Rules every output follows (issue #10):
//  * bfsim replaces only regular files. A path that exists as anything else (a symbolic link, a
//    folder, a FIFO, a device) is refused with InputError (exit 2), never followed or replaced.
//  * Files are written to a unique temporary name in the same folder (.NAME.tmp.<pid>.<n>,
//    created with O_CREAT|O_EXCL|O_NOFOLLOW) and renamed into place; the final name is lstat'ed
//    just before the rename.
//  * A write the disk refuses (full disk, I/O error) is an OutputError (exit 1) and leaves no
//    temporary file behind.
//  * A run folder is written by one process at a time (flock on DIR/.bfsim.lock).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace bfsim {

// The disk refused a write (full, I/O error, quota): not bad input. The CLI exits 1.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The files and folders bfsim writes in a run folder, in one place: a folder holding any of them
// (or a NAME.partial of them) is not reused without --force.
const std::vector<std::string>& run_folder_names();

// Refuses (InputError naming `path` and `field`) a path that exists and is not a regular file.
// Symbolic links are refused, not followed.
void check_output_file(const std::filesystem::path& path, const std::string& field = "");

// Refuses a path that exists and is not a folder (a symbolic link to a folder included), and a
// file-system root. A missing folder is fine.
void check_output_folder(const std::filesystem::path& dir, const std::string& field = "--out");

// Creates `dir` (and its parents) unless it exists; InputError "cannot create the output folder".
// Returns true when it created `dir` itself.
bool create_output_folder(const std::filesystem::path& dir, const std::string& field = "--out");

// Writes `text` to `path` atomically (unique temporary file in the same folder, then rename).
// InputError if `path` exists and is not a regular file or its folder is missing; OutputError if
// the disk refuses the write.
void write_file_atomically(const std::filesystem::path& path, const std::string& text,
                           const std::string& field = "");

// Low-level pieces of the above, for writers that stream (recorder, frames).
// Creates a new file (O_CREAT|O_EXCL|O_NOFOLLOW|O_WRONLY|O_CLOEXEC); InputError when it cannot.
int create_new_file(const std::filesystem::path& path, const std::string& field = "");
// Writes all bytes or throws OutputError naming `shown`.
void write_all(int fd, const void* data, std::size_t n, const std::filesystem::path& shown);
// Closes `fd`, throwing OutputError (naming `shown`) if the close reports a lost write.
void close_checked(int fd, const std::filesystem::path& shown);
// A unique temporary name beside `final_path`: DIR/.NAME.tmp.<pid>.<counter>.
std::filesystem::path temporary_name(const std::filesystem::path& final_path);
// Renames `tmp` onto `final_path` after checking (lstat) that the latter is missing or a regular
// file; removes `tmp` and throws otherwise.
void rename_into_place(const std::filesystem::path& tmp, const std::filesystem::path& final_path,
                       const std::string& field = "");

// Refuses (InputError) a run folder whose files are not regular files (a trajectory.csv that is a
// symbolic link to /etc/passwd, say) before it is read.
void check_run_folder_files(const std::filesystem::path& dir);

// An exclusive lock on a folder (flock on DIR/.bfsim.lock, removed when released). A second
// writer gets InputError "is being written by another bfsim process". With `best_effort`, a folder
// where the lock file cannot be created (read-only) is not locked instead of refused.
class FolderLock {
 public:
  explicit FolderLock(const std::filesystem::path& dir, const std::string& field = "--out",
                      bool best_effort = false);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

// A run folder being written, from the check to the end.
//  * `dir` must be missing or a real folder (not a symbolic link, not a file, not "/").
//  * Without `force`, a folder holding any of run_folder_names() is refused (InputError): the
//    files may be the user's own.
//  * With `force` and such files present, the new run is written into DIR/.bfsim.new.<pid> and
//    only commit() replaces the old run's files with it; until then the old run is intact.
//  * Destroyed without commit() (an error, or an interrupted forced rerun), everything the new
//    run wrote is removed: the folder is as it was before.
class OutputDir {
 public:
  OutputDir(const std::filesystem::path& dir, bool force, const std::string& field = "--out");
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  // Where the run's files go now: dir(), or the staging folder of a forced rerun.
  const std::filesystem::path& write_dir() const { return staging_.empty() ? dir_ : staging_; }
  // True when a previous run is being replaced (a forced rerun over existing files).
  bool replacing() const { return !staging_.empty(); }
  // Makes the new files the folder's content (OutputError if a rename fails).
  void commit();

 private:
  void discard() noexcept;

  std::filesystem::path dir_, staging_;
  bool created_ = false, committed_ = false, owns_names_ = false;
  std::optional<FolderLock> lock_;
};

}  // namespace bfsim
