// write_file_atomic(): temporary file in the target's directory, fsync, rename (POSIX).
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

WriteResult write_in_place(const std::string& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) return failure(WriteStatus::CannotCreate, "cannot open '" + path + "': " + reason(errno));
  const int err = write_all(fd, bytes);
  const int close_err = ::close(fd) == 0 ? 0 : errno;
  if (err != 0) return failure(WriteStatus::WriteFailed, "failed writing '" + path + "': " + reason(err));
  if (close_err != 0)
    return failure(WriteStatus::WriteFailed, "failed writing '" + path + "': " + reason(close_err));
  return {};
}

mode_t current_umask() {
  // umask() can only be read by setting it; the CLI calls this from one thread.
  const mode_t m = ::umask(0);
  ::umask(m);
  return m;
}

}  // namespace

WriteResult write_file_atomic(const std::filesystem::path& path_in, std::string_view bytes) {
  std::string path = path_in.string();
  if (path.empty()) return failure(WriteStatus::CannotCreate, "cannot create a file with an empty name");

  mode_t mode = 0666 & ~current_umask();
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return failure(WriteStatus::CannotCreate, "'" + path + "' is a directory");
    if (!S_ISREG(st.st_mode)) return write_in_place(path, bytes);
    mode = st.st_mode & 07777;
    // Follow a symbolic link: replace the file it names, keep the link.
    struct stat lst {};
    if (::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
      std::error_code ec;
      const auto target = std::filesystem::canonical(path_in, ec);
      if (!ec) path = target.string();
    }
  }

  const std::filesystem::path target(path);
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  const std::string name = target.filename().string();
  std::string templ = (dir / ("." + name + ".tmp-XXXXXX")).string();
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  const int fd = ::mkstemp(buf.data());
  if (fd < 0) return failure(WriteStatus::CannotCreate, "cannot create '" + path + "': " + reason(errno));
  const std::string tmp(buf.data());

  auto fail = [&](int err, const char* what) {
    ::unlink(tmp.c_str());
    return failure(WriteStatus::WriteFailed, "failed writing '" + path + "' (" + what + "): " + reason(err) +
                                                 "; the file is unchanged");
  };
  if (const int err = write_all(fd, bytes); err != 0) {
    ::close(fd);
    return fail(err, "write");
  }
  if (::fchmod(fd, mode) != 0) {
    const int err = errno;
    ::close(fd);
    return fail(err, "chmod");
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    return fail(err, "fsync");
  }
  if (::close(fd) != 0) return fail(errno, "close");
  if (::rename(tmp.c_str(), path.c_str()) != 0) return fail(errno, "rename");
  // Make the rename itself durable (best effort: some file systems refuse fsync on a directory).
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
  return {};
}

}  // namespace pickline
