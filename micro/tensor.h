// 3x3 tensor helpers of the micro library (Eigen; the only tensor convention in
// micro/). Stresses handed to users are compression positive (docs/physics.md §1).
#pragma once

#include <Eigen/Dense>

namespace micro
{
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Stress invariants in the geomechanics convention (compression positive).
struct Invariants
{
  double p;    ///< mean stress tr(sigma)/3 [Pa]
  double q;    ///< deviatoric stress sqrt(3/2)|sigma - p I| [Pa]
  double lode; ///< Lode angle [rad] in [0, pi/3]: 0 triaxial compression,
               ///< pi/6 pure shear, pi/3 triaxial extension
};

/// p, q and Lode angle of a (symmetrised) stress tensor. The Lode angle obeys
/// cos(3 theta) = (3 sqrt(3)/2) J3 / J2^(3/2) with J2, J3 of the deviator, so
/// theta = 0 for triaxial compression (as in the study); it is the angle of
/// docs/physics.md §1 shifted by +30 degrees. For q == 0 the angle is 0.
Invariants invariants(const Mat3 &sigma);

/// Symmetric part (A + A^T)/2.
inline Mat3 sym(const Mat3 &a)
{
  return 0.5 * (a + a.transpose());
}

/// Deviator A - tr(A)/3 I.
inline Mat3 deviator(const Mat3 &a)
{
  return a - a.trace() / 3.0 * Mat3::Identity();
}

} // namespace micro
