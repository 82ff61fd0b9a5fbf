// Per-bridge stress tensors (micro/capillary/bridge_tensors.h):
// - closed forms of the cap and contact-line integrals against brute-force
//   quadrature (Gauss-Legendre in the polar angle, trapezoid in azimuth,
//   spectrally accurate) on random axes, 1e-12;
// - tr B = 2 pi gamma R^2 sin(delta) sin(theta), zero for theta = 0;
// - the per-bridge identity of docs/physics.md §3,
//   F L e(x)e = s V I + s sum R_i int_{S_i} nn + sum R_i int_Gamma n(x)gamma_vec
//               + gamma (A_lg I - int_{S_lg} nn),
//   with the exact solver (independent force: first integral), 1e-10 of F L;
// - the transverse balance s V_rev + gamma (A_lg - nn_T)
//   = pi gamma sum R_i^2 sin^2(delta_i) cos(delta_i + theta), 1e-10.
#include "micro/capillary/bridge_tensors.h"
#include "micro/capillary/young_laplace.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <vector>

using namespace micro::capillary;
using micro::Mat3;
using micro::Vec3;

namespace
{
constexpr double pi = 3.14159265358979323846;

// Gauss-Legendre nodes and weights on [-1, 1] by Newton on P_n.
void gauss_legendre(int n, std::vector<double> &x, std::vector<double> &w)
{
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i)
  {
    double z = std::cos(pi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it)
    {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k)
      {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0              = p1;
        p1              = p2;
      }
      dp              = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16)
        break;
    }
    x[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}

// Orthonormal pair perpendicular to e.
void basis(const Vec3 &e, Vec3 &u, Vec3 &v)
{
  u = (std::abs(e.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(e).normalized();
  v = e.cross(u);
}

Vec3 random_axis(std::mt19937 &rng)
{
  std::normal_distribution<double> g;
  return Vec3(g(rng), g(rng), g(rng)).normalized();
}

double max_abs(const Mat3 &m)
{
  return m.cwiseAbs().maxCoeff();
}
} // namespace

TEST(BridgeTensors, CapIntegralMatchesQuadrature)
{
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> gx, gw;
  gauss_legendre(40, gx, gw);
  const int nphi = 64;
  for (int t = 0; t < 10; ++t)
  {
    const Vec3 e = random_axis(rng);
    Vec3 a, b;
    basis(e, a, b);
    const double r = 1e-3 * (0.5 + u(rng)), delta = 1.5 * u(rng) + 0.01;
    Mat3 q = Mat3::Zero();
    for (int i = 0; i < 40; ++i)
    {
      const double beta = 0.5 * delta * (gx[i] + 1), wb = 0.5 * delta * gw[i];
      for (int j = 0; j < nphi; ++j)
      {
        const double phi = 2 * pi * j / nphi;
        const Vec3 n =
            std::cos(beta) * e + std::sin(beta) * (std::cos(phi) * a + std::sin(phi) * b);
        q += (wb * 2 * pi / nphi * r * r * std::sin(beta)) * (n * n.transpose());
      }
    }
    EXPECT_LT(max_abs(cap_nn(r, delta, e) - q), 1e-12 * max_abs(q));
  }
}

TEST(BridgeTensors, ContactLineMatchesQuadratureAndTrace)
{
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  const int nphi = 64;
  for (int t = 0; t < 10; ++t)
  {
    const Vec3 e = random_axis(rng);
    Vec3 a, b;
    basis(e, a, b);
    const double r = 1e-3 * (0.5 + u(rng)), delta = 1.2 * u(rng) + 0.01;
    const double theta = (t % 2 == 0) ? 0.0 : 1.4 * u(rng), gamma = 0.0728;
    Mat3 q = Mat3::Zero();
    for (int j = 0; j < nphi; ++j)
    {
      const double phi = 2 * pi * j / nphi;
      const Vec3 rho   = std::cos(phi) * a + std::sin(phi) * b;
      const Vec3 n     = std::cos(delta) * e + std::sin(delta) * rho;
      const Vec3 gv =
          gamma * (std::sin(delta + theta) * e - std::cos(delta + theta) * rho);
      q += (2 * pi / nphi * r * std::sin(delta)) * (gv * n.transpose());
    }
    const Mat3 c = contact_line_tensor(r, delta, theta, gamma, e);
    EXPECT_LT(max_abs(c - q), 1e-12 * max_abs(q));
    EXPECT_LT(max_abs(c - c.transpose()), 1e-15 * max_abs(c));
    const double tr = 2 * pi * gamma * r * std::sin(delta) * std::sin(theta);
    EXPECT_NEAR(c.trace(), tr, 1e-13 * max_abs(c));
    if (theta == 0.0)
    {
      EXPECT_LT(std::abs(c.trace()), 1e-14 * max_abs(c));
    }
  }
}

TEST(BridgeTensors, PerBridgeIdentityWithExactSolver)
{
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  for (int t = 0; t < 16; ++t)
  {
    BridgeSpec sp;
    sp.r1      = 1e-3 * (0.5 + u(rng));
    sp.r2      = sp.r1 * (1 + 3 * u(rng));
    sp.gamma   = 0.0728;
    sp.suction = std::pow(10.0, -1 + 4 * u(rng)) * sp.gamma / sp.r1;
    sp.theta   = (t % 3 == 0) ? 0.0 : 0.8 * u(rng);
    const YoungLaplaceBridge yl(sp);
    const auto p = yl.solve(u(rng) * yl.rupture_gap()).profile;
    const Vec3 e = random_axis(rng);
    const BridgeGeometry g{sp.r1,
                           sp.r2,
                           p.delta1,
                           p.delta2,
                           p.volume,
                           p.area_lg,
                           p.nn_axial,
                           p.nn_transverse};
    const auto bt  = bridge_tensors(g, sp.suction, sp.gamma, sp.theta, e);
    const double L = sp.r1 + sp.r2 + p.gap;
    const Mat3 lhs = p.force * L * (e * e.transpose());
    const Mat3 rhs = bt.suction_term + bt.contact_line + bt.interface;
    EXPECT_LT(max_abs(lhs - rhs), 1e-10 * p.force * L)
        << "case " << t << " s* " << sp.suction * sp.r1 / sp.gamma;
    // Without the interface term M the identity fails visibly at low suction
    // (docs/physics.md: up to ~40 % of F L); M fades at high suction.
    if (sp.suction * sp.r1 / sp.gamma < 10)
    {
      EXPECT_GT(max_abs(lhs - bt.suction_term - bt.contact_line), 1e-2 * p.force * L);
    }

    // Transverse balance (docs/physics.md §3).
    const double lhs_t =
        sp.suction * p.volume_rev + sp.gamma * (p.area_lg - p.nn_transverse);
    double rhs_t = 0;
    for (auto [r, d] : {std::pair{sp.r1, p.delta1}, std::pair{sp.r2, p.delta2}})
      rhs_t += pi * sp.gamma * r * r * std::sin(d) * std::sin(d) * std::cos(d + sp.theta);
    EXPECT_NEAR(lhs_t, rhs_t, 1e-10 * std::abs(rhs_t) + 1e-10 * p.force * L / sp.r1);
  }
}
