// HDF5 files of sphere packings (micro::Packing), through the HDF5 C API of
// the one HDF5 library of the process (docs/design.md).
//
// Layout of a packing file (all datasets double, SI units):
//   /cell      3 x 3   cell matrix h, row-major, columns = edge vectors [m]
//   /position  N x 3   sphere centres [m]
//   /radius    N       [m]
//   /velocity  N x 3   fluctuating velocities [m/s]   (optional)
//   /spin      N x 3   [rad/s]                        (optional)
//   attribute "format" = "unsat-fe2 packing 1" on the root group.
#pragma once

#include "micro/sphere.h"

#include <string>

namespace coupling
{
/// Write `p` to `file` (written under `temp`, default the hidden .NAME.tmp.PID beside
/// file, then renamed). Throws std::runtime_error naming the file on failure.
void save_packing(const micro::Packing &p,
                  const std::string &file,
                  const std::string &temp = "");

/// Read a packing written by save_packing. Throws std::runtime_error naming
/// the file and the dataset on a missing file or a malformed dataset.
micro::Packing load_packing(const std::string &file);

} // namespace coupling
