// rve: standalone periodic DEM cell tests (isotropic, triaxial, simple shear,
// calibration of a Mohr-Coulomb envelope). See docs/rve.md.
//
//   rve FILE.prm [--output DIR] [--set "Sub/Entry=value"]... [--check]
//   rve bridge ...        (capillary bridge sub-command, when built)
//   rve --help
#include "coupling/app/cli.h"
#include "coupling/app/provenance.h"
#include "coupling/app/run_log.h"
#include "coupling/rve/rve_run.h"

#if __has_include("coupling/rve/bridge_command.h")
#include "coupling/rve/bridge_command.h"
#define UNSAT_HAVE_BRIDGE_COMMAND 1
#endif

#include <cstring>
#include <deal.II/base/mpi.h>
#include <iostream>
#include <optional>
#include <unsat_fe2_version.h>

namespace
{
const char *usage =
    "usage: rve FILE.prm [--output DIR] [--set \"Sub/Entry=value\"]... [--check]\n"
    "           [--restart DIR]\n"
    "       rve bridge ...   (capillary bridge sub-command)\n"
    "       rve --help   (lists every entry of FILE.prm)\n"
    "  --check    read and validate the parameters, print them, do no work\n"
    "  --restart  continue a loading path from DIR/checkpoint.h5 (same parameters\n"
    "             except subsection Output), writing into DIR (or --output)\n"
    "  --version  print the version (and git describe of the build) and exit\n";

/// The first word that is neither an option nor an option's value.
const char *first_positional(int argc, char **argv)
{
  for (int k = 1; k < argc; ++k)
  {
    if (std::strcmp(argv[k], "--output") == 0 || std::strcmp(argv[k], "--set") == 0 ||
        std::strcmp(argv[k], "--restart") == 0)
    {
      ++k;
      continue;
    }
    if (argv[k][0] != '-')
      return argv[k];
  }
  return nullptr;
}
} // namespace

int main(int argc, char **argv)
{
  if (unsat_fe2::print_version_if_asked("rve", argc, argv))
    return 0;
  coupling::record_run_start(argc, argv, unsat_fe2::version, unsat_fe2::git_describe);
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const char *word = first_positional(argc, argv);
  if (word && std::strcmp(word, "bridge") == 0)
  {
#ifdef UNSAT_HAVE_BRIDGE_COMMAND
    return coupling::run_bridge_command(argc, argv);
#else
    std::cerr << "rve: the 'bridge' sub-command is not part of this build\n";
    return 2;
#endif
  }
  std::optional<coupling::run_log::Scope> log;
  try
  {
    const auto cl = coupling::parse_command_line(argc, argv);
    dealii::ParameterHandler prm;
    coupling::declare_rve_parameters(prm);
    if (cl.help)
    {
      std::cout << "rve " << coupling::version() << "\n" << usage << "\nEntries:\n";
      coupling::print_entries(prm, std::cout);
      return 0;
    }
    if (cl.positional.size() != 1)
      throw coupling::InputError(std::string("rve: expected one parameter file\n") +
                                 usage);
    coupling::read_parameters(prm, cl.positional[0], cl);
    // a restart continues in its own directory unless --output names another
    if (!cl.restart_dir.empty() && cl.output_dir.empty())
      coupling::set_entry(prm, "Output/Directory", cl.restart_dir, "rve --restart");
    if (cl.check_only)
    {
      coupling::check_rve(prm);
      std::cout << "rve: parameters of " << cl.positional[0] << " are valid\n";
      prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
      return 0;
    }
    // log.txt: what rank 0 writes from here on (its file opens with the
    // output directory)
    log.emplace(dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0);
    coupling::run_rve(prm, cl.restart_dir);
  }
  catch (const coupling::InputError &e)
  {
    std::cerr << coupling::with_program("rve", e.what()) << "\n";
    return 2;
  }
  catch (const std::exception &e)
  {
    std::cerr << "\n" << coupling::error_line("rve", e.what()) << "\n";
    return 1;
  }
  return 0;
}
