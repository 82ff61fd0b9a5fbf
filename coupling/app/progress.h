// The progress line of a long run on stderr and in log.txt (run_log.h).
#pragma once

#include "coupling/app/run_log.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

namespace coupling
{
/// Progress line on stderr. On a terminal it is refreshed in place (\r) at
/// most once per second and log.txt gets it as a plain line every 10 s;
/// otherwise (a file, a pipe) it is a plain line every 10 s, in both.
class Progress
{
 public:
  Progress(bool on, std::string what)
      : on_(on)
      , tty_(run_log::stderr_is_terminal())
      , what_(std::move(what))
      , t0_(std::chrono::steady_clock::now())
      , shown_(t0_)
      , logged_(t0_)
  {
  }
  void update(double fraction, const std::string &info)
  {
    if (!on_)
      return;
    const auto now = std::chrono::steady_clock::now();
    auto since = [&](auto t) { return std::chrono::duration<double>(now - t).count(); };
    const bool end   = fraction >= 1.0;
    const bool show  = tty_ && (since(shown_) >= 1.0 || end);
    const bool plain = (since(logged_) >= plain_interval || end) && !(end && ended_);
    if (!show && !plain)
      return;
    const double el  = since(t0_);
    const double eta = fraction > 1e-6 ? el * (1.0 - fraction) / fraction : 0.0;
    char line[512];
    std::snprintf(line,
                  sizeof line,
                  "%s %5.1f%% %s elapsed %.0f s ETA %.0f s",
                  what_.c_str(),
                  100.0 * std::min(1.0, fraction),
                  info.c_str(),
                  el,
                  eta);
    if (show)
    {
      run_log::to_terminal_only("\r" + std::string(line) + "   ");
      shown_     = now;
      refreshed_ = true;
    }
    if (plain)
    {
      if (tty_)
        run_log::to_log_only(std::string(line) + "\n");
      else
        std::fprintf(stderr, "%s\n", line);
      logged_ = now;
      ended_  = end;
    }
  }
  void done()
  {
    if (refreshed_)
      run_log::to_terminal_only("\n");
  }

 private:
  static constexpr double plain_interval = 10.0; ///< [s] between plain lines
  bool on_, tty_;
  std::string what_;
  std::chrono::steady_clock::time_point t0_, shown_, logged_;
  bool refreshed_ = false; ///< a \r line is on the terminal
  bool ended_     = false; ///< the plain line at 100 % was written
};
} // namespace coupling
