// Mixed boundary control of a periodic cell: each of the 9 components of the
// velocity gradient L is either prescribed or driven by a stress servo.
#pragma once

#include "micro/tensor.h"

#include <array>
#include <stdexcept>
#include <string>

namespace micro
{
/// Which components of L are prescribed and which follow a stress target.
///
/// Component (i, j) stress controlled: L_ij is set every step by the servo
///   L_ij = -gain (sigma*_ij - sigma_ij) / (K_ij dt),  |L_ij| <= max_strain_rate,
/// with sigma compression positive and K_ij [Pa] the stiffness of the contact
/// network for that component, (1/V) sum kn n_i^2 l_j^2 (+ ks (1 - n_i^2) l_j^2
/// for i != j): "gain" is the fraction of the stress error corrected per step.
/// Otherwise L_ij = velocity_gradient(i, j). Isotropic compression: all three
/// normal components stress controlled; drained triaxial: xx and zz stress
/// controlled, yy prescribed; simple shear: L_xy prescribed, yy and zz stress
/// controlled, the rest prescribed at 0.
/// Which stress the servo reads: the total Love-Weber stress of all forces
/// (what a boundary carries; default) or the contact stress sigma_c, the
/// Love-Weber stress of the effects of the effective share (micro/effects.h,
/// stress_share: LinearContact in the dry, rolling and wet scenes): the
/// "effective" stress of a wet scene, equal to the total in a dry one.
enum class ServoStress
{
  total,
  contact
};

struct BoundaryControl
{
  std::array<std::array<bool, 3>, 3> stress_controlled{}; ///< per component (i, j)
  Mat3 velocity_gradient = Mat3::Zero(); ///< prescribed L_ij = dv_i/dx_j [1/s]
                                         ///< (negative diagonal = compression)
  Mat3 target_stress     = Mat3::Zero(); ///< sigma*_ij, compression positive [Pa]
  double max_strain_rate = 1.0;          ///< cap on |L_ij| of servoed components [1/s]
  double gain            = 0.05;         ///< servo gain per step, in (0, 1] [-]
  /// Steps between servo updates (stress measured and L re-set), >= 1; the
  /// rate is divided by it so the correction per update stays `gain`.
  unsigned servo_interval = 1;
  /// Stress the servo compares with target_stress.
  ServoStress servo_stress = ServoStress::total;

  bool any_stress_controlled() const
  {
    for (const auto &row : stress_controlled)
      for (bool b : row)
        if (b)
          return true;
    return false;
  }

  /// Throws std::invalid_argument naming the bad entry.
  void validate() const
  {
    if (!velocity_gradient.allFinite())
      throw std::invalid_argument("Control: velocity gradient is not finite");
    if (!target_stress.allFinite())
      throw std::invalid_argument("Control: target stress is not finite");
    if (!(max_strain_rate > 0.0))
      throw std::invalid_argument("Control: max strain rate must be > 0 [1/s] (got " +
                                  std::to_string(max_strain_rate) + ")");
    if (servo_interval < 1 || servo_interval > 1000)
      throw std::invalid_argument("Control: servo interval must be in [1, 1000] (got " +
                                  std::to_string(servo_interval) + ")");
    if (!(gain > 0.0 && gain <= 1.0))
      throw std::invalid_argument("Control: servo gain must be in (0, 1] (got " +
                                  std::to_string(gain) + ")");
  }

  /// Strain-rate control only: L prescribed, nothing servoed.
  static BoundaryControl strain_rate(const Mat3 &L)
  {
    BoundaryControl c;
    c.velocity_gradient = L;
    return c;
  }
  /// Isotropic stress p [Pa] held on the three normal components.
  static BoundaryControl isotropic(double p, double max_rate)
  {
    BoundaryControl c;
    for (int k = 0; k < 3; ++k)
    {
      c.stress_controlled[k][k] = true;
      c.target_stress(k, k)     = p;
    }
    c.max_strain_rate = max_rate;
    return c;
  }
};

} // namespace micro
