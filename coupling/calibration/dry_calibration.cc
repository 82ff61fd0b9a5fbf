#include "coupling/calibration/dry_calibration.h"

#include "coupling/calibration/cell_tests.h"
#include "coupling/point/scenes.h"

namespace coupling
{
using micro::Mat3;

/// The fit of `test` through one state of each of its paths: the peak (the
/// largest q, triaxial; the largest in-plane radius t, plane strain) or, with
/// `residual`, the mean of the path's last rows.
MohrCoulombFit fit_states(const std::vector<PathSummary> &paths,
                          const CalibrationTest test,
                          const bool residual)
{
  std::vector<double> a, b;
  for (const PathSummary &sm : paths)
    if (test == CalibrationTest::triaxial)
    {
      const Row &r = residual ? sm.residual : sm.peak;
      a.push_back(r.p);
      b.push_back(r.q);
    }
    else
    {
      const auto [sp, tp] =
          inplane_circle(residual ? sm.residual.stress : sm.peak_plane.stress);
      a.push_back(sp);
      b.push_back(tp);
    }
  return test == CalibrationTest::triaxial ? fit_mohr_coulomb(a, b)
                                           : fit_mohr_coulomb_plane(a, b);
}

/// secant_stiffness of a path's rows.
SecantStiffness secant_of(const std::vector<Row> &rows, const CalibrationTest test)
{
  std::vector<Mat3> strain, stress;
  for (const Row &r : rows)
  {
    strain.push_back(r.strain);
    stress.push_back(r.stress);
  }
  return secant_stiffness(strain, stress, test);
}

template <typename S>
DryCalibration calibrate_dry(const micro::Cell<S> &base,
                             const std::vector<double> &pressures,
                             const double inertial,
                             const double target_strain,
                             const CalibrationTest test)
{
  CellTestSettings s;
  s.gain      = 0.05;
  s.tol       = 0.01;
  s.max_steps = 100000000;
  s.inertial  = inertial;
  s.target    = target_strain;
  s.rows      = 200;
  std::vector<PathSummary> peaks;
  std::vector<SecantStiffness> stiffness;
  for (const double pc : pressures)
  {
    micro::Cell<S> cell = base;
    consolidate(cell, pc, s, nullptr);
    const std::vector<Row> rows =
        run_path(cell, calibration_path(test), pc, s, nullptr).rows;
    peaks.push_back(summarise(rows));
    stiffness.push_back(secant_of(rows, test));
  }
  return {fit_states(peaks, test), fit_states(peaks, test, true), stiffness};
}
#define COUPLING_INSTANTIATE_CALIBRATION(S)                                              \
  template DryCalibration calibrate_dry(const micro::Cell<S> &,                          \
                                        const std::vector<double> &,                     \
                                        double,                                          \
                                        double,                                          \
                                        CalibrationTest);
COUPLING_CONTACT_SCENES(COUPLING_INSTANTIATE_CALIBRATION)
#undef COUPLING_INSTANTIATE_CALIBRATION
} // namespace coupling
