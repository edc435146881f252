#pragma once
//! \file Writing an output file without ever leaving a fragment behind.
//!
//! A writer that truncates its target and then fails (disk full, quota, I/O error) destroys the
//! old file and leaves a partial new one: `profile-batch --in x.csv --out x.csv` on a full disk
//! lost its input that way. write_file_atomic() writes a temporary file in the target's directory,
//! flushes it to the disk (fsync), gives it the target's permissions and renames it over the
//! target, so the path names either the old file or the complete new one, never a fragment.

#include <filesystem>
#include <string>
#include <string_view>

namespace pickline {

//! Outcome of write_file_atomic().
enum class WriteStatus {
  Ok,            //!< the file holds exactly the bytes given
  CannotCreate,  //!< nothing was written: the path is a directory, or its directory is missing or read-only
  WriteFailed,   //!< a write, fsync, close or the final rename failed (e.g. disk full); the target is unchanged
};

//! Result of write_file_atomic(): status and, when not Ok, a sentence naming the path and the
//! system's reason ("cannot create '/ro/x.csv': Permission denied").
struct WriteResult {
  WriteStatus status{WriteStatus::Ok};  //!< what happened
  std::string message;                  //!< empty when Ok

  [[nodiscard]] bool ok() const noexcept { return status == WriteStatus::Ok; }
};

//! The streaming form of write_file_atomic(), for output too large to hold in memory (the
//! simulation trace): the constructor creates the temporary file (or opens a special file in
//! place), write() appends, commit() fsyncs and renames. Destroyed without a successful commit(),
//! it removes the temporary: the target keeps its old content. Never throws.
class AtomicFileWriter {
 public:
  //! Creates the temporary file for `path`; status() says whether that worked (CannotCreate).
  explicit AtomicFileWriter(const std::filesystem::path& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  //! Ok until something failed; then the first failure (later calls change nothing).
  [[nodiscard]] const WriteResult& status() const noexcept { return status_; }
  //! Appends every byte; false (and status() WriteFailed) when a write failed.
  bool write(std::string_view bytes);
  //! Makes the file the target (fsync, permissions, rename); the first failure otherwise.
  [[nodiscard]] WriteResult commit();

 private:
  std::string path_;   // the file finally written (a symbolic link resolved)
  std::string tmp_;    // the temporary; empty when writing a special file in place
  std::string dir_;    // directory of path_ (fsynced after the rename)
  int fd_{-1};
  unsigned mode_{0};   // permissions of the result
  bool done_{false};
  WriteResult status_;
};

//! Writes `bytes` to `path` atomically (temporary file in the same directory + fsync + rename).
//! A symbolic link is followed (the file it names is replaced, the link kept). Special files that
//! cannot be replaced (character devices such as /dev/null or /dev/full, FIFOs) are written in
//! place, with every write checked. A new file gets the permissions 0666 minus the umask, an
//! existing one keeps its permissions. Never throws.
[[nodiscard]] WriteResult write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace pickline
