#include "macro/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace macro
{
namespace
{
std::string reason()
{
  return std::strerror(errno);
}

std::string directory_of(const std::string &name)
{
  const std::string::size_type slash = name.find_last_of('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : name.substr(0, slash);
}

/// fsync of an existing file or directory; false (errno set) on failure.
bool sync_path(const std::string &path, bool directory)
{
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0)
    return false;
  const bool ok = ::fsync(fd) == 0;
  const int e   = errno;
  ::close(fd);
  errno = e;
  return ok;
}

/// `text` into `path` (created or truncated) and fsync; false (errno set) on
/// failure.
bool write_synced(const std::string &path, const std::string &text)
{
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0)
    return false;
  const char *p    = text.data();
  std::size_t left = text.size();
  while (left > 0)
  {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
    {
      const int e = n < 0 ? errno : EIO;
      ::close(fd);
      errno = e;
      return false;
    }
    p += n;
    left -= std::size_t(n);
  }
  if (::fsync(fd) != 0)
  {
    const int e = errno;
    ::close(fd);
    errno = e;
    return false;
  }
  return ::close(fd) == 0;
}
} // namespace

std::string temporary_name(const std::string &name)
{
  const std::string::size_type slash = name.find_last_of('/');
  return slash == std::string::npos
             ? "." + name + ".tmp"
             : name.substr(0, slash + 1) + "." + name.substr(slash + 1) + ".tmp";
}

void write_files_atomically(const std::vector<AtomicFile> &files)
{
  std::vector<std::string> temps;
  for (const AtomicFile &f : files)
    temps.push_back(f.temp.empty() ? temporary_name(f.name) : f.temp);
  auto remove_temps = [&]()
  {
    for (const std::string &t : temps)
      std::remove(t.c_str());
  };
  for (std::size_t k = 0; k < files.size(); ++k)
    if (!write_synced(temps[k], files[k].text))
    {
      const std::string why = reason();
      remove_temps();
      throw std::runtime_error("cannot write the output file " + temps[k] + " (for " +
                               files[k].name + "): " + why);
    }
  std::vector<std::string> dirs;
  for (std::size_t k = 0; k < files.size(); ++k)
  {
    if (std::rename(temps[k].c_str(), files[k].name.c_str()) != 0)
    {
      const std::string why = reason();
      for (std::size_t j = k; j < files.size(); ++j)
        std::remove(temps[j].c_str());
      throw std::runtime_error("cannot rename " + temps[k] + " to " + files[k].name +
                               ": " + why);
    }
    const std::string d = directory_of(files[k].name);
    if (dirs.empty() || dirs.back() != d)
      dirs.push_back(d);
  }
  // the renames themselves on disk (a failure here loses nothing written)
  for (const std::string &d : dirs)
    sync_path(d, true);
}

void write_file_atomically(const std::string &name,
                           const std::function<void(std::ostream &)> &writer)
{
  std::ostringstream out;
  writer(out); // a writer that throws leaves no temporary and the old file
  if (!out)
    throw std::runtime_error("cannot write the output file " + name +
                             " (its content failed)");
  write_files_atomically({{name, out.str(), ""}});
}

void write_file_atomically(const std::string &name, const std::string &text)
{
  write_files_atomically({{name, text, ""}});
}

void publish_file(const std::string &written, const std::string &target)
{
  if (!sync_path(written, false))
    throw std::runtime_error("cannot sync " + written + " (for " + target +
                             "): " + reason());
  if (std::rename(written.c_str(), target.c_str()) != 0)
    throw std::runtime_error("cannot rename " + written + " to " + target + ": " +
                             reason());
  sync_path(directory_of(target), true);
}
} // namespace macro
