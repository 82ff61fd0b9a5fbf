#include "coupling/app/run_log.h"

#include "coupling/app/errors.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <iostream>
#include <streambuf>
#include <unistd.h>

namespace coupling::run_log
{
namespace
{
bool started = false;
int log_fd   = -1;
std::string held; // what was teed before open()
// A new log is written under a hidden name and renamed to log.txt once its
// first bytes are in it (or at stop()): until then the directory keeps the
// previous run's log.txt, and a run killed in between never leaves a 0-byte
// log.txt behind (stability/fault_kill9).
std::string pending_tmp, pending_final;
FILE *c_out = nullptr, *c_err = nullptr; // the original stdout, stderr
FILE *tee_out = nullptr, *tee_err = nullptr;
std::streambuf *cpp_out = nullptr, *cpp_err = nullptr; // std::cout's, std::cerr's

/// Rename the hidden new log to log.txt (once; nothing when appending).
void publish()
{
  if (pending_tmp.empty())
    return;
  // (ENOENT: a failed run's output directory took its files back)
  if (std::rename(pending_tmp.c_str(), pending_final.c_str()) != 0 && errno != ENOENT)
    std::fprintf(c_err ? c_err : stderr,
                 "warning: cannot rename %s to %s: %s\n",
                 pending_tmp.c_str(),
                 pending_final.c_str(),
                 std::strerror(errno));
  pending_tmp.clear();
}

void to_log(const char *s, std::size_t n)
{
  if (log_fd < 0)
  {
    if (started)
      held.append(s, n);
    return;
  }
  if (n == 0)
    return;
  while (n > 0)
  {
    const ssize_t w = ::write(log_fd, s, n);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0)
      return; // a full disk loses the log, not the run
    s += w;
    n -= static_cast<std::size_t>(w);
  }
  publish();
}

/// A streambuf without a buffer of its own: each write goes to the original
/// streambuf and to the log.
class TeeBuf : public std::streambuf
{
 public:
  explicit TeeBuf(std::streambuf *to)
      : to_(to)
  {
  }

 protected:
  int_type overflow(int_type c) override
  {
    if (traits_type::eq_int_type(c, traits_type::eof()))
      return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    to_log(&ch, 1);
    return to_->sputc(ch);
  }
  std::streamsize xsputn(const char *s, std::streamsize n) override
  {
    to_log(s, static_cast<std::size_t>(n));
    return to_->sputn(s, n);
  }
  int sync() override { return to_->pubsync(); }

 private:
  std::streambuf *to_;
};

// A C stream (fopencookie) that writes to the original FILE and to the log.
ssize_t cookie_write(void *file, const char *s, std::size_t n)
{
  to_log(s, n);
  std::fwrite(s, 1, n, static_cast<FILE *>(file));
  std::fflush(static_cast<FILE *>(file));
  return static_cast<ssize_t>(n);
}

FILE *tee_of(FILE *file, const int mode)
{
  cookie_io_functions_t io{};
  io.write = cookie_write;
  FILE *t  = fopencookie(file, "w", io);
  if (t)
    std::setvbuf(t, nullptr, mode, BUFSIZ);
  return t;
}
} // namespace

void start()
{
  if (started)
    return;
  std::fflush(stdout);
  std::fflush(stderr);
  std::cout.flush();
  c_out   = stdout;
  c_err   = stderr;
  tee_out = tee_of(c_out, _IOLBF); // whole lines, as a terminal shows them
  tee_err = tee_of(c_err, _IONBF);
  if (!tee_out || !tee_err)
    return;          // no log rather than no run
  stdout  = tee_out; // glibc: the standard streams are assignable variables
  stderr  = tee_err;
  cpp_out = std::cout.rdbuf(new TeeBuf(std::cout.rdbuf())); // freed by stop()
  cpp_err = std::cerr.rdbuf(new TeeBuf(std::cerr.rdbuf())); // (or never: exit)
  started = true;
}

void open(const std::string &dir, const bool append)
{
  if (!started)
    return;
  const std::string file = dir + "/log.txt";
  const std::string tmp  = dir + "/.log.txt.tmp";
  const std::string name = append ? file : tmp;
  const int fd           = ::open(
      name.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_TRUNC), 0644);
  if (fd < 0)
    throw InputError("cannot write " + name + ": " + std::strerror(errno));
  publish(); // an earlier open()'s log, if it is still hidden
  if (log_fd >= 0)
    ::close(log_fd);
  log_fd = fd;
  if (!append)
  {
    pending_tmp   = tmp;
    pending_final = file;
  }
  if (!held.empty())
    to_log(held.data(), held.size());
  held.clear();
}

void stop()
{
  if (!started)
    return;
  std::fflush(stdout);
  std::cout.flush();
  std::cerr.flush();
  delete std::cout.rdbuf(cpp_out); // the TeeBufs of start()
  delete std::cerr.rdbuf(cpp_err);
  stdout = c_out;
  stderr = c_err;
  std::fclose(tee_out);
  std::fclose(tee_err);
  publish(); // a run that wrote nothing still replaces the previous log
  if (log_fd >= 0)
    ::close(log_fd);
  log_fd  = -1;
  started = false;
  held.clear();
}

void to_terminal_only(const std::string &text)
{
  FILE *f = started ? c_err : stderr;
  std::fwrite(text.data(), 1, text.size(), f);
  std::fflush(f);
}

void to_log_only(const std::string &text)
{
  to_log(text.data(), text.size());
}

bool stderr_is_terminal()
{
  return ::isatty(STDERR_FILENO) == 1;
}

Scope::Scope(const bool root)
    : on_(root)
{
  if (on_)
    start();
}

Scope::~Scope()
{
  if (on_)
    stop();
}
} // namespace coupling::run_log
