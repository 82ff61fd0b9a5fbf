// Rolling resistance (micro/rolling.h): the couple-carrying pair contract of
// micro/effects.h end to end.
//
// - StopsAtTheAnalyticAngle: a periodic chain of 4 equal spheres along y,
//   each pressed by its two neighbours (overlap delta, so the normal force
//   fn = kn delta is constant and balanced), frictionless (no tangential
//   force), undamped, spinning about x at +w0, -w0, +w0, -w0. Every contact
//   rolls at 2 w0; once its moment reaches M = mu_r R fn it is constant, so
//   each sphere's spin falls linearly at 2 M / I (I = 2/5 m r^2) and the
//   relative rolling angle of a contact stops at
//     theta_stop = I w0^2 / (2 M) + M / (2 kr)
//   (energy balance per contact: 1/2 I w0^2 = M theta_stop - M^2 / (2 kr),
//   the elastic part of M = kr theta stored, not dissipated; kr = kn R^2).
//   After the stop the contact only springs back elastically: the angle
//   stays within 2 M / kr of theta_stop. Quantities: theta_max, tolerance
//   2e-3 relative (leapfrog: the spin at the force time lags half a step,
//   dt / t_stop ~ 2e-4); the spin at half the stopping time, w0 / 2 to 1e-2
//   w0; the smallest angle after the stop, within 2 M / kr (1 % margin).
//   In rolling-distance terms a sphere of radius r rolling on a plane with
//   these couples would stop after r theta_stop.
// - NoCoupleIsTheDryCell: with mu_r = 0 the rolling scene reproduces the dry
//   cell bit for bit (positions, stress) along a short triaxial: the couple
//   path adds zeros and changes nothing else (the dry cell runs the
//   vectorised kernel, the rolling one the scalar loop).
// - PeakFrictionAngleRisesWithRolling: short drained triaxial (200 spheres,
//   50 kPa, axial strain to 6 %) at mu_r = 0, 0.1, 0.3: the peak mobilised
//   friction angle sin(phi) = (s1 - s3) / (s1 + s3) rises with mu_r. The
//   reference is qualitative and published: rolling resistance raises the
//   peak strength of sphere packings (Iwashita & Oda 1998, Fig. 9; Estrada,
//   Taboada & Radjai 2008, PRE 78:021301, shear strength rising with the
//   rolling coefficient and saturating); the test asks a rise of at least 1
//   degree from each value to the next (observed values printed).
#include "micro/dry.h"
#include "micro/rolling.h"
#include "verification/micro_dem_helpers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace micro;

namespace
{
RollingResistance::Params rolling(double mu_r)
{
  RollingResistance::Params r;
  r.coefficient     = mu_r;
  r.stiffness_ratio = 1.0;
  return r;
}

// Peak mobilised friction angle [deg] of a drained triaxial (yy compressed,
// xx and zz held at p0) to axial strain eps_max; also returns the positions.
template <typename Cell>
double triaxial_peak(Cell &cell, double p0, double eps_max, std::uint64_t chunk)
{
  BoundaryControl c;
  c.stress_controlled[0][0] = c.stress_controlled[2][2] = true;
  c.target_stress(0, 0) = c.target_stress(2, 2) = p0;
  const double rate         = 2e-3 / (cell.mean_diameter() * std::sqrt(2650.0 / p0));
  c.velocity_gradient(1, 1) = -rate;
  c.max_strain_rate         = 10.0 * rate;
  cell.set_control(c);
  double best = 0.0;
  while (cell.measure().strain(1, 1) < eps_max)
  {
    cell.step(chunk);
    const Mat3 &s   = cell.measure().stress;
    const double s3 = 0.5 * (s(0, 0) + s(2, 2));
    best            = std::max(best, (s(1, 1) - s3) / (s(1, 1) + s3));
  }
  return std::asin(best) * 180.0 / M_PI;
}
} // namespace

TEST(Rolling, StopsAtTheAnalyticAngle)
{
  const double r = 0.5e-3, delta = 1e-6, d = 2.0 * r - delta, side = 4e-3;
  Packing pk;
  pk.h            = Mat3::Identity() * side;
  pk.h(1, 1)      = 4.0 * d;
  const double w0 = 1000.0; // [rad/s]
  for (int k = 0; k < 4; ++k)
  {
    pk.position.push_back(Vec3(0.5 * side, (k + 0.5) * d, 0.5 * side));
    pk.radius.push_back(r);
    pk.velocity.push_back(Vec3::Zero());
    pk.spin.push_back(Vec3((k % 2 == 0 ? 1.0 : -1.0) * w0, 0.0, 0.0));
  }
  LinearContact::Params contact = dem_test::contact();
  contact.friction              = 0.0;
  LocalDamping::Params damping;
  damping.coefficient         = 0.0;
  const double mu_r           = 1e-3;
  const CellParameters params = dem_test::cell_parameters();
  RollingCell cell(pk, {contact, rolling(mu_r)}, {damping}, params);
  cell.set_control(BoundaryControl::strain_rate(Mat3::Zero()));

  const double kn    = LinearContact::stiffness(contact, r, r);
  const double R     = 0.5 * r;
  const double fn    = kn * delta;
  const double M     = mu_r * R * fn;
  const double kr    = kn * R * R;
  const double mass  = params.density * 4.0 / 3.0 * M_PI * r * r * r;
  const double I     = 0.4 * mass * r * r;
  const double theta = I * w0 * w0 / (2.0 * M) + M / (2.0 * kr);
  const double t_stop =
      I * w0 / (2.0 * M) + M / (2.0 * kr) / w0; // elastic start ~ 1 step
  const double dt = cell.time_step();

  // relative rolling angle of the contact (sphere 0, sphere 1): sum of the
  // spins the pair loop reads, times dt
  auto spin_x = [&](std::uint32_t id)
  {
    for (std::size_t k = 0; k < cell.size(); ++k)
      if (cell.id(k) == id)
        return cell.spheres()[k].w[0];
    return 0.0;
  };
  double angle = 0.0, theta_max = 0.0, w_half = 0.0;
  const auto n_stop = static_cast<std::uint64_t>(t_stop / dt);
  for (std::uint64_t s = 0; s < 2 * n_stop; ++s)
  {
    angle += (spin_x(0) - spin_x(1)) * dt;
    cell.step(1);
    theta_max = std::max(theta_max, angle);
    if (s == n_stop / 2)
      w_half = spin_x(0);
  }
  double after_min = theta_max;
  for (std::uint64_t s = 0; s < n_stop / 2; ++s)
  {
    angle += (spin_x(0) - spin_x(1)) * dt;
    cell.step(1);
    after_min = std::min(after_min, angle);
  }
  std::printf(
      "theta_stop analytic %.6g rad, measured %.6g rad (%.2e rel.); spin at "
      "t_stop/2 %.4g rad/s (w0/2 = %.4g); %llu steps to stop; smallest angle after "
      "the stop %.6g (elastic bound %.6g)\n",
      theta,
      theta_max,
      theta_max / theta - 1.0,
      w_half,
      0.5 * w0,
      static_cast<unsigned long long>(n_stop),
      after_min,
      theta - 2.0 * M / kr);
  EXPECT_NEAR(theta_max, theta, 2e-3 * theta);
  EXPECT_NEAR(w_half, 0.5 * w0, 1e-2 * w0);
  EXPECT_GE(after_min, theta - 1.01 * 2.0 * M / kr);
  // the normal force held: four contacts, none lost
  EXPECT_EQ(cell.measure().contacts, 4u);
}

TEST(Rolling, NoCoupleIsTheDryCell)
{
  const Packing pk            = dem_test::small_packing(120);
  const CellParameters params = dem_test::cell_parameters();
  DryCell dry(pk, {dem_test::contact()}, {dem_test::damping()}, params);
  RollingCell roll(
      pk, {dem_test::contact(), rolling(0.0)}, {dem_test::damping()}, params);
  static_assert(DryCell::vectorised_pairs && !RollingCell::vectorised_pairs);
  triaxial_peak(dry, 50e3, 0.01, 50);
  triaxial_peak(roll, 50e3, 0.01, 50);
  ASSERT_EQ(dry.steps(), roll.steps());
  const Packing a = dry.packing(), b = roll.packing();
  for (std::size_t k = 0; k < a.size(); ++k)
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(a.position[k][c], b.position[k][c]) << "sphere " << k;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_EQ(dry.measure().stress(i, j), roll.measure().stress(i, j));
}

TEST(Rolling, PeakFrictionAngleRisesWithRolling)
{
  const Packing pk            = dem_test::small_packing(200);
  const CellParameters params = dem_test::cell_parameters();
  double previous             = 0.0;
  for (const double mu_r : {0.0, 0.1, 0.3})
  {
    RollingCell cell(
        pk, {dem_test::contact(), rolling(mu_r)}, {dem_test::damping()}, params);
    const double phi = triaxial_peak(cell, 50e3, 0.06, 100);
    std::printf("mu_r = %.2f: peak friction angle %.2f deg (%llu steps)\n",
                mu_r,
                phi,
                static_cast<unsigned long long>(cell.steps()));
    if (mu_r > 0.0)
    {
      EXPECT_GT(phi, previous + 1.0) << "mu_r = " << mu_r;
    }
    previous = phi;
  }
}
