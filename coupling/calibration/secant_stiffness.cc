#include "coupling/calibration/secant_stiffness.h"

#include <algorithm>
#include <stdexcept>

namespace coupling
{
using micro::Mat3;

SecantStiffness secant_stiffness(const std::vector<Mat3> &strain,
                                 const std::vector<Mat3> &stress,
                                 const CalibrationTest test)
{
  if (strain.size() < 2 || strain.size() != stress.size())
    throw std::invalid_argument("secant_stiffness: need at least 2 rows of strain and "
                                "stress, of the same count");
  auto rise = [&](const std::size_t k)
  { return (stress[k](1, 1) - stress[k](0, 0)) - (stress[0](1, 1) - stress[0](0, 0)); };
  double top = 0.0;
  for (std::size_t k = 0; k < stress.size(); ++k)
    top = std::max(top, rise(k));
  if (!(top > 0.0))
    throw std::invalid_argument("secant_stiffness: the deviator never rises");
  std::size_t k = 1;
  while (rise(k) < 0.5 * top)
    ++k; // terminates: rise reaches top
  const double w = (0.5 * top - rise(k - 1)) / (rise(k) - rise(k - 1));
  auto at        = [&](const std::vector<Mat3> &v, int i, int j)
  { return v[k - 1](i, j) + w * (v[k](i, j) - v[k - 1](i, j)); };
  const double dy = at(stress, 1, 1) - stress[0](1, 1);
  const double ey = at(strain, 1, 1);
  SecantStiffness e;
  if (test == CalibrationTest::triaxial)
  {
    e.youngs_modulus = dy / ey;
    e.poisson_ratio  = -at(strain, 0, 0) / ey;
  }
  else
  {
    e.poisson_ratio  = (at(stress, 2, 2) - stress[0](2, 2)) / dy;
    e.youngs_modulus = (1.0 - e.poisson_ratio * e.poisson_ratio) * dy / ey;
  }
  return e;
}

SecantStiffness mean_secant(const std::vector<SecantStiffness> &secants)
{
  SecantStiffness m;
  for (const SecantStiffness &e : secants)
  {
    m.youngs_modulus += e.youngs_modulus / secants.size();
    m.poisson_ratio += e.poisson_ratio / secants.size();
  }
  return m;
}
} // namespace coupling
