// A non-periodic cell: six rigid frictionless planar walls (docs/design.md
// "WallBox"), written as a body effect of the DEM cell (micro/effects.h).
//
// The spheres live in a periodic Cell that is larger than the box (no
// periodic image ever interacts, checked every step) and is never deformed
// (L = 0); the walls are planes x_k = lo_k and x_k = hi_k. Each axis k is
// either strain controlled (the box length L_k = hi_k - lo_k follows a
// prescribed rate, compression positive) or stress controlled (a servo on the
// wall stress). Both walls of an axis move symmetrically.
//
// Sphere-wall contact: linear, frictionless, normal stiffness kn = E r (the
// pair stiffness 2 E r1 r2/(r1 + r2) of the sphere against its mirror image,
// so the cell's time-step bound covers it), force along the wall normal
// through the centre (no torque). Walls carry no liquid bridges: in a wet
// scene the walls stay dry (the study's walls are frictionless boundaries;
// what they carry is the total stress).
//
// Wall stress (what the study reports): sigma_kk = (F_lo,k + F_hi,k) / (2 A_k),
// A_k the current wall area, compression positive; shear components 0
// (frictionless walls). At equilibrium it equals the Love-Weber stress of all
// forces over the box volume including the wall contacts,
//   (1/V_box) [sum_pairs f (x) l + sum_wall contacts F d n (x) n]
// (d the centre-wall distance): wall_measure() reports both, and the
// residual of that identity measures the distance to equilibrium.
#pragma once

#include "micro/dry.h"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace micro
{
struct Walls
{
  struct Params
  {
    // ---- user settings ----
    double modulus = 1e8;                    ///< E of the wall contact: kn = E r [Pa]
    std::array<bool, 3> stress_controlled{}; ///< per axis
    Vec3 target_stress     = Vec3::Zero();   ///< wall stress targets, compr. + [Pa]
    Vec3 strain_rate       = Vec3::Zero();   ///< prescribed -dL/L/dt, compr. + [1/s]
    double max_strain_rate = 1.0;            ///< cap of servoed |dL/L/dt| [1/s]
    double gain            = 0.05; ///< fraction of the stress error per step [-]
    // ---- state (set by make_wall_box, updated by the cell every step) ----
    Vec3 lo         = Vec3::Zero(); ///< wall positions [m]
    Vec3 hi         = Vec3::Zero();
    Vec3 max_length = Vec3::Zero(); ///< largest L_k with no periodic interaction [m]
    Vec3 rate       = Vec3::Zero(); ///< dL_k/dt of the last step [m/s]
    // reactions of the last step: compressive forces [N], stiffness [N/m]
    Vec3 force_lo = Vec3::Zero(), force_hi = Vec3::Zero();
    Vec3 stiffness_lo = Vec3::Zero(), stiffness_hi = Vec3::Zero();
    Mat3 moment          = Mat3::Zero(); ///< sum F d n (x) n of wall contacts [N m]
    std::size_t contacts = 0;            ///< sphere-wall contacts of the last step
    bool enabled         = false;        ///< false: the effect does nothing

    Vec3 lengths() const { return hi - lo; }
    double volume() const
    {
      const Vec3 l = lengths();
      return l[0] * l[1] * l[2];
    }
    /// Wall stress of axis k [Pa] (mean of the two walls, compression +).
    double stress(int k) const
    {
      const Vec3 l   = lengths();
      const double a = l[(k + 1) % 3] * l[(k + 2) % 3];
      return 0.5 * (force_lo[k] + force_hi[k]) / a;
    }

    void validate() const
    {
      if (!enabled)
        return;
      if (!(modulus > 0.0 && std::isfinite(modulus)))
        throw std::invalid_argument("Walls: modulus must be > 0 [Pa]");
      if (!(gain > 0.0 && gain <= 1.0))
        throw std::invalid_argument("Walls: servo gain must be in (0, 1] (got " +
                                    std::to_string(gain) + ")");
      if (!(max_strain_rate > 0.0))
        throw std::invalid_argument("Walls: max strain rate must be > 0 [1/s]");
      if (!target_stress.allFinite() || !strain_rate.allFinite())
        throw std::invalid_argument("Walls: targets are not finite");
      for (int k = 0; k < 3; ++k)
        if (!(hi[k] > lo[k]))
          throw std::invalid_argument("Walls: hi must exceed lo on every axis");
    }
  };

  /// Servo and motion of the walls from the reactions of the previous step,
  /// then reset of the reaction sums.
  static void begin_step(Params &p, double dt)
  {
    if (!p.enabled)
      return;
    const Vec3 l = p.lengths();
    for (int k = 0; k < 3; ++k)
    {
      double rate = -p.strain_rate[k] * l[k]; // dL/dt
      if (p.stress_controlled[k])
      {
        const double area = l[(k + 1) % 3] * l[(k + 2) % 3];
        const double err  = p.target_stress[k] - p.stress(k);
        // moving both walls by -dL/2 changes the mean wall force by K dL/4
        const double K   = 0.25 * (p.stiffness_lo[k] + p.stiffness_hi[k]);
        const double cap = p.max_strain_rate * l[k];
        rate = K > 0.0 ? -p.gain * err * area / (K * dt) : (err > 0 ? -cap : cap);
        rate = std::clamp(rate, -cap, cap);
      }
      p.rate[k] = rate;
      p.lo[k] -= 0.5 * rate * dt;
      p.hi[k] += 0.5 * rate * dt;
      if (!(p.hi[k] - p.lo[k] < p.max_length[k]) || !(p.hi[k] > p.lo[k]))
      {
        std::ostringstream m;
        m << "Walls: box length " << p.hi[k] - p.lo[k] << " m on axis " << k
          << " left (0, " << p.max_length[k]
          << ") m: the box expanded beyond its periodic host cell or collapsed";
        throw DivergenceError(m.str());
      }
    }
    p.force_lo.setZero();
    p.force_hi.setZero();
    p.stiffness_lo.setZero();
    p.stiffness_hi.setZero();
    p.moment.setZero();
    p.contacts = 0;
  }

  static void add_forces(Params &p, const Vec3 &x, double r, Vec3 &f, Vec3 &)
  {
    if (!p.enabled)
      return;
    const double kn = p.modulus * r;
    for (int k = 0; k < 3; ++k)
    {
      const double d_lo = x[k] - p.lo[k], d_hi = p.hi[k] - x[k];
      if (d_lo < r)
      {
        const double F = kn * (r - d_lo);
        f[k] += F;
        p.force_lo[k] += F;
        p.stiffness_lo[k] += kn;
        p.moment(k, k) += F * d_lo;
        ++p.contacts;
      }
      if (d_hi < r)
      {
        const double F = kn * (r - d_hi);
        f[k] -= F;
        p.force_hi[k] += F;
        p.stiffness_hi[k] += kn;
        p.moment(k, k) += F * d_hi;
        ++p.contacts;
      }
    }
  }
};

/// A periodic packing turned into a wall box: walls tangent to the outermost
/// spheres, the spheres centred in a host cell `host_factor` times larger
/// than the box plus the margin `margin` [m] (>= the largest interaction
/// cutoff 2 r_max + range + skin of the scene), so the box may expand to
/// host_factor x its size before a periodic image could interact.
struct WallBox
{
  Packing packing;     ///< spheres in the host cell
  Walls::Params walls; ///< lo, hi, max_length set; controls to be set
};

inline WallBox make_wall_box(const Packing &periodic, double host_factor, double margin)
{
  periodic.validate();
  if (!(host_factor >= 1.0) || !(margin > 0.0))
    throw std::invalid_argument("make_wall_box: host factor >= 1 and margin > 0");
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (std::size_t i = 0; i < periodic.size(); ++i)
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], periodic.position[i][k] - periodic.radius[i]);
      hi[k] = std::max(hi[k], periodic.position[i][k] + periodic.radius[i]);
    }
  WallBox b;
  const Vec3 len   = hi - lo;
  const Vec3 host  = host_factor * len + Vec3::Constant(2.0 * margin);
  b.packing        = periodic;
  b.packing.h      = host.asDiagonal();
  const Vec3 shift = 0.5 * (host - len) - lo;
  for (Vec3 &x : b.packing.position)
    x += shift;
  b.walls.enabled    = true;
  b.walls.lo         = 0.5 * (host - len);
  b.walls.hi         = b.walls.lo + len;
  b.walls.max_length = host - Vec3::Constant(margin);
  return b;
}

/// What a wall box measures at the last measured step of its cell.
struct WallMeasure
{
  Vec3 lengths    = Vec3::Zero(); ///< box lengths [m]
  double volume   = 0;            ///< box volume [m^3]
  Mat3 stress     = Mat3::Zero(); ///< wall stress (diagonal), compr. + [Pa]
  Mat3 internal   = Mat3::Zero(); ///< Love-Weber stress of the pair forces / V_box [Pa]
  Mat3 boundary   = Mat3::Zero(); ///< Love-Weber stress of the wall contacts [Pa]
  Mat3 strain     = Mat3::Zero(); ///< diag -ln(L_k / L_k,ref) [-] (compr. +)
  double porosity = 0;            ///< 1 - V_solid / V_box [-]
  double rate     = 0;            ///< |D| of the walls [1/s]
  std::size_t wall_contacts = 0;
  /// max_k |sigma_kk - (internal + boundary)_kk| / max_k sigma_kk [-]
  double identity_residual = 0;
  double volume_scale      = 1; ///< V_host / V_box: multiplies a cell stress [-]
};

/// The wall-box quantities of `cell` (its body model holds Walls);
/// `reference` are the box lengths of zero strain [m].
template <typename CellT>
WallMeasure wall_measure(const CellT &cell, const Vec3 &reference)
{
  const Walls::Params &w = std::get<Walls::Params>(cell.body_params());
  WallMeasure m;
  m.lengths      = w.lengths();
  m.volume       = w.volume();
  m.volume_scale = cell.cell().volume() / m.volume;
  m.internal     = cell.measure().stress * m.volume_scale;
  m.boundary     = w.moment / m.volume;
  double smax = 0, rmax = 0;
  Mat3 D = Mat3::Zero();
  for (int k = 0; k < 3; ++k)
  {
    m.stress(k, k) = w.stress(k);
    m.strain(k, k) = -std::log(m.lengths[k] / reference[k]);
    D(k, k)        = w.rate[k] / m.lengths[k];
    smax           = std::max(smax, std::abs(m.stress(k, k)));
  }
  for (int k = 0; k < 3; ++k)
    rmax = std::max(rmax, std::abs(m.stress(k, k) - m.internal(k, k) - m.boundary(k, k)));
  m.identity_residual = smax > 0 ? rmax / smax : 0.0;
  m.porosity          = 1.0 - cell.solid_volume() / m.volume;
  m.rate              = D.norm();
  m.wall_contacts     = w.contacts;
  return m;
}

/// Porosity of the core of a wall box: the box [lo, hi] shrunk by `inset` on
/// every side, away from the looser layer along the flat walls (about half a
/// diameter at a porosity near 0.5). Estimated on a regular grid of sample
/// points (cell centres, spacing <= `spacing`): a point is solid if it lies in
/// any sphere of `p` (positions in the same frame as lo, hi; not wrapped). The
/// error is of order (spacing / r_min)^2. Throws std::invalid_argument for
/// spacing <= 0 or an empty core.
double core_porosity(
    const Packing &p, const Vec3 &lo, const Vec3 &hi, double inset, double spacing);

using DryWallBody  = BodyModel<Walls, LocalDamping>;
using DryWallScene = Scene<DryPair, DryWallBody>;
using DryWallCell  = Cell<DryWallScene>;
extern template class Cell<DryWallScene>;

} // namespace micro
