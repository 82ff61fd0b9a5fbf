// Per-sphere storage of the DEM cell.
//
// Layout (docs/performance.md, the pair kernel): one packed record of 96 bytes
// per sphere (struct Sphere below), three rows of four doubles:
// (x, radius), (v, 1/m), (w, 1/I); micro/simd_kernels.h static_asserts the size.
// The pair loop reads position, radius, velocity and spin (the vectorised
// kernel loads the three rows whole and transposes them, micro/simd_kernels.h);
// only the integrator reads the inverse mass and inertia. Forces and torques,
// which the pair loop writes, live in a second array (Wrench, 48 bytes). A
// record carries no index: at every neighbour-list rebuild the records are
// re-sorted in spatial bin order (Cell::rebuild, micro/cell_impl.h), and the
// caller's index of record k is kept beside them in the Cell (Cell::id(k), the
// array id_), so exported arrays are always in the caller's order.
#pragma once

#include "micro/tensor.h"

#include <cstdint>
#include <vector>

namespace micro
{
/// One sphere, as stored inside a Cell (96 bytes).
struct Sphere
{
  Vec3 x;             ///< position [m], Cartesian, inside the cell after a rebuild
  double radius;      ///< [m]
  Vec3 v;             ///< fluctuating velocity v - L x [m/s] (affine part removed)
  double inv_mass;    ///< 1/m [1/kg]
  Vec3 w;             ///< spin (angular velocity) [rad/s]
  double inv_inertia; ///< 1/(2/5 m r^2) [1/(kg m^2)]
};

/// Force and torque on one sphere, accumulated by the pair loop.
struct Wrench
{
  Vec3 f; ///< resultant force [N]
  Vec3 t; ///< resultant torque about the centre [N m]
};

/// A packing as plain arrays, in the caller's order: what micro exposes for
/// files (written and read by coupling/io/packing_io, HDF5).
struct Packing
{
  Mat3 h = Mat3::Identity();  ///< cell matrix, columns = edge vectors [m]
  std::vector<Vec3> position; ///< sphere centres [m]
  std::vector<double> radius; ///< [m]
  std::vector<Vec3> velocity; ///< fluctuating velocities [m/s] (empty = zero)
  std::vector<Vec3> spin;     ///< [rad/s] (empty = zero)

  std::size_t size() const { return radius.size(); }

  /// Throws std::invalid_argument naming the sphere for a non-finite or
  /// non-positive radius, a non-finite position, mismatched array sizes, a
  /// singular cell, or a sphere wider than half the cell.
  void validate() const;

  /// Solid fraction sum(4/3 pi r^3) / det(h) [-].
  double solid_fraction() const;
};

} // namespace micro
