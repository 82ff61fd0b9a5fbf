#include "coupling/calibration/history.h"

#include "coupling/calibration/mohr_coulomb_fit.h"

#include <algorithm>

namespace coupling
{
using micro::Mat3;

Row measured_row(const micro::CellMeasure &m,
                 const std::uint64_t n0,
                 const double t0,
                 const Mat3 &e0)
{
  Row row;
  row.step         = m.step - n0;
  row.time         = m.time - t0;
  row.strain       = m.strain - e0;
  row.stress       = m.stress;
  row.p            = m.inv.p;
  row.q            = m.inv.q;
  row.lode         = m.inv.lode;
  row.porosity     = m.porosity;
  row.coordination = m.coordination;
  row.unbalanced   = m.unbalanced;
  row.kinetic      = m.kinetic_energy;
  row.inertial     = m.inertial_number;
  row.phi          = mobilised_friction_angle(m.stress);
  return row;
}

PathSummary summarise(const std::vector<Row> &rows)
{
  PathSummary s;
  s.peak       = rows.front();
  s.peak_plane = rows.front();
  for (const Row &r : rows)
  {
    if (r.q > s.peak.q)
      s.peak = r;
    if (inplane_circle(r.stress).second > inplane_circle(s.peak_plane.stress).second)
      s.peak_plane = r;
    s.peak_phi = std::max(s.peak_phi, r.phi);
  }
  const std::size_t first = rows.size() - std::max<std::size_t>(1, rows.size() / 10);
  Row m{};
  m.stress.setZero();
  m.strain.setZero();
  const double n = rows.size() - first;
  for (std::size_t k = first; k < rows.size(); ++k)
  {
    m.stress += rows[k].stress / n;
    m.p += rows[k].p / n;
    m.q += rows[k].q / n;
    m.phi += rows[k].phi / n;
    m.porosity += rows[k].porosity / n;
    m.coordination += rows[k].coordination / n;
  }
  s.residual = m;
  return s;
}
} // namespace coupling
