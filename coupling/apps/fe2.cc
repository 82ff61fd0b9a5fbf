// fe2: macroscopic runs (strip footing, slope) on the deal.II solver; every
// Gauss point is a continuum material point (subsection Material, or
// calibrated from DEM cells: Coupling/Fidelity = continuum) or a periodic DEM
// cell (Coupling/Fidelity = adaptive | full, subsections Micro, Coupling,
// Capillary bridges). Outputs and units: docs/fe2.md.
//
//   fe2 FILE.prm [--output DIR] [--set "Sub/Entry=value"]... [--restart DIR]
//   fe2 --help
#include "coupling/app/cli.h"
#include "coupling/app/provenance.h"
#include "coupling/app/run_log.h"
#include "coupling/fe2/dem_runs.h"
#include "coupling/io/checkpoint.h"

#include <deal.II/base/mpi.h>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <unsat_fe2_version.h>

namespace
{
const char *usage =
    "usage: fe2 FILE.prm [--output DIR] [--set \"Sub/Entry=value\"]... [--check]\n"
    "           [--restart DIR]\n"
    "       fe2 --help   (lists every entry of FILE.prm)\n"
    "  --check    read and validate the parameters, print them, do no work\n"
    "  --version  print the version (and git describe of the build) and exit\n"
    "  --restart  continue the run from DIR/checkpoint.h5 (same parameters\n"
    "             except subsection Output and Macro/Threads per rank),\n"
    "             writing into DIR (or --output)\n";

/// fe2 --restart of a run whose checkpoint is of its end: says so (root) and
/// returns true (nothing to do); throws InputError on a checkpoint that does
/// not fit the parameters.
bool restart_already_finished(const coupling::Fe2Parameters &params,
                              const std::string &used,
                              const MPI_Comm comm,
                              const bool root)
{
  if (params.restart_dir.empty())
    return false;
  const std::string file = params.restart_dir + "/checkpoint.h5";
  coupling::CheckpointInfo info;
  try
  {
    info = coupling::inspect_checkpoint(file, coupling::restart_fingerprint(used), comm);
  }
  catch (const std::runtime_error &e)
  {
    throw coupling::InputError("fe2 --restart: " + std::string(e.what()));
  }
  if (info.finished)
  {
    if (root)
      std::cout << "fe2: the run of " << file << " already finished (its checkpoint "
                << "is of the end, after " << info.global_step
                << " steps); nothing to do, nothing written: its results are in "
                << params.restart_dir << "\n";
    return true;
  }
  return false;
}

/// The output directory made ready by root before any work (a failed run
/// leaves neither an empty directory nor a lone used.prm) into `directory`,
/// and the log opened in it; an error on root is thrown as InputError on
/// every rank.
void open_output_directory(const coupling::Fe2Parameters &params,
                           const MPI_Comm comm,
                           const bool root,
                           std::unique_ptr<coupling::OutputDirectory> &directory)
{
  std::string error;
  if (root)
    try
    {
      directory = std::make_unique<coupling::OutputDirectory>(
          params.output.directory,
          "fe2",
          std::vector<std::string>{"used.prm", "log.txt", ".log.txt.tmp"});
      coupling::run_log::open(params.output.directory, !params.restart_dir.empty());
      coupling::remove_stale_temporaries(
          params.output.directory,
          {"curve.csv", "summary.json", "used.prm", "checkpoint.h5"});
    }
    catch (const coupling::InputError &e)
    {
      error = e.what();
    }
  error = dealii::Utilities::MPI::broadcast(comm, error, 0);
  if (!error.empty())
    throw coupling::InputError(error);
}

/// The result lines on stdout: what was found, compared with the analytic
/// value where there is one.
template <typename Result>
void print_result(const Result &r, const coupling::Fe2Parameters &params)
{
  if (r.stopped)
    std::cout << "fe2: " << r.message << "\n";
  else
  {
    std::cout << "fe2: " << macro::to_string(r.type) << ": " << r.message << "\n";
    // the headline says what was found, and compares only a found limit
    std::cout << "fe2: " << r.limit_description << "\n";
    if (!r.limit_detected)
      std::cout << "fe2: no limit reached"
                << (r.type == macro::LoadingType::suction_change
                        ? " (the last suction that stood at y = 0: " +
                              std::to_string(r.failure_suction) + " Pa)"
                        : std::string());
    else if (r.type == macro::LoadingType::settlement)
      std::cout << "fe2: capacity (" << coupling::to_string(r.limit_kind) << ") "
                << r.limit_pressure << " Pa";
    else if (r.type == macro::LoadingType::suction_change)
      std::cout << "fe2: failure suction (" << coupling::to_string(r.limit_kind) << ") "
                << r.failure_suction << " Pa at y = 0 (suction stage load factor "
                << r.limit_load_factor << ")";
    else if (r.type == macro::LoadingType::gravity_increase)
      std::cout << "fe2: limit gravity factor (" << coupling::to_string(r.limit_kind)
                << ") " << r.limit_gravity_factor;
    else
      std::cout << "fe2: factor of safety " << r.factor_of_safety;
    if (r.analytic > 0.0)
    {
      std::cout << (r.limit_detected ? " (analytic " : " (for comparison, analytic ")
                << r.analytic;
      if (r.analytic_residual > 0.0)
        std::cout << ", at the residual angle " << r.analytic_residual;
      std::cout << ": " << r.analytic_name << ")";
    }
    std::cout << "; " << r.steps << " steps, " << r.newton_iterations
              << " Newton iterations, " << r.wall_time << " s; results in "
              << params.output.directory << "\n";
  }
}
} // namespace

int main(int argc, char **argv)
{
  if (unsat_fe2::print_version_if_asked("fe2", argc, argv))
    return 0;
  coupling::record_run_start(argc, argv, unsat_fe2::version, unsat_fe2::git_describe);
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool root     = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  // log.txt: what rank 0 writes (held until the output directory is ready)
  coupling::run_log::Scope log(root);
  coupling::Fe2Parameters params;
  std::string used;
  // the output directory, made ready (root) before any work; a failed run
  // leaves neither an empty directory nor a lone used.prm
  std::unique_ptr<coupling::OutputDirectory> directory;
  try
  {
    const auto cl = coupling::parse_command_line(argc, argv);
    dealii::ParameterHandler prm;
    coupling::Fe2Parameters::declare_parameters(prm);
    if (cl.help)
    {
      if (root)
      {
        std::cout << "fe2 " << coupling::version() << "\n" << usage << "\nEntries:\n";
        coupling::print_entries(prm, std::cout);
      }
      return 0;
    }
    if (cl.positional.size() != 1)
      throw coupling::InputError(std::string("fe2: expected one parameter file\n") +
                                 usage);
    coupling::read_parameters(prm, cl.positional[0], cl);
    // a restart continues in its own directory unless --output names another
    // (never in the .prm's Output/Directory: that may hold another run)
    if (!cl.restart_dir.empty() && cl.output_dir.empty())
      coupling::set_entry(prm, "Output/Directory", cl.restart_dir, "fe2 --restart");
    try
    {
      params.parse_parameters(prm);
    }
    catch (const std::invalid_argument &e)
    {
      throw coupling::InputError("fe2: error in parameter file \"" + cl.positional[0] +
                                 "\": " + e.what());
    }
    params.restart_dir = cl.restart_dir;
    std::ostringstream os;
    prm.print_parameters(os, dealii::ParameterHandler::PRM);
    used = os.str();
    if (const std::string &mesh = params.macro.mesh_file;
        !mesh.empty() && !std::ifstream(mesh))
      throw coupling::InputError("fe2: cannot open Macro/Mesh file \"" + mesh +
                                 "\": " + coupling::os_reason());
    if (cl.check_only)
    {
      if (root)
        std::cout << "fe2: parameters of " << cl.positional[0] << " are valid\n" << used;
      return 0;
    }
    if (restart_already_finished(params, used, comm, root))
      return 0;
    open_output_directory(params, comm, root, directory);
  }
  catch (const coupling::InputError &e)
  {
    if (root)
      std::cerr << coupling::with_program("fe2", e.what()) << "\n";
    return 2;
  }
  try
  {
    const auto r = coupling::run_fe2(params, comm, used);
    if (directory)
      directory->keep();
    if (root)
      print_result(r, params);
  }
  catch (const coupling::InputError &e)
  {
    // input found wrong once the run has started (e.g. a corrupt bridge table)
    if (root)
      std::cerr << coupling::error_line("fe2", e.what()) << "\n";
    return 2;
  }
  catch (const std::exception &e)
  {
    if (root)
      std::cerr << coupling::error_line("fe2", e.what()) << "\n";
    return 1;
  }
  return 0;
}
