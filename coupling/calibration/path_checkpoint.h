// The checkpoint of one strain-controlled cell path (rve's checkpoint.h5):
// what it holds, its file, and what a path run needs to write one.
#pragma once

#include "coupling/calibration/history.h"
#include "micro/cell.h"
#include "micro/packing.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace coupling
{
/// What a checkpoint of a loading path holds: enough to continue it bit for
/// bit (micro::CellState) and to write the same outputs as the uninterrupted
/// run (the summary written before the path, the rows so far).
struct PathCheckpoint
{
  std::string head;         ///< summary.json text written before the path
  micro::Packing base;      ///< the cell's packing before consolidation
  std::vector<double> cell; ///< append_cell_state of the path's cell
  std::vector<Row> rows;    ///< history rows so far
  micro::Mat3 e0        = micro::Mat3::Zero(); ///< strain at the start of the path
  micro::Mat3 L_last    = micro::Mat3::Zero(); ///< velocity gradient of the last step
  double t0             = 0;                   ///< time at the start of the path [s]
  std::uint64_t n0      = 0;                   ///< step count at the start of the path
  double porosity0      = 0;                   ///< porosity after consolidation
  double particle_steps = 0;                   ///< particle-steps so far (for the speed)
  double wall_before    = 0;                   ///< wall time so far [s]
};

/// The micro::CellState of a checkpoint's cell_state record; throws
/// std::invalid_argument when the record has values left over.
micro::CellState read_cell_state_record(const std::vector<double> &data);

/// Write `ck` to `file` (hidden temporary `temp`, then renamed).
void write_path_checkpoint(const std::string &file,
                           const std::string &temp,
                           const std::string &fingerprint,
                           const PathCheckpoint &ck);

/// Read a checkpoint written by write_path_checkpoint for the parameters of
/// `fingerprint`. Throws InputError naming the file when it is missing,
/// corrupt, truncated or of other parameters.
PathCheckpoint read_path_checkpoint(const std::string &file,
                                    const std::string &fingerprint);

/// Checkpointing of one loading path: where to write, how often, and the
/// parts of the checkpoint that are not the path's own.
struct PathCheckpointing
{
  std::uint64_t interval = 0; ///< DEM steps (0: none)
  std::string file, temp, fingerprint;
  PathCheckpoint fixed;                 ///< head, base, porosity0 (filled by the caller)
  std::function<double()> wall_seconds; ///< wall time of this invocation so far
  double particle_steps_before_path =
      0; ///< particle-steps before the path (all invocations)
  const PathCheckpoint *resume = nullptr; ///< continue this one
};
} // namespace coupling
