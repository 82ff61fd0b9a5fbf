#include "coupling/app/provenance.h"

#include <chrono>
#include <ctime>
#include <fstream>
#include <iterator>
#include <sys/resource.h>
#include <unistd.h>
#include <vector>

namespace coupling
{
namespace
{
double cpu_seconds()
{
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval &t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return s(u.ru_utime) + s(u.ru_stime);
}

std::string utc_iso8601(const std::chrono::system_clock::time_point t)
{
  const std::time_t c = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&c, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

/// The command line of this process from /proc/self/cmdline (NUL separated).
std::string own_command_line()
{
  std::ifstream f("/proc/self/cmdline", std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(f)), {});
  std::vector<std::string> words;
  for (std::size_t at = 0; at < all.size();)
  {
    const std::size_t end = all.find('\0', at);
    words.push_back(all.substr(at, end == std::string::npos ? end : end - at));
    at = end == std::string::npos ? all.size() : end + 1;
  }
  std::vector<const char *> argv;
  for (const std::string &w : words)
    argv.push_back(w.c_str());
  return shell_quoted(static_cast<int>(argv.size()), argv.data());
}

struct Start
{
  std::chrono::steady_clock::time_point steady = std::chrono::steady_clock::now();
  std::chrono::system_clock::time_point wall   = std::chrono::system_clock::now();
  double cpu                                   = 0.0; // at the start (process start: 0)
  std::string command_line;                           // empty: read when asked
  std::string version      = UNSAT_FE2_VERSION;
  std::string git_describe = "unknown";
};

Start &start()
{
  static Start s; // first use: by record_run_start, or at the latest by provenance()
  return s;
}
// the process start for runs never recorded (a test calling run_fe2)
[[maybe_unused]] const Start &process_start = start();
} // namespace

std::string shell_quoted(const int argc, const char *const *argv)
{
  std::string line;
  for (int k = 0; k < argc; ++k)
  {
    const std::string w = argv[k];
    const bool plain =
        !w.empty() &&
        w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRS"
                            "TUVWXYZ0123456789_./=:,+-@%") == std::string::npos;
    if (k)
      line += ' ';
    if (plain)
      line += w;
    else
    {
      line += '\'';
      for (const char c : w)
        line += c == '\'' ? std::string("'\\''") : std::string(1, c);
      line += '\'';
    }
  }
  return line;
}

void record_run_start(const int argc,
                      const char *const *argv,
                      const std::string &version,
                      const std::string &git_describe)
{
  Start &s       = start();
  s.steady       = std::chrono::steady_clock::now();
  s.wall         = std::chrono::system_clock::now();
  s.cpu          = cpu_seconds();
  s.command_line = argc > 0 ? shell_quoted(argc, argv) : std::string();
  s.version      = version;
  s.git_describe = git_describe;
}

Json provenance(MPI_Comm comm)
{
  const Start &s = start();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - s.steady).count();
  double cpu = cpu_seconds() - s.cpu;
  int ranks = 1, mpi_on = 0;
  MPI_Initialized(&mpi_on);
  char host[256] = "";
  if (gethostname(host, sizeof host - 1) != 0)
    host[0] = '\0';
  if (mpi_on && comm != MPI_COMM_NULL)
  {
    MPI_Comm_size(comm, &ranks);
    double sum = 0.0;
    MPI_Allreduce(&cpu, &sum, 1, MPI_DOUBLE, MPI_SUM, comm);
    cpu = sum;
    MPI_Bcast(host, sizeof host, MPI_CHAR, 0, comm);
  }
  Json p;
  p["version"]           = s.version;
  p["git_describe"]      = s.git_describe;
  p["command_line"]      = s.command_line.empty() ? own_command_line() : s.command_line;
  char cwd[4096]         = "";
  p["working_directory"] = getcwd(cwd, sizeof cwd) ? cwd : "";
  p["start_utc"]         = utc_iso8601(s.wall);
  p["host"]              = host;
  p["mpi_ranks"]         = ranks;
  p["wall_time_s"]       = json_number(wall, 6);
  p["cpu_time_s"]        = json_number(cpu, 6);
  return p;
}
} // namespace coupling
