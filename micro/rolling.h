// Rolling resistance between spheres in contact: an elastic-perfectly
// plastic couple against the relative rolling of the pair, the "type C"
// model of Ai, Chen, Rotter & Ooi (2011, Powder Technology 206:269, §2.3)
// after Iwashita & Oda (1998, J. Eng. Mech. 124:285) without its viscous
// part. The usual DEM stand-in for the grain shape that spheres lack.
//
// With R = r1 r2 / (r1 + r2) and the contact's normal stiffness kn and
// normal force fn = kn * overlap (micro/contact.h, the Partner):
//   rolling stiffness   kr = beta kn R^2          [N m / rad]
//   limit moment        M_max = mu_r R fn         [N m]
//   increment           M <- M - kr (w2 - w1)_t dt, |M| <= M_max
// on sphere 2 (sphere 1 gets -M), (w2 - w1)_t the relative spin with its
// component along the normal (twist) removed. M lies in the contact plane
// and is carried with it like the tangential spring of the contact
// (projected, twisted with the mean spin about the normal, length kept), so
// a rigid rotation of the pair changes no couple. Apart (gap >= 0) M = 0.
//
// A rolling scene: PairModel<LinearContact, RollingResistance> (the
// RollingScene below). It carries couples, so it runs the scalar pair loop
// (micro/effects.h, "A couple").
#pragma once

#include "micro/cell.h"
#include "micro/contact.h"
#include "micro/damping.h"
#include "micro/effects.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace micro
{
struct RollingResistance
{
  using Partner = LinearContact; // kn and fn of the contact

  struct Params
  {
    double coefficient     = 0.0; ///< mu_r: M_max = mu_r R fn [-]
    double stiffness_ratio = 1.0; ///< beta: kr = beta kn R^2 [-]

    void validate() const
    {
      if (!(coefficient >= 0.0 && coefficient <= 1.0))
        throw std::invalid_argument(
            "Rolling resistance: coefficient mu_r must be in [0, 1] (got " +
            std::to_string(coefficient) + ")");
      // beta <= 1 keeps the rolling oscillation of a pair no faster than its
      // normal one (the time step is set by kn)
      if (!(stiffness_ratio > 0.0 && stiffness_ratio <= 1.0))
        throw std::invalid_argument(
            "Rolling resistance: stiffness ratio beta must be in (0, 1] (got " +
            std::to_string(stiffness_ratio) + ")");
    }
  };

  // The input entries (micro/effects.h): mu_r = 0 switches the effect off.
  static constexpr const char *name                              = "Rolling resistance";
  static constexpr std::array<ParameterEntry<Params>, 2> entries = {
      {{"Rolling resistance coefficient",
        &Params::coefficient,
        0.0,
        1.0,
        false,
        "-",
        "Rolling resistance mu_r: limit couple M_max = mu_r R fn of a contact "
        "(R = r1 r2 / (r1 + r2), fn its normal force; micro/rolling.h, Ai et "
        "al. 2011 type C); 0: no rolling resistance (the dry scene). Typical "
        "0.05-0.3 for sands."},
       {"Rolling stiffness ratio",
        &Params::stiffness_ratio,
        0.0,
        1.0,
        true,
        "-",
        "beta: rolling stiffness kr = beta kn R^2 of a contact [N m/rad] (<= 1 "
        "keeps the time step set by kn). Used when the coefficient is > 0."}}};

  /// Rolling moment on sphere 2, in the contact plane [N m] (zero apart).
  struct State
  {
    Vec3 moment = Vec3::Zero();
  };

  static double range(const Params &, double) { return 0.0; }

  static double effective_radius(double r1, double r2) { return r1 * r2 / (r1 + r2); }
  static double
  rolling_stiffness(const Params &p, const Partner::Params &c, double r1, double r2)
  {
    const double R = effective_radius(r1, r2);
    return p.stiffness_ratio * LinearContact::stiffness(c, r1, r2) * R * R;
  }

  static void apply(const Params &p,
                    const Partner::Params &c,
                    const PairGeometry &g,
                    State &s,
                    Vec3 &,
                    Vec3 &torque)
  {
    if (g.gap >= 0.0)
    {
      s.moment.setZero();
      return;
    }
    const Vec3 &n   = g.normal;
    const double kn = LinearContact::stiffness(c, g.r1, g.r2);
    const double fn = -kn * g.gap;
    const double R  = effective_radius(g.r1, g.r2);
    const double kr = p.stiffness_ratio * kn * R * R;
    Vec3 m          = s.moment;
    const double m2 = m.squaredNorm();
    if (m2 > 0.0)
    {
      // carry the moment with the contact plane: project, twist, keep length
      m -= n * n.dot(m);
      const double tw = 0.5 * g.dt * n.dot(g.w1 + g.w2);
      m += tw * n.cross(m);
      const double v2 = m.squaredNorm();
      if (v2 > 0.0)
        m *= std::sqrt(m2 / v2);
    }
    Vec3 roll = g.w2 - g.w1; // relative spin without its twist
    roll -= n * n.dot(roll);
    m -= kr * g.dt * roll;
    const double m_max = p.coefficient * R * fn;
    const double mm2   = m.squaredNorm();
    if (mm2 > m_max * m_max)
      m *= m_max / std::sqrt(mm2);
    s.moment = m;
    torque += m;
  }

  // No energy(): the rolling spring's |M|^2 / (2 kr) needs the partner's kn,
  // which energy() does not receive; Cell::pair_energy() leaves it out.

  // State as numbers (micro/effects.h): the moment's three components.
  static constexpr std::size_t state_size = 3;
  static void save_state(const State &s, double *out)
  {
    out[0] = s.moment[0];
    out[1] = s.moment[1];
    out[2] = s.moment[2];
  }
  static void load_state(const Params &, const PairGeometry &, const double *in, State &s)
  {
    s.moment = Vec3(in[0], in[1], in[2]);
    if (!s.moment.allFinite())
      throw std::invalid_argument("Rolling resistance: saved moment is not finite");
  }
  /// The moment is a vector: rotated with the cell (Cell::rotate).
  static void rotate_state(State &s, const Mat3 &R) { s.moment = R * s.moment; }
};

/// Contacts with rolling resistance and local damping.
using RollingPair  = PairModel<LinearContact, RollingResistance>;
using RollingScene = Scene<RollingPair, BodyModel<LocalDamping>>;
using RollingCell  = Cell<RollingScene>;

} // namespace micro
