// Provenance of a run, written as summary.json "provenance" by rve and fe2
// (docs/rve.md, docs/fe2.md): the version, the command line, where and when
// the run started, the ranks, the wall and the CPU time.
#pragma once

#include "coupling/app/json.h"

#include <mpi.h>
#include <string>

namespace coupling
{
/// Record the start of a run: now (wall clock and the process's CPU time so
/// far), the command line `argv`, the project version and `git describe` of
/// the build (the mains pass those of unsat_fe2_version.h; argc = 0: the
/// command line is read from /proc/self/cmdline when asked). Without this call
/// a run's provenance counts from the start of the process and reads the
/// command line from /proc/self/cmdline, with git describe "unknown".
void record_run_start(int argc,
                      const char *const *argv,
                      const std::string &version,
                      const std::string &git_describe);

/// The provenance object: version, git_describe, command_line (shell quoted),
/// working_directory, start_utc (ISO 8601), host, mpi_ranks (of `comm`),
/// wall_time_s and cpu_time_s (user + system, getrusage) since the recorded
/// start. Collective over `comm` (the CPU time is summed over its ranks; the
/// host is rank 0's); without MPI initialised, of this process alone.
Json provenance(MPI_Comm comm);

/// `argv` as one line a shell reads back as the same words.
std::string shell_quoted(int argc, const char *const *argv);
} // namespace coupling
