// Writing a file so that nobody sees it half written and no planted link redirects the write:
// the contents go to a temporary file created beside the target with O_CREAT | O_EXCL | O_NOFOLLOW
// (an existing file or symbolic link at that name is never opened, another name is tried), are
// fsync'ed, and the temporary is renamed over the target. A symbolic link (or anything but a
// regular file) at the target's own name is refused, not replaced. These nodes often run as root,
// where following a link planted in a shared directory would overwrite any file of the system.
#pragma once

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace rgbd_people_tracking
{
namespace atomic_file_detail
{
inline bool fail(std::string* error, const std::string& message)
{
  if (error)
    *error = message;
  return false;
}

inline std::string directoryOf(const std::string& path)
{
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos)
    return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

inline bool writeAll(int fd, const std::string& contents)
{
  size_t written = 0;
  while (written < contents.size())
  {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    written += static_cast<size_t>(n);
  }
  return true;
}
}  // namespace atomic_file_detail

// The temporary is first `path + ".tmp." + pid`, then that with ".1", ".2", ... while names are taken.
// false (and `error` naming the path and the reason) when nothing could be written; the target is
// then unchanged.
inline bool writeFileAtomically(const std::string& path, const std::string& contents, std::string* error)
{
  using atomic_file_detail::fail;
  struct stat target;
  if (::lstat(path.c_str(), &target) == 0)
  {
    if (S_ISLNK(target.st_mode))
      return fail(error, "refusing to write " + path + ": it is a symbolic link (remove it or write elsewhere)");
    if (!S_ISREG(target.st_mode))
      return fail(error, "refusing to write " + path + ": it exists and is not a regular file");
  }
  else if (errno != ENOENT)
    return fail(error, "cannot write " + path + ": " + std::strerror(errno));

  const std::string base = path + ".tmp." + std::to_string(::getpid());
  std::string temporary;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt)
  {
    temporary = attempt == 0 ? base : base + "." + std::to_string(attempt);
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST)
      return fail(error, "cannot write " + path + ": cannot create " + temporary + ": " + std::strerror(errno));
  }
  if (fd < 0)
    return fail(error, "cannot write " + path + ": every temporary name " + base + "[.N] is taken");
  if (!atomic_file_detail::writeAll(fd, contents) || ::fsync(fd) != 0)
  {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    ::unlink(temporary.c_str());
    return fail(error, "cannot write " + path + ": writing " + temporary + " failed: " + reason);
  }
  ::close(fd);
  if (::rename(temporary.c_str(), path.c_str()) != 0)
  {
    const std::string reason = std::strerror(errno);
    ::unlink(temporary.c_str());
    return fail(error, "cannot write " + path + ": " + reason);
  }
  // The rename itself survives a power cut only once the directory is synced too.
  const int directory = ::open(atomic_file_detail::directoryOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory >= 0)
  {
    ::fsync(directory);
    ::close(directory);
  }
  return true;
}
}  // namespace rgbd_people_tracking
