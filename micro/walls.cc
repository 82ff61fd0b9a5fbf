#include "micro/walls.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace micro
{
template class Cell<DryWallScene>;

double core_porosity(
    const Packing &p, const Vec3 &lo, const Vec3 &hi, double inset, double spacing)
{
  if (!(spacing > 0))
    throw std::invalid_argument("core_porosity: sample spacing must be > 0");
  const Vec3 a = lo + Vec3::Constant(inset), b = hi - Vec3::Constant(inset);
  if (!((b - a).minCoeff() > 0))
    throw std::invalid_argument("core_porosity: the inset leaves no core");
  std::array<long, 3> n{};
  Vec3 h;
  for (int k = 0; k < 3; ++k)
  {
    n[k] = std::max(1L, static_cast<long>(std::ceil((b[k] - a[k]) / spacing)));
    h[k] = (b[k] - a[k]) / static_cast<double>(n[k]);
  }
  // Mark the sample points inside each sphere (a union: overlaps count once).
  std::vector<char> solid(static_cast<std::size_t>(n[0] * n[1] * n[2]), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    const Vec3 &x  = p.position[i];
    const double r = p.radius[i];
    std::array<long, 3> first{}, last{};
    for (int k = 0; k < 3; ++k)
    {
      // sample j sits at a + (j + 1/2) h; keep those within [x - r, x + r]
      first[k] =
          std::max(0L, static_cast<long>(std::ceil((x[k] - r - a[k]) / h[k] - 0.5)));
      last[k] = std::min(n[k] - 1,
                         static_cast<long>(std::floor((x[k] + r - a[k]) / h[k] - 0.5)));
    }
    for (long i0 = first[0]; i0 <= last[0]; ++i0)
      for (long i1 = first[1]; i1 <= last[1]; ++i1)
        for (long i2 = first[2]; i2 <= last[2]; ++i2)
        {
          const Vec3 s =
              a + Vec3((i0 + 0.5) * h[0], (i1 + 0.5) * h[1], (i2 + 0.5) * h[2]);
          if ((s - x).squaredNorm() <= r * r)
            solid[static_cast<std::size_t>((i0 * n[1] + i1) * n[2] + i2)] = 1;
        }
  }
  const auto n_solid = std::count(solid.begin(), solid.end(), 1);
  return 1.0 - static_cast<double>(n_solid) / static_cast<double>(solid.size());
}
} // namespace micro
