// Elastic-frictional contact between spheres (docs/physics.md §1): linear normal
// spring kn = 2 E R1 R2 / (R1 + R2) (or a constant kn), incremental tangential
// spring ks = alpha kn capped by the Coulomb limit |f_t| <= tan(phi_mu) f_n.
// The tangential spring is carried with the contact plane (projected on the
// current plane, rescaled to its length, and twisted with the mean spin about
// the normal: Luding 2008, Granular Matter 10:235, §2.3), so a rigid rotation
// of the pair changes no force (objectivity). The relative velocity at the
// contact point already vanishes for a rigid rotation (lever arms a1 + a2 =
// |l|), so no spurious sliding either.
#pragma once

#include "micro/effects.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace micro
{
struct LinearContact
{
  struct Params
  {
    double youngs_modulus   = 1e8; ///< contact modulus E [Pa]; kn = 2 E R1R2/(R1+R2)
    double normal_stiffness = 0.0; ///< constant kn [N/m], used instead of E when > 0
    double stiffness_ratio  = 0.5; ///< alpha = ks/kn [-]
    double friction         = 0.5; ///< Coulomb coefficient tan(phi_mu) [-]

    void validate() const
    {
      if (!(normal_stiffness > 0.0) &&
          !(youngs_modulus > 0.0 && std::isfinite(youngs_modulus)))
        throw std::invalid_argument("Contact: Young's modulus must be > 0 (got " +
                                    std::to_string(youngs_modulus) +
                                    ") unless a normal stiffness is given");
      if (!(normal_stiffness >= 0.0 && std::isfinite(normal_stiffness)))
        throw std::invalid_argument("Contact: normal stiffness must be >= 0 [N/m]");
      if (!(stiffness_ratio >= 0.0 && stiffness_ratio <= 10.0))
        throw std::invalid_argument(
            "Contact: stiffness ratio ks/kn must be in [0, 10] (got " +
            std::to_string(stiffness_ratio) + ")");
      if (!(friction >= 0.0 && std::isfinite(friction)))
        throw std::invalid_argument("Contact: friction coefficient must be >= 0 (got " +
                                    std::to_string(friction) + ")");
    }
  };

  /// Tangential spring elongation, in the contact plane [m] (zero when apart).
  struct State
  {
    Vec3 spring = Vec3::Zero();
  };

  static double range(const Params &, double) { return 0.0; }

  static double stiffness(const Params &p, double r1, double r2)
  {
    return p.normal_stiffness > 0.0 ? p.normal_stiffness
                                    : 2.0 * p.youngs_modulus * r1 * r2 / (r1 + r2);
  }

  // Mirror: simd::pair_forces (micro/simd_kernels.h) repeats this function
  // four pairs at a time, bit for bit; change both together
  // (tests/unit/micro_dem_simd_kernels.cc checks both).
  // Written component by component: this is the hot loop of every dry run
  // (scalar code is ~2x fewer instructions than Eigen's 2+1 packets on Vec3).
  static void apply(const Params &p, const PairGeometry &g, State &s, Vec3 &force)
  {
    if (g.gap >= 0.0)
    {
      s.spring.setZero();
      return;
    }
    const double nx = g.normal[0], ny = g.normal[1], nz = g.normal[2];
    const double kn = stiffness(p, g.r1, g.r2);
    const double fn = -kn * g.gap;
    double ux = s.spring[0], uy = s.spring[1], uz = s.spring[2];
    const double u2 = ux * ux + uy * uy + uz * uz;
    if (u2 > 0.0)
    {
      // carry the spring with the contact plane: project, twist, keep length
      const double un = nx * ux + ny * uy + nz * uz;
      ux -= nx * un;
      uy -= ny * un;
      uz -= nz * un;
      const double tw = 0.5 * g.dt *
                        (nx * (g.w1[0] + g.w2[0]) + ny * (g.w1[1] + g.w2[1]) +
                         nz * (g.w1[2] + g.w2[2]));
      const double cx = ny * uz - nz * uy, cy = nz * ux - nx * uz, cz = nx * uy - ny * ux;
      ux += tw * cx;
      uy += tw * cy;
      uz += tw * cz;
      const double v2 = ux * ux + uy * uy + uz * uz;
      if (v2 > 0.0)
      {
        const double sc = std::sqrt(u2 / v2);
        ux *= sc;
        uy *= sc;
        uz *= sc;
      }
    }
    const double vx = g.v_rel[0], vy = g.v_rel[1], vz = g.v_rel[2];
    const double vn = nx * vx + ny * vy + nz * vz;
    ux += (vx - nx * vn) * g.dt;
    uy += (vy - ny * vn) * g.dt;
    uz += (vz - nz * vn) * g.dt;
    const double ks = p.stiffness_ratio * kn;
    double fx = -ks * ux, fy = -ks * uy, fz = -ks * uz;
    const double ft_max = p.friction * fn;
    const double ft2    = fx * fx + fy * fy + fz * fz;
    if (ft2 > ft_max * ft_max)
    {
      const double sc = ft_max / std::sqrt(ft2);
      fx *= sc;
      fy *= sc;
      fz *= sc;
      const double back = ks > 0.0 ? -1.0 / ks : 0.0;
      ux                = fx * back;
      uy                = fy * back;
      uz                = fz * back;
    }
    s.spring[0] = ux;
    s.spring[1] = uy;
    s.spring[2] = uz;
    force[0] += fn * nx + fx;
    force[1] += fn * ny + fy;
    force[2] += fn * nz + fz;
  }

  /// Elastic energy 1/2 kn gap^2 + 1/2 ks |u|^2 [J].
  static double energy(const Params &p, const PairGeometry &g, const State &s)
  {
    if (g.gap >= 0.0)
      return 0.0;
    const double kn = stiffness(p, g.r1, g.r2);
    return 0.5 * kn * g.gap * g.gap +
           0.5 * p.stiffness_ratio * kn * s.spring.squaredNorm();
  }

  static bool active(const PairGeometry &g, const State &) { return g.gap < 0.0; }

  // State as numbers (micro/effects.h): the spring's three components.
  static constexpr std::size_t state_size = 3;
  static void save_state(const State &s, double *out)
  {
    out[0] = s.spring[0];
    out[1] = s.spring[1];
    out[2] = s.spring[2];
  }
  static void load_state(const Params &, const PairGeometry &, const double *in, State &s)
  {
    s.spring = Vec3(in[0], in[1], in[2]);
  }
  /// The spring is a vector: rotated with the cell (Cell::rotate).
  static void rotate_state(State &s, const Mat3 &R) { s.spring = R * s.spring; }
};

} // namespace micro
