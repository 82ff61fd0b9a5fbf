// Three Lode-angle shapes of a cohesionless failure criterion side by side:
// Mohr-Coulomb, Matsuoka-Nakai and Lade-Duncan, as pure functions of plain
// doubles (no deal.II, so that the DEM side can use them; macro/lode.h has the
// deal.II tensor form of Mohr-Coulomb). Each criterion is calibrated on
// triaxial compression: through a stress state it defines the *mobilised
// friction angle* phi, the friction angle of triaxial compression of the
// criterion's surface that passes through the state. The three agree at
// theta = 0 and differ elsewhere.
//
// Convention (as micro/tensor.h and macro/lode.h): compression positive,
// p = tr(sigma)/3, q = sqrt(3/2)|dev sigma|, Lode angle theta in [0, pi/3]
// (0 triaxial compression, pi/3 triaxial extension); principal stresses
//   S_k = p + (2/3) q cos(theta - 2 pi k / 3), k = 0, 1, 2 (S1 >= S2 >= S3).
// Invariants I1 = S1 + S2 + S3, I2 = S1 S2 + S2 S3 + S3 S1, I3 = S1 S2 S3.
//   Mohr-Coulomb:   sin phi = (S1 - S3) / (S1 + S3)
//   Matsuoka-Nakai: I1 I2 / I3 = (9 - sin^2 phi) / (1 - sin^2 phi)
//                   (Matsuoka & Nakai 1974; it passes through the Mohr-Coulomb
//                   corners in compression *and* extension)
//   Lade-Duncan:    I1^3 / I3 = (3 - sin phi)^3 / ((1 - sin phi)^2 (1 + sin phi))
//                   (Lade & Duncan 1975; triaxial compression S2 = S3 gives the
//                   right side with S1/S3 = (1 + sin phi)/(1 - sin phi))
// The triaxial-compression stress ratio of an angle is M_TC = 6 sin phi /
// (3 - sin phi): q_TC = M_TC(phi) p maps a state onto the compression line
// q = M_TC p of its criterion (the Lode correction of a limit state).
#pragma once

#include <array>

namespace macro
{
enum class LodeCriterion
{
  mohr_coulomb,
  matsuoka_nakai,
  lade_duncan
};

/// The three criteria, in the order above.
constexpr std::array<LodeCriterion, 3> lode_criteria = {LodeCriterion::mohr_coulomb,
                                                        LodeCriterion::matsuoka_nakai,
                                                        LodeCriterion::lade_duncan};

/// "mohr_coulomb", "matsuoka_nakai", "lade_duncan" (the summary.json keys).
const char *lode_criterion_name(LodeCriterion c);

/// Principal stresses S1 >= S2 >= S3 [Pa] of (p [Pa], q [Pa] >= 0, theta [rad]
/// in [0, pi/3]).
std::array<double, 3> principal_stresses(double p, double q, double theta);

/// Mobilised friction angle [rad] of criterion `c` through the
/// compression-positive state (p, q, theta): the triaxial-compression angle of
/// the cohesionless surface of `c` that contains the state; NaN if a
/// principal stress is not positive (the criteria need S3 > 0; Mohr-Coulomb
/// only S1 + S3 > 0). 0 for q = 0.
double mobilised_friction_angle(LodeCriterion c, double p, double q, double theta);

/// Triaxial-compression stress ratio M_TC = 6 sin phi / (3 - sin phi) of a
/// friction angle phi [rad].
double triaxial_compression_ratio(double friction_angle);

/// Stress ratio q/p on the surface of criterion `c` with triaxial-compression
/// friction angle `friction_angle` [rad] in (0, pi/2), at Lode angle theta
/// [rad] in [0, pi/3] (Mohr-Coulomb: the M(theta) of macro/lode.h). Solved by
/// bisection in q/p for Matsuoka-Nakai and Lade-Duncan (relative 1e-14).
double criterion_stress_ratio(LodeCriterion c, double theta, double friction_angle);
} // namespace macro
