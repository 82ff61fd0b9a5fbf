// Command line and .prm handling shared by the executables `rve` and `fe2`.
// Parameters are read with deal.II's ParameterHandler; every error names the
// file, line and entry before any work is done.
#pragma once

#include "coupling/app/errors.h"

#include <deal.II/base/parameter_handler.h>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace coupling
{
/// What a user typed after the program name.
struct CommandLine
{
  std::string program;                 ///< argv[0] base name
  std::vector<std::string> positional; ///< non-option words (sub-command, .prm file)
  std::string output_dir;              ///< --output DIR (empty: the .prm's)
  std::string restart_dir;             ///< --restart DIR (fe2 only; empty: none)
  /// --set "Subsection/Entry=value", in the order given.
  std::vector<std::pair<std::string, std::string>> sets;
  bool help = false; ///< --help or -h
  /// --check: read and validate the parameters, print them, do no work.
  bool check_only = false;

  /// Options of the form --name VALUE that a program accepts besides the common
  /// ones; their values are in `extra`, in order.
  std::vector<std::pair<std::string, std::string>> extra;
};

/// Parse argv. `extra_options` lists further accepted "--name" options that
/// take one value (e.g. "--r1" for `rve bridge`). Throws InputError on an
/// unknown option or a missing value.
CommandLine parse_command_line(int argc,
                               char **argv,
                               const std::vector<std::string> &extra_options = {});

/// Read `prm_file` into `prm` (declared beforehand), then apply the overrides
/// of `cl` (--set, then --output into "Output/Directory" when declared). Each
/// failure is an InputError naming the file, line and entry, or the --set.
/// `skip_undefined`: entries and subsections not declared are ignored (a
/// program that reads a few subsections of another program's file).
void read_parameters(dealii::ParameterHandler &prm,
                     const std::string &prm_file,
                     const CommandLine &cl,
                     bool skip_undefined = false);

/// The line printed for an error of `program`: "PROGRAM: error: WHAT", with a
/// leading "PROGRAM: " of `what` dropped (messages thrown deep inside often
/// name the program already).
std::string error_line(const std::string &program, const std::string &what);

/// `what` prefixed with "PROGRAM: " unless it starts so already (the line
/// printed for an InputError).
std::string with_program(const std::string &program, const std::string &what);

/// The reason the operating system gives for the last failed call (errno).
std::string os_reason();

/// Remove what a killed run left in `dir` of the temporary files of `names`:
/// NAME.tmp, NAME.tmp.PID and .NAME.tmp (written, then renamed to NAME, by an
/// earlier run that did not finish writing them).
void remove_stale_temporaries(const std::string &dir,
                              const std::vector<std::string> &names);

/// The output directory of a run, made ready before any work is done:
/// created (with missing parents) and probed with a file written and
/// removed. Throws InputError naming the directory and the operating
/// system's reason when it cannot be created or written. When the run fails
/// (the object is destroyed without keep()), what the run left is taken
/// back: the files of `own` that did not exist before are removed if the
/// directory holds nothing else, then the directories this object created if
/// they are empty. A directory that existed keeps everything it had.
class OutputDirectory
{
 public:
  OutputDirectory(const std::string &dir,
                  const std::string &program,
                  const std::vector<std::string> &own = {"used.prm"});
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory &)            = delete;
  OutputDirectory &operator=(const OutputDirectory &) = delete;
  /// The run succeeded (or stopped cleanly): leave everything.
  void keep() { keep_ = true; }

 private:
  std::string dir_;
  std::vector<std::string> created_; ///< directories created, deepest last
  std::vector<std::string> new_own_; ///< files of `own` absent before
  bool keep_ = false;
};

/// Set one entry given as "Sub/Sub/Entry" to `value`, checked against the
/// entry's pattern. `origin` names where the setting came from (for errors).
void set_entry(dealii::ParameterHandler &prm,
               const std::string &path,
               const std::string &value,
               const std::string &origin);

/// Print every declared entry with its default, allowed range and
/// documentation, in .prm syntax.
void print_entries(const dealii::ParameterHandler &prm, std::ostream &out);

/// Project version string.
std::string version();

} // namespace coupling
