// The secant elastic constants (E_50, nu_50) of strain-controlled cell tests.
#pragma once

#include "coupling/calibration/loading_path.h"
#include "micro/tensor.h"

#include <vector>

namespace coupling
{
/// Secant elastic constants of one calibration test at half its peak.
struct SecantStiffness
{
  double youngs_modulus = 0; ///< E_50 [Pa]
  double poisson_ratio  = 0; ///< nu_50 [-]
};

/// E_50 and nu_50 of one strain-controlled test along y, from its rows of
/// strain (since the start of shearing) and stress, both compression
/// positive, the first row at the start: read where the deviator
/// sigma_yy - sigma_xx first reaches half its largest rise over the path
/// (linear between the two rows around it), as isotropic linear elasticity
/// would give them. Triaxial (sigma_xx = sigma_zz held): E = d sigma_yy /
/// eps_yy, nu = -eps_xx / eps_yy. Plane strain (sigma_xx held, eps_zz = 0):
/// nu = d sigma_zz / d sigma_yy, E = (1 - nu^2) d sigma_yy / eps_yy. Throws
/// std::invalid_argument when the rows are fewer than 2, of different counts,
/// or the deviator never rises.
SecantStiffness secant_stiffness(const std::vector<micro::Mat3> &strain,
                                 const std::vector<micro::Mat3> &stress,
                                 CalibrationTest test);

/// Mean E and nu of `secants` (one per test); zeros for none.
SecantStiffness mean_secant(const std::vector<SecantStiffness> &secants);
} // namespace coupling
