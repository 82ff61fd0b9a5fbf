// Replication of a periodic cell (micro::Cell::replicate): the system of
// cell h and N spheres is the system of h with column k doubled and 2N
// spheres (each sphere and its copy shifted by a_k, every pair twice with
// its state).
// - ReplicationIsExact{Dry,Wet}: a 60-sphere cell sheared by 0.05 (skewed
//   cell, tangential springs loaded, pairs through every kind of image; the
//   wet one with pendular bridges at 20 kPa) and its replicas along k = 0,
//   1, 2. Compared at the moment of replication (reference: the original
//   cell): the force and torque on every sphere and both its copies,
//   evaluated from the listed pairs: max |d f| <= 1e-10 max |f| (same for
//   the torques). Measured 0.8-1.1e-11 (forces), 1.7-3e-12 (torques): the
//   copy's position x + a_k is rounded (eps |x| ~ 1e-18 m), which on an
//   overlap f/kn ~ 2e-7 m is eps |x| kn / f ~ 1e-11; the tolerance has a
//   factor 10. The last measure: stress, coordination identical; contacts,
//   interactions, kinetic energy, bridge count, liquid volume and suction
//   tensor exactly doubled; porosity (1e-14) and the pair energy (doubled,
//   1e-12); widths (k doubled, the others equal, 1e-14). Then one measured
//   step of both: stress and effect stresses (1e-12 of |stress|),
//   coordination (equal), kinetic energy per sphere, liquid volume (doubled,
//   1e-12). The replicated state exports and imports.
// - EvolutionFollowsTheOriginal{Dry,Wet}: both cells driven by the same L
//   (simple shear xy 5e-6 per step plus a compression zz of a fifth of it,
//   16 x 250 steps, 7 neighbour builds), the relative stress difference
//   |d sigma| / |sigma| sampled every 250 steps; reference: the original.
//   They differ by round-off only, which the chaos of the packing grows. The
//   control is the original with one coordinate moved by one ulp: it
//   diverges in the same way (printed table). Measured (replica / one ulp):
//   dry 5.6e-13 / 3.5e-13 at 250 steps, 2.0e-10 / 8.2e-11 at 1000, about a
//   decade per 250 steps, 2.8e-5 / 3.2e-5 at 2000, saturating at 0.17 /
//   0.27 at 4000 (the stress itself falls from 88 to 16 kPa: the cell
//   collapses in shear); wet 3.5e-13 / 3.4e-13, 1.9e-10 / 1.5e-9 at 1000,
//   then a jump to 4e-6 at 1250 (a bridge that forms one step earlier in one
//   run), 0.0093 / 0.0057 at 4000. Asserted: up to 1000 steps (before such
//   discrete events) d < 1e-10 x 10^(steps/250), i.e. 1e-9 .. 1e-6,
//   between 1.8e3 and 5e3 times the measured value, and the contact counts
//   are exactly doubled; over the whole run the largest d of the replica is
//   below 5 x the largest of the one-ulp control (measured 0.6 x dry, 1.6 x
//   wet; with the shear rate 1e-6 per step 0.5 x and 0.7 x). A wrong image
//   or a lost pair state fails every one of these by orders of magnitude
//   (tried: d f / f ~ 10 at the replication).
// - ThinCellReplicates: a 60-sphere cell compressed along x at constant
//   volume until its x width is below 2 x the search cutoff: with
//   CellParameters::replicate_thin off the build throws the "too small for
//   the search range" error; on, it replicates along x (replications() 1,
//   120 spheres, the x width doubled) and goes on to the end of the
//   compression; with max_replication 1 it throws again (naming the cap).
#include "micro/capillary/wet.h"
#include "verification/micro_capillary_helpers.h"
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <string>
#include <vector>

using namespace micro;
using namespace micro::capillary;

namespace
{
PendularBridge::Params bridge(double suction)
{
  PendularBridge::Params p;
  p.suction = suction;
  p.model   = BridgeModel::table;
  p.table   = dem_test::bridge_table(0.0);
  p.validate();
  return p;
}

const Packing &packing60()
{
  static const Packing p = dem_test::small_packing(60);
  return p;
}

DryCell dry_cell(const CellParameters &cp = dem_test::cell_parameters())
{
  return DryCell(packing60(), {dem_test::contact()}, {dem_test::damping()}, cp);
}

WetCell wet_cell(const CellParameters &cp = dem_test::cell_parameters())
{
  return WetCell(
      packing60(), {dem_test::contact(), bridge(20e3)}, {dem_test::damping()}, cp);
}

/// Simple shear xy plus a small compression along z [1/s] at a strain of
/// `per_step` per step of `cell`.
template <typename C>
Mat3 shear_and_compression(const C &cell, double per_step)
{
  Mat3 L  = Mat3::Zero();
  L(0, 1) = per_step / cell.time_step();
  L(2, 2) = -0.2 * per_step / cell.time_step();
  return L;
}

/// Force and torque on every sphere from the listed pairs (caller's order).
template <typename C>
void wrenches(const C &cell, std::vector<Vec3> &f, std::vector<Vec3> &t)
{
  using Pair = typename C::Pair;
  f.assign(cell.size(), Vec3::Zero());
  t.assign(cell.size(), Vec3::Zero());
  for (const auto &e : cell.pairs())
  {
    const PairGeometry g = cell.geometry(e);
    auto state           = e.state;
    const Vec3 fp        = Pair::template evaluate<false, false>(
        cell.pair_params(), g, state, nullptr, nullptr);
    const std::uint32_t i = cell.id(e.i), j = cell.id(e.j);
    f[i] -= fp;
    f[j] += fp;
    t[i] -= g.a1 * g.normal.cross(fp);
    t[j] -= g.a2 * g.normal.cross(fp);
  }
}

double rel(double a, double b)
{
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

template <typename C>
void check_exact_replication(C original)
{
  using Pair = typename C::Pair;
  original.set_control(
      BoundaryControl::strain_rate(shear_and_compression(original, 1e-5)));
  original.step(5000); // shear 0.05: skewed cell, loaded springs
  original.set_control(BoundaryControl::strain_rate(Mat3::Zero()));
  original.step(10);
  ASSERT_GT(original.measure().contacts, 50u);
  std::vector<Vec3> f0, t0, f1, t1;
  wrenches(original, f0, t0);
  double f_max = 0, t_max = 0;
  for (std::size_t i = 0; i < f0.size(); ++i)
  {
    f_max = std::max(f_max, f0[i].norm());
    t_max = std::max(t_max, t0[i].norm());
  }
  ASSERT_GT(f_max, 0.0);
  const std::size_t n = original.size();
  for (int k = 0; k < 3; ++k)
  {
    SCOPED_TRACE("k = " + std::to_string(k));
    C copy = original;
    copy.replicate(k);
    ASSERT_EQ(copy.size(), 2 * n);
    EXPECT_EQ(copy.pairs().size(), 2 * original.pairs().size());
    EXPECT_EQ(copy.replications(), 1u);
    const Vec3 w0 = original.cell().widths(), w1 = copy.cell().widths();
    for (int c = 0; c < 3; ++c)
      EXPECT_LT(rel(w1[c], (c == k ? 2.0 : 1.0) * w0[c]), 1e-14);
    EXPECT_EQ(copy.time_step(), original.time_step());
    EXPECT_EQ(copy.cell().deformation_gradient(), original.cell().deformation_gradient());

    // forces and torques on each sphere and both its copies
    wrenches(copy, f1, t1);
    double df = 0, dt = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 2; ++c)
      {
        df = std::max(df, (f1[2 * i + c] - f0[i]).norm());
        dt = std::max(dt, (t1[2 * i + c] - t0[i]).norm());
      }
    EXPECT_LE(df, 1e-10 * f_max);
    EXPECT_LE(dt, 1e-10 * t_max);
    std::printf("k %d: max |d f| / max |f| %.3g, max |d t| / max |t| %.3g\n",
                k,
                df / f_max,
                dt / t_max);
    EXPECT_LT(rel(copy.pair_energy(), 2.0 * original.pair_energy()), 1e-12);

    // the last measure: intensive kept, extensive doubled
    const CellMeasure &m0 = original.measure(), &m1 = copy.measure();
    EXPECT_EQ(m1.stress, m0.stress);
    EXPECT_EQ(m1.coordination, m0.coordination);
    EXPECT_EQ(m1.contacts, 2 * m0.contacts);
    EXPECT_EQ(m1.interactions, 2 * m0.interactions);
    EXPECT_EQ(m1.kinetic_energy, 2.0 * m0.kinetic_energy);
    EXPECT_LT(rel(m1.porosity, m0.porosity), 1e-14);
    if constexpr (Pair::template contains<PendularBridge>())
    {
      const auto &a0 = original.template accumulator<PendularBridge>();
      const auto &a1 = copy.template accumulator<PendularBridge>();
      ASSERT_GT(a0.bridges, 20u);
      EXPECT_EQ(a1.bridges, 2 * a0.bridges);
      EXPECT_EQ(a1.liquid_volume, 2.0 * a0.liquid_volume);
      EXPECT_EQ(a1.suction_term, 2.0 * a0.suction_term);
    }

    // one measured step of both
    C a = original;
    a.measure_step();
    copy.measure_step();
    const double s = a.measure().stress.norm();
    EXPECT_LE((copy.measure().stress - a.measure().stress).norm(), 1e-12 * s);
    for (std::size_t e = 0; e < Pair::size; ++e)
    {
      const CellState sa = a.export_state(), sc = copy.export_state();
      EXPECT_LE((sc.effect_stress[e] - sa.effect_stress[e]).norm(), 1e-12 * s);
    }
    EXPECT_EQ(copy.measure().coordination, a.measure().coordination);
    EXPECT_LT(
        rel(copy.measure().kinetic_energy / (2 * n), a.measure().kinetic_energy / n),
        1e-12);
    if constexpr (Pair::template contains<PendularBridge>())
    {
      EXPECT_LT(rel(copy.template accumulator<PendularBridge>().liquid_volume,
                    2.0 * a.template accumulator<PendularBridge>().liquid_volume),
                1e-12);
    }

    // the replicated state exports and imports (ids 0..2N-1, pairs ordered)
    C back = original;
    back.import_state(copy.export_state());
    EXPECT_EQ(back.size(), 2 * n);
    EXPECT_EQ(back.replications(), 1u);
  }
}

template <typename C>
void check_evolution(C original, const char *name)
{
  original.step(10);
  C copy = original;
  copy.replicate(1);
  // the control: the original with one coordinate moved by one ulp
  C nudged          = original;
  CellState st      = nudged.export_state();
  st.position[0][0] = std::nextafter(st.position[0][0], 1.0);
  nudged.import_state(st);
  const Mat3 L = shear_and_compression(original, 5e-6);
  original.set_control(BoundaryControl::strain_rate(L));
  copy.set_control(BoundaryControl::strain_rate(L));
  nudged.set_control(BoundaryControl::strain_rate(L));
  std::printf("%s: steps  |sigma|  |d sigma|/|sigma| replica, one ulp  rebuilds\n", name);
  double d_max = 0, d_ulp_max = 0;
  for (int block = 1; block <= 16; ++block)
  {
    original.step(250);
    copy.step(250);
    nudged.step(250);
    const Mat3 &s0     = original.measure().stress;
    const double d     = (copy.measure().stress - s0).norm() / s0.norm();
    const double d_ulp = (nudged.measure().stress - s0).norm() / s0.norm();
    std::printf("  %5d  %.4g Pa  %.3g  %.3g  %llu\n",
                block * 250,
                s0.norm(),
                d,
                d_ulp,
                static_cast<unsigned long long>(original.rebuilds()));
    const int steps = block * 250;
    if (steps <= 1000)
    {
      // before the first discrete event (a contact or bridge that forms a
      // step earlier in one cell): round-off grown by a decade per 250 steps
      EXPECT_LT(d, 1e-10 * std::pow(10.0, steps / 250.0))
          << "after " << steps << " steps";
      EXPECT_EQ(copy.measure().contacts, 2 * original.measure().contacts);
    }
    d_max     = std::max(d_max, d);
    d_ulp_max = std::max(d_ulp_max, d_ulp);
  }
  // then the two are different realisations of the same chaotic system, as
  // the cell and its one-ulp neighbour are
  EXPECT_LT(d_max, 5.0 * d_ulp_max);
  EXPECT_GT(original.rebuilds(), 3u) << "the run must cross neighbour builds";
}
} // namespace

TEST(Replication, ReplicationIsExactDry)
{
  check_exact_replication(dry_cell());
}

TEST(Replication, ReplicationIsExactWet)
{
  check_exact_replication(wet_cell());
}

TEST(Replication, EvolutionFollowsTheOriginalDry)
{
  check_evolution(dry_cell(), "dry");
}

TEST(Replication, EvolutionFollowsTheOriginalWet)
{
  check_evolution(wet_cell(), "wet");
}

TEST(Replication, ThinCellReplicates)
{
  // compression along x at constant volume: the x width shrinks
  auto run = [](DryCell &c)
  {
    Mat3 L  = Mat3::Zero();
    L(0, 0) = -1e-5 / c.time_step();
    L(1, 1) = L(2, 2) = 0.5e-5 / c.time_step();
    c.set_control(BoundaryControl::strain_rate(L));
    c.step(40000); // ln(w/w0) = -0.4
  };
  const DryCell base = dry_cell();
  const Vec3 w0      = base.cell().widths();
  {
    DryCell c = base;
    try
    {
      run(c);
      ADD_FAILURE() << "no error: the compression does not reach the limit";
    }
    catch (const std::invalid_argument &e)
    {
      EXPECT_NE(std::string(e.what()).find("too small for the search range"),
                std::string::npos)
          << e.what();
    }
    EXPECT_EQ(c.replications(), 0u);
  }
  {
    CellParameters cp = dem_test::cell_parameters();
    cp.replicate_thin = true;
    DryCell c         = dry_cell(cp);
    run(c);
    EXPECT_EQ(c.replications(), 1u);
    EXPECT_EQ(c.size(), 2 * base.size());
    const Vec3 w = c.cell().widths();
    EXPECT_LT(rel(w[0], 2.0 * w0[0] * std::pow(1.0 - 1e-5, 40000)), 1e-9);
    EXPECT_TRUE(c.measure().stress.allFinite());
    EXPECT_GT(c.measure().contacts, 0u);
    std::printf("replicated cell: %zu spheres, widths %g %g %g m, p %g Pa\n",
                c.size(),
                w[0],
                w[1],
                w[2],
                c.measure().inv.p);
  }
  {
    CellParameters cp  = dem_test::cell_parameters();
    cp.replicate_thin  = true;
    cp.max_replication = 1.0;
    DryCell c          = dry_cell(cp);
    EXPECT_THROW(
        {
          try
          {
            run(c);
          }
          catch (const std::invalid_argument &e)
          {
            EXPECT_NE(std::string(e.what()).find("at most 1 x the 60"), std::string::npos)
                << e.what();
            throw;
          }
        },
        std::invalid_argument);
  }
}
