// log.txt of a run (docs/rve.md, docs/fe2.md): a copy of what rank 0 writes to
// stdout and stderr, through C stdio (printf) and C++ streams (std::cout,
// std::cerr) alike. Held in memory until the output directory is known, then
// written to DIR/log.txt as it comes (no buffer of its own: a killed run
// leaves the log up to its last write). A new log replaces the previous
// run's log.txt when its first bytes are written (hidden .log.txt.tmp until
// then), so a run killed before it printed anything leaves the old log whole.
#pragma once

#include <string>

namespace coupling::run_log
{
/// Tee stdout and stderr from now on (call on rank 0 only; again: nothing).
void start();

/// Write what was teed so far into `dir`/log.txt and the rest as it comes:
/// truncated first, or appended to with `append` (a restart). Without start(),
/// nothing. Throws InputError when the file cannot be opened.
void open(const std::string &dir, bool append);

/// Restore stdout and stderr and close log.txt (at the end of a run).
void stop();

/// Write `text` to the terminal's stderr only (a progress line refreshed
/// with \r), or to log.txt only.
void to_terminal_only(const std::string &text);
void to_log_only(const std::string &text);

/// Whether stderr (the process's own, before any tee) is a terminal.
bool stderr_is_terminal();

/// While alive: start() (on `root`), at its end stop().
class Scope
{
 public:
  explicit Scope(bool root);
  ~Scope();
  Scope(const Scope &)            = delete;
  Scope &operator=(const Scope &) = delete;

 private:
  bool on_;
};
} // namespace coupling::run_log
