// Local non-viscous damping (Cundall & Strack 1979; Yade NewtonIntegrator
// "damping"): each component of the resultant force and torque is reduced by
// alpha |f_k| in the direction opposing the (fluctuating) velocity / spin
// component. Removes no energy from a static packing and none from the affine
// field, only from fluctuations.
#pragma once

#include "micro/effects.h"

#include <stdexcept>
#include <string>

namespace micro
{
struct LocalDamping
{
  struct Params
  {
    double coefficient = 0.2; ///< alpha in [0, 1) [-]

    void validate() const
    {
      if (!(coefficient >= 0.0 && coefficient < 1.0))
        throw std::invalid_argument("Damping: coefficient must be in [0, 1) (got " +
                                    std::to_string(coefficient) + ")");
    }
  };

  // Mirror: simd::integrate (micro/simd_kernels.h) repeats this, bit for bit;
  // change both together (tests/unit/micro_dem_simd_kernels.cc checks both).
  static void
  apply(const Params &p, const Vec3 &v, const Vec3 &w, double, Vec3 &f, Vec3 &t)
  {
    for (int k = 0; k < 3; ++k)
    {
      f[k] -=
          p.coefficient * std::abs(f[k]) * (v[k] > 0.0 ? 1.0 : (v[k] < 0.0 ? -1.0 : 0.0));
      t[k] -=
          p.coefficient * std::abs(t[k]) * (w[k] > 0.0 ? 1.0 : (w[k] < 0.0 ? -1.0 : 0.0));
    }
  }
};

} // namespace micro
