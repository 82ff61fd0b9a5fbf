// Checkpoint and restart of fe2 runs in HDF5 (docs/fe2.md, "Checkpoints").
// One file holds what a run needs to continue exactly: the identity of the
// mesh (built deterministically from the .prm; the checkpoint stores the cell
// ids in the global p4est order), the displacement as per-cell dof values,
// every material point's saved state keyed by (cell id, quadrature index),
// macro::Problem's stage loop state and the driver's own state (curve rows,
// counters, output records). Cells are found by id, so a checkpoint can be
// read on another rank count. Written collectively to a temporary file and
// renamed.
#pragma once

#include "macro/problem.h"

#include <mpi.h>
#include <string>
#include <utility>
#include <vector>

namespace coupling
{
/// The driver's state besides macro::Problem.
struct RunState
{
  unsigned int stage = 0;        ///< index of the current stage in the driver's list
  macro::StageState stage_state; ///< its loop state
  unsigned int steps_before       = 0;   ///< converged steps of the finished stages
  unsigned int newton_before      = 0;   ///< their Newton iterations
  double last_settlement          = 0.0; ///< [m] of the last converged step
  bool last_band                  = false;
  unsigned int last_global_step   = 0;
  unsigned int field_index        = 0;    ///< next fields_NNNN index
  double last_written             = -1.0; ///< label of the last fields written
  double wall_before              = 0.0;  ///< [s] wall time of earlier invocations
  unsigned long long history_rows = 0;    ///< steps in histories.h5
  std::string curve;                      ///< curve.csv so far
  /// The driver's counters of the run so far (Fe2Driver::counters; the same
  /// on all ranks; empty: none), so that a restarted run's summary counts
  /// every invocation.
  std::vector<double> driver_counters;
};

/// What a checkpoint says about its run before anything is set up.
struct CheckpointInfo
{
  bool finished            = false; ///< written at the end of the run
  unsigned int global_step = 0;     ///< converged steps so far
};

/// Open `file` and check that it is a checkpoint written with the parameters
/// of `fingerprint` (collective on `comm`): the check of a restart that can be
/// made before any work is done. Throws std::runtime_error naming the file
/// when it is missing, not HDF5, truncated, not a checkpoint or of other
/// parameters.
CheckpointInfo inspect_checkpoint(const std::string &file,
                                  const std::string &fingerprint,
                                  MPI_Comm comm);

/// The parameter text that must match between a run and its restart: the
/// printed .prm without subsection Output (output and checkpoint settings may
/// change on a restart) and without the entries that set resources only
/// (`Macro/Threads per rank`: the results are bit for bit the same).
std::string restart_fingerprint(const std::string &printed_prm);

/// Write `file` (collective on the problem's communicator).
template <int dim>
void write_checkpoint(const std::string &file,
                      macro::Problem<dim> &problem,
                      const RunState &state,
                      const std::string &fingerprint);

/// Restore `problem` (after setup()) from `file` and return the driver state.
/// Throws std::runtime_error naming the file when it is missing, corrupt,
/// truncated, of another mesh or of other parameters.
template <int dim>
RunState read_checkpoint(const std::string &file,
                         macro::Problem<dim> &problem,
                         const std::string &fingerprint);
} // namespace coupling
