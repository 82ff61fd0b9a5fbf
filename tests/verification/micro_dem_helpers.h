// Small packings shared by the DEM tests (generated, deterministic).
#pragma once

#include "micro/dry.h"
#include "micro/packing.h"

#include <random>

namespace dem_test
{
inline micro::LinearContact::Params contact()
{
  micro::LinearContact::Params c;
  c.youngs_modulus  = 1e8;
  c.stiffness_ratio = 0.5;
  c.friction        = 0.5;
  return c;
}
inline micro::LocalDamping::Params damping()
{
  micro::LocalDamping::Params d;
  d.coefficient = 0.2;
  return d;
}
inline micro::CellParameters cell_parameters()
{
  micro::CellParameters cp;
  cp.density = 2650.0;
  cp.safety  = 0.2;
  return cp;
}
/// A dense frictional packing of n spheres (D50 1 mm, ratio 2) at 50 kPa,
/// generated quickly (coarse tolerances): a realistic contact network.
inline micro::Packing small_packing(std::size_t n, std::uint64_t seed = 7)
{
  micro::PackingParameters pp;
  pp.n_spheres              = n;
  pp.d50                    = 1e-3;
  pp.size_ratio             = 2.0;
  pp.seed                   = seed;
  pp.pressure               = 50e3;
  pp.initial_solid_fraction = 0.2;
  pp.pressure_tolerance     = 0.02;
  pp.unbalanced_tolerance   = 0.02;
  return micro::generate_packing(pp, contact(), damping(), cell_parameters());
}

/// A frictionless, undamped cell of `small_packing(n, packing_seed)` with
/// random velocities (1e-3 m/s) and spins (1 rad/s) drawn from
/// `velocity_seed` (time-step safety 0.05): the closed system of the
/// conservation tests (momentum and energy are exact invariants).
inline micro::DryCell
conservative_cell(std::size_t n, std::uint64_t packing_seed, std::uint64_t velocity_seed)
{
  micro::Packing p = small_packing(n, packing_seed);
  std::mt19937_64 rng(velocity_seed);
  std::normal_distribution<double> g(0.0, 1.0);
  p.velocity.assign(p.size(), micro::Vec3::Zero());
  p.spin.assign(p.size(), micro::Vec3::Zero());
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    p.velocity[i] = 1e-3 * micro::Vec3(g(rng), g(rng), g(rng));
    p.spin[i]     = 1.0 * micro::Vec3(g(rng), g(rng), g(rng));
  }
  micro::LinearContact::Params c = contact();
  c.friction                     = 0.0;
  micro::LocalDamping::Params d;
  d.coefficient            = 0.0;
  micro::CellParameters cp = cell_parameters();
  cp.safety                = 0.05;
  return micro::DryCell(p, {c}, {d}, cp);
}

} // namespace dem_test
