// Lode-angle dependence of the Mohr-Coulomb criterion, to compare limit
// states reached at different Lode angles (triaxial compression, simple
// shear, extension) on one envelope (docs/physics.md §1). Pure functions.
//
// Convention (as micro/tensor.h): compression positive, p = tr(sigma)/3,
// q = sqrt(3/2)|dev sigma|, Lode angle theta in [0, pi/3] with
// cos(3 theta) = (3 sqrt(3)/2) J3 / J2^(3/2): theta = 0 triaxial compression
// (S1 > S2 = S3), pi/6 "pure shear" (S2 = (S1 + S3)/2), pi/3 triaxial
// extension (S1 = S2 > S3). Principal deviators:
//   S_k - p = (2/3) q cos(theta - 2 pi k / 3), k = 0, 1, 2 (ordered S1, S2, S3).
// Mohr-Coulomb, (S1 - S3) = (S1 + S3) sin(phi) + 2 c cos(phi), becomes
//   q = M(theta) (p + c cot(phi)),
//   M(theta) = 3 sin(phi) / (sqrt(3) sin(theta + pi/3) - sin(phi) cos(theta + pi/3)),
// with M(0) = 6 sin(phi)/(3 - sin(phi)) (compression) and
// M(pi/3) = 6 sin(phi)/(3 + sin(phi)) (extension).
#pragma once

#include <deal.II/base/symmetric_tensor.h>

namespace macro
{
/// p [Pa], q [Pa], Lode angle [rad] of a compression-positive stress.
struct LodeInvariants
{
  double p     = 0.0; ///< mean stress [Pa], compression positive
  double q     = 0.0; ///< deviatoric stress [Pa]
  double theta = 0.0; ///< Lode angle [rad] in [0, pi/3], 0 for q = 0
};

/// Invariants of a *compression-positive* stress [Pa] (pass -sigma for a
/// tension-positive macro stress). The angle is computed as
/// atan2(S2 - S3, sqrt(3) (S1 - p)) from Jacobi principal values, accurate
/// also near theta = 0 and pi/3.
LodeInvariants
lode_invariants(const dealii::SymmetricTensor<2, 3> &stress_compression_positive);

/// Mohr-Coulomb stress ratio M(theta) = q / (p + c cot phi) on the surface, for
/// the friction angle `friction_angle` [rad] in (0, pi/2).
double mohr_coulomb_M(double theta, double friction_angle);

/// Triaxial-compression equivalent of a deviatoric stress q [Pa] at Lode
/// angle theta [rad]: q_TC = q M(0) / M(theta); a limit state at any theta
/// maps onto the triaxial-compression line q = M(0) (p + c cot phi).
double triaxial_compression_equivalent(double q, double theta, double friction_angle);

/// Deviatoric stress at failure [Pa] for p [Pa] (compression positive),
/// theta [rad], friction angle [rad] and cohesion [Pa]: M(theta)(p + c cot phi).
double
mohr_coulomb_q_at_failure(double p, double theta, double friction_angle, double cohesion);

/// Friction angle [rad] of a triaxial-compression stress ratio M_TC > 0
/// (< 3): sin(phi) = 3 M / (6 + M).
double friction_angle_from_M_tc(double M_tc);
} // namespace macro
