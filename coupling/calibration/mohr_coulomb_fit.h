// Mohr-Coulomb envelopes fitted to the limit states of DEM cell tests
// (triaxial compression in (p, q), plane strain by the in-plane Mohr circles
// (s, t)), and the stress measures they are read with. docs/physics.md §1.
#pragma once

#include "micro/tensor.h"

#include <utility>
#include <vector>

namespace coupling
{
/// A Mohr-Coulomb envelope fitted to limit states. Triaxial compression:
/// q = M (p + c cot phi) through (p_k, q_k), M = 6 sin phi / (3 - sin phi).
/// Plane strain (the in-plane Mohr circles): t = s sin phi + c cos phi through
/// (s_k, t_k), s = (s1 + s3)/2, t = (s1 - s3)/2.
struct MohrCoulombFit
{
  double friction_angle = 0; ///< phi [deg]
  double cohesion       = 0; ///< c [Pa]
  double slope          = 0; ///< M (triaxial) or sin phi (plane strain) [-]
  double intercept      = 0; ///< q (triaxial) or t (plane strain) at p = s = 0 [Pa]
  double rms_residual   = 0; ///< root mean square of q - fit or t - fit [Pa]
};

/// Least-squares line through (p, q) mapped to phi and c (docs/physics.md §1).
/// Throws std::invalid_argument for fewer than 2 points or equal pressures.
MohrCoulombFit fit_mohr_coulomb(const std::vector<double> &p,
                                const std::vector<double> &q);

/// Least-squares line t = s sin phi + c cos phi through the in-plane limit
/// states (s_k, t_k) (plane strain). Throws std::invalid_argument for fewer
/// than 2 points, equal s, or a slope outside [0, 1).
MohrCoulombFit fit_mohr_coulomb_plane(const std::vector<double> &s,
                                      const std::vector<double> &t);

/// Mobilised friction angle asin((s1 - s3)/(s1 + s3)) of a compression
/// positive stress [deg] (0 if s1 + s3 <= 0).
double mobilised_friction_angle(const micro::Mat3 &sigma);

/// In-plane (x, y) Mohr circle of a stress: centre s and radius t (compression
/// positive: t / s is the mobilised in-plane sin(phi)).
std::pair<double, double> inplane_circle(const micro::Mat3 &sigma);
} // namespace coupling
