// The history rows of a cell test (one per history.csv row of rve) and their
// summary: the peak, the in-plane peak and the residual state.
#pragma once

#include "micro/cell.h"
#include "micro/tensor.h"

#include <cstdint>
#include <vector>

namespace coupling
{
struct Row
{
  std::uint64_t step;
  double time;
  micro::Mat3 strain, stress;
  double p, q, lode, porosity, coordination, unbalanced, kinetic, inertial, phi;
  std::vector<double> wet;  ///< wet_history_values (empty in a dry scene)
  std::vector<double> wall; ///< wall_columns values (empty in a periodic cell)
};

/// The columns of a history row that every cell measures, relative to the
/// path's start (step n0, time t0, strain e0).
Row measured_row(const micro::CellMeasure &m,
                 std::uint64_t n0,
                 double t0,
                 const micro::Mat3 &e0);

struct PathSummary
{
  Row peak, residual;
  double peak_phi = 0;
  Row peak_plane; ///< the row of the largest in-plane radius t
};

/// The peak (largest q), the in-plane peak (largest t) and the largest
/// mobilised friction angle of `rows`, and the residual state: the mean of
/// the last 10 % of the rows.
PathSummary summarise(const std::vector<Row> &rows);
} // namespace coupling
