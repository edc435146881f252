// write_file_atomic() and AtomicFileWriter: temporary file in the target's directory, fsync,
// rename (POSIX).
//
// Why each step:
//  - same directory: rename(2) is atomic only within one file system;
//  - mkstemp: a unique name, created with O_EXCL, so two writers never share a temporary;
//  - fsync before rename: otherwise a crash right after the rename can leave an empty file
//    under the target's name on file systems that reorder metadata and data (ext4 delalloc);
//  - fchmod: mkstemp creates 0600; the result should look like a file created by open(0666);
//  - special files (devices, FIFOs) are not regular files that can be replaced: renaming over
//    /dev/null would replace the device node. They are written in place.
#include "pickline/common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

namespace pickline {

namespace {

std::string reason(int err) { return std::strerror(err); }

WriteResult failure(WriteStatus status, std::string text) { return {status, std::move(text)}; }

// Writes every byte (partial writes and EINTR retried); returns 0 or the errno.
int write_all(int fd, std::string_view bytes) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return 0;
}

mode_t current_umask() {
  // umask() can only be read by setting it; the CLI calls this from one thread.
  const mode_t m = ::umask(0);
  ::umask(m);
  return m;
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(const std::filesystem::path& path_in) : path_(path_in.string()) {
  if (path_.empty()) {
    status_ = failure(WriteStatus::CannotCreate, "cannot create a file with an empty name");
    return;
  }
  mode_t mode = 0666 & ~current_umask();
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      status_ = failure(WriteStatus::CannotCreate, "'" + path_ + "' is a directory");
      return;
    }
    if (!S_ISREG(st.st_mode)) {  // a device or FIFO: in place
      fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
      if (fd_ < 0) status_ = failure(WriteStatus::CannotCreate, "cannot open '" + path_ + "': " + reason(errno));
      return;
    }
    mode = st.st_mode & 07777;
    // Follow a symbolic link: replace the file it names, keep the link.
    struct stat lst {};
    if (::lstat(path_.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
      std::error_code ec;
      const auto target = std::filesystem::canonical(path_in, ec);
      if (!ec) path_ = target.string();
    }
  }
  mode_ = mode;
  const std::filesystem::path target(path_);
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  dir_ = dir.string();
  std::string leaf = ".";  // hidden: ".NAME.tmp-XXXXXX"
  leaf += target.filename().string();
  leaf += ".tmp-XXXXXX";
  const std::string templ = (dir / leaf).string();
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  fd_ = ::mkstemp(buf.data());
  if (fd_ < 0) {
    status_ = failure(WriteStatus::CannotCreate, "cannot create '" + path_ + "': " + reason(errno));
    return;
  }
  tmp_ = buf.data();
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (!done_ && !tmp_.empty()) ::unlink(tmp_.c_str());
}

bool AtomicFileWriter::write(std::string_view bytes) {
  if (!status_.ok() || done_) return false;
  if (const int err = write_all(fd_, bytes); err != 0) {
    status_ = failure(WriteStatus::WriteFailed, "failed writing '" + path_ + "' (write): " + reason(err) +
                                                    (tmp_.empty() ? "" : "; the file is unchanged"));
    return false;
  }
  return true;
}

WriteResult AtomicFileWriter::commit() {
  if (!status_.ok() || done_) return status_;
  auto fail = [&](int err, const char* what) {
    status_ = failure(WriteStatus::WriteFailed, "failed writing '" + path_ + "' (" + what + "): " + reason(err) +
                                                    (tmp_.empty() ? "" : "; the file is unchanged"));
    return status_;
  };
  if (tmp_.empty()) {  // a special file, written in place
    const int err = ::close(fd_) == 0 ? 0 : errno;
    fd_ = -1;
    done_ = true;
    return err == 0 ? status_ : fail(err, "close");
  }
  if (::fchmod(fd_, mode_) != 0) return fail(errno, "chmod");
  if (::fsync(fd_) != 0) return fail(errno, "fsync");
  const int close_err = ::close(fd_) == 0 ? 0 : errno;
  fd_ = -1;
  if (close_err != 0) return fail(close_err, "close");
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) return fail(errno, "rename");
  done_ = true;
  // Make the rename itself durable (best effort: some file systems refuse fsync on a directory).
  const int dfd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
  return status_;
}

WriteResult write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  AtomicFileWriter out(path);
  if (!out.status().ok()) return out.status();
  out.write(bytes);
  return out.commit();
}

}  // namespace pickline
