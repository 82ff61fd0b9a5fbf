// bridge_bench: cost per bridge evaluation of the three bridge models
// (exact Young-Laplace, table, Willett closed form) and, with --accuracy,
// their errors against the exact solver over the range a packing visits.
//
//   build/bin/bridge_bench                      # Google Benchmark timings
//   build/bin/bridge_bench --accuracy [--theta DEG]   # CSV error study
//   build/bin/bridge_bench --cell N [--suction S] [--steps K]
//       # dry vs wet (table model) cell: N spheres (D50 1 mm, size ratio 2,
//       # packed at 50 kPa), simple shear at 1e-5 per step, K steps timed
//
// Figures are recorded in docs/capillary.md.
#include "micro/capillary/bridge_table.h"
#include "micro/capillary/wet.h"
#include "micro/capillary/willett.h"
#include "micro/capillary/young_laplace.h"
#include "micro/dry.h"
#include "micro/packing.h"

#include <benchmark/benchmark.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <random>
#include <string>
#include <unsat_fe2_version.h>
#include <vector>

using namespace micro::capillary;

namespace
{
constexpr double pi = 3.14159265358979323846;

BridgeSpec unit_pair(double ratio, double sstar, double theta)
{
  BridgeSpec b;
  b.r1      = 1;
  b.r2      = ratio;
  b.gamma   = 1;
  b.suction = sstar;
  b.theta   = theta;
  return b;
}

// Query points: ratio in [1, 2], s* log-uniform in [1, 1000], D/D_rupt in [0, 1).
struct Query
{
  double ratio, sstar, gap;
};
std::vector<Query> queries(const BridgeTable &t, int n)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Query> q(n);
  for (auto &x : q)
  {
    x.ratio = 1 + u(rng);
    x.sstar = std::pow(10.0, 3 * u(rng));
    x.gap   = u(rng) * t.rupture_gap(x.ratio, x.sstar);
  }
  return q;
}

const BridgeTable &default_table()
{
  static const BridgeTable t = BridgeTable::build(BridgeTableSpec{});
  return t;
}

void BM_ExactSolve(benchmark::State &state)
{
  // The solver object of a pair (rupture located) is built once; the cost is
  // that of one solve at a new gap.
  const YoungLaplaceBridge b(unit_pair(1.5, 50, 0));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  for (auto _ : state)
    benchmark::DoNotOptimize(b.solve(u(rng) * b.rupture_gap()).profile.force);
}
BENCHMARK(BM_ExactSolve)->Unit(benchmark::kMicrosecond);

void BM_ExactSetup(benchmark::State &state)
{
  for (auto _ : state)
  {
    const YoungLaplaceBridge b(unit_pair(1.5, 50, 0));
    benchmark::DoNotOptimize(b.rupture_gap());
  }
}
BENCHMARK(BM_ExactSetup)->Unit(benchmark::kMicrosecond);

void BM_TableForce(benchmark::State &state)
{
  const auto &t = default_table();
  const auto q  = queries(t, 4096);
  std::size_t i = 0;
  for (auto _ : state)
  {
    const auto &x = q[i++ & 4095];
    benchmark::DoNotOptimize(t.force(x.ratio, x.sstar, x.gap));
  }
}
BENCHMARK(BM_TableForce);

void BM_TablePreparedForce(benchmark::State &state)
{
  const auto &t = default_table();
  const auto q  = queries(t, 4096);
  std::vector<BridgeTable::PairCoefficients> c;
  for (const auto &x : q)
    c.push_back(t.coefficients(x.ratio, x.sstar));
  std::size_t i = 0;
  for (auto _ : state)
  {
    const std::size_t k = i++ & 4095;
    benchmark::DoNotOptimize(t.force(c[k], q[k].gap));
  }
}
BENCHMARK(BM_TablePreparedForce);

void BM_TablePairCurveForce(benchmark::State &state)
{
  // What the PendularBridge effect does per step: the pair's force curve is
  // collapsed once (ratio, s* fixed), a step interpolates in the gap only.
  const auto &t = default_table();
  const auto q  = queries(t, 4096);
  std::vector<std::vector<double>> curves(q.size());
  std::vector<double> dr(q.size());
  for (std::size_t k = 0; k < q.size(); ++k)
    dr[k] = t.pair_curve(q[k].ratio, q[k].sstar, curves[k]);
  std::size_t i = 0;
  for (auto _ : state)
  {
    const std::size_t k = i++ & 4095;
    benchmark::DoNotOptimize(t.force_on_curve(curves[k].data(), dr[k], q[k].gap));
  }
}
BENCHMARK(BM_TablePairCurveForce);

void BM_TableEvaluateAll(benchmark::State &state)
{
  const auto &t = default_table();
  const auto q  = queries(t, 4096);
  std::size_t i = 0;
  for (auto _ : state)
  {
    const auto &x = q[i++ & 4095];
    benchmark::DoNotOptimize(t.evaluate(x.ratio, x.sstar, x.gap).volume);
  }
}
BENCHMARK(BM_TableEvaluateAll);

void BM_WillettForce(benchmark::State &state)
{
  const auto &t = default_table();
  const auto q  = queries(t, 4096);
  std::vector<double> v;
  for (const auto &x : q)
    v.push_back(t.evaluate(x.ratio, x.sstar, 0.0).volume);
  std::size_t i = 0;
  for (auto _ : state)
  {
    const std::size_t k = i++ & 4095;
    benchmark::DoNotOptimize(Willett::force(1.0, q[k].ratio, 1.0, 0.0, v[k], q[k].gap));
  }
}
BENCHMARK(BM_WillettForce);

// ----------------------------------------------------------------------------
int accuracy(double theta_deg)
{
  const double th = theta_deg * pi / 180;
  BridgeTableSpec spec;
  spec.theta    = th;
  const auto t0 = std::chrono::steady_clock::now();
  const auto t  = BridgeTable::build(spec);
  const double build =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("# default table: ratio [1, %g] x %d, s* [%g, %g] %d/decade (%d), %d gap "
              "nodes, D_rupt grid x%d: built in %.2f s, %zu doubles\n",
              spec.ratio_max,
              spec.n_ratio,
              spec.sstar_min,
              spec.sstar_max,
              spec.sstar_per_decade,
              spec.n_sstar(),
              spec.n_gap,
              spec.rupture_refine,
              build,
              t.force_data().size() + t.field_data().size() + t.rupture_data().size());

  // Table: random points over its whole range.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  double worst_table = 0, worst_rupt = 0, worst_vol = 0, sum = 0;
  int n = 0;
  for (int i = 0; i < 400; ++i)
  {
    const double ratio = std::exp(u(rng) * std::log(spec.ratio_max));
    const double sstar =
        spec.sstar_min * std::pow(spec.sstar_max / spec.sstar_min, u(rng));
    const YoungLaplaceBridge yl(unit_pair(ratio, sstar, th));
    worst_rupt = std::max(worst_rupt,
                          std::abs(t.rupture_gap(ratio, sstar) / yl.rupture_gap() - 1));
    for (int k = 0; k < 5; ++k)
    {
      const double gap = std::min(u(rng), 1 - 1e-6) * yl.rupture_gap();
      const auto p     = yl.solve(gap).profile;
      const auto v     = t.evaluate(ratio, sstar, gap);
      const double e   = std::abs(v.force * 2 * pi / p.force - 1);
      worst_table      = std::max(worst_table, e);
      worst_vol        = std::max(worst_vol, std::abs(v.volume / p.volume - 1));
      sum += e;
      ++n;
    }
  }
  std::printf("# table vs exact, 2000 random points (ratio, s*, D/D_rupt <= 1 - 1e-6): "
              "force max %.2e mean %.2e, volume max %.2e, D_rupt max %.2e\n",
              worst_table,
              sum / n,
              worst_vol,
              worst_rupt);

  // Willett at the volume of the exact bridge at contact (held constant), and
  // at the exact volume of each gap (formula error alone).
  std::printf("ratio,sstar,gap_over_rupture,force_exact_star,willett_const_volume_err,"
              "willett_same_volume_err,rupture_err_const_volume\n");
  for (double ratio : {1.0, 2.0})
    for (double sstar : {1.0, 10.0, 100.0, 1000.0})
    {
      const YoungLaplaceBridge yl(unit_pair(ratio, sstar, th));
      const auto c0        = yl.solve(0.0).profile;
      const double v0      = c0.volume;
      const double dr_will = Willett::rupture_gap(1, ratio, th, v0);
      for (double x : {0.0, 0.25, 0.5, 0.75, 0.9, 0.99})
      {
        const double gap = x * yl.rupture_gap();
        const auto p     = yl.solve(gap).profile;
        const double fc  = Willett::force(1, ratio, 1, th, v0, gap);
        const double fv  = Willett::force(1, ratio, 1, th, p.volume, gap);
        std::printf("%g,%g,%g,%.6f,%+.4f,%+.4f,%+.4f\n",
                    ratio,
                    sstar,
                    x,
                    p.force / (2 * pi),
                    fc / p.force - 1,
                    fv / p.force - 1,
                    dr_will / yl.rupture_gap() - 1);
      }
    }
  return 0;
}
template <typename CellT>
double particle_steps_per_second(CellT &cell, std::size_t steps)
{
  micro::BoundaryControl c;
  c.velocity_gradient(0, 1) = 1e-5 / cell.time_step();
  cell.set_control(c);
  cell.step(100); // warm-up: bridges form, lists settle
  const auto t0 = std::chrono::steady_clock::now();
  cell.step(steps);
  const double t =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return double(cell.size()) * double(steps) / t;
}

int cell_cost(std::size_t n, double suction, std::size_t steps)
{
  using namespace micro;
  PackingParameters pp;
  pp.n_spheres              = n;
  pp.d50                    = 1e-3;
  pp.size_ratio             = 2.0;
  pp.pressure               = 50e3;
  pp.initial_solid_fraction = 0.2;
  pp.pressure_tolerance     = 0.02;
  pp.unbalanced_tolerance   = 0.02;
  LinearContact::Params contact;
  LocalDamping::Params damping;
  damping.coefficient = 0.2;
  CellParameters cp;
  const Packing pk = generate_packing(pp, contact, damping, cp);

  BridgeTableSpec ts;
  const auto t0 = std::chrono::steady_clock::now();
  auto table    = std::make_shared<const BridgeTable>(BridgeTable::build(ts));
  const double tb =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  PendularBridge::Params bp;
  bp.suction = suction;
  bp.model   = capillary::BridgeModel::table;
  bp.table   = table;

  // Interleaved repeats, best of each (the machine may be shared).
  double pd = 0, pw = 0;
  WetCell wet(pk, {contact, bp}, {damping}, cp);
  for (int r = 0; r < 3; ++r)
  {
    DryCell dry(pk, {contact}, {damping}, cp);
    WetCell w(pk, {contact, bp}, {damping}, cp);
    pd  = std::max(pd, particle_steps_per_second(dry, steps));
    pw  = std::max(pw, particle_steps_per_second(w, steps));
    wet = w;
  }
  wet.measure_step();
  const auto &a = wet.accumulator<PendularBridge>();
  std::printf("# %zu spheres, suction %g Pa, %zu steps; table built in %.2f s\n",
              n,
              suction,
              steps,
              tb);
  std::printf("dry_particle_steps_per_second=%.4g\n", pd);
  std::printf("wet_particle_steps_per_second=%.4g\n", pw);
  std::printf("wet_over_dry_time=%.3f\n", pd / pw);
  std::printf("bridges=%zu contact_bridges=%zu distant_bridges=%zu pairs=%zu\n",
              a.bridges,
              a.contact_bridges,
              a.distant_bridges,
              wet.pairs().size());
  return 0;
}
} // namespace

int main(int argc, char **argv)
{
  if (unsat_fe2::print_version_if_asked("bridge_bench", argc, argv))
    return 0;
  double theta = 0, suction = 100e3;
  bool acc           = false;
  std::size_t cell_n = 0, steps = 2000;
  for (int i = 1; i < argc; ++i)
  {
    if (std::strcmp(argv[i], "--accuracy") == 0)
      acc = true;
    else if (std::strcmp(argv[i], "--theta") == 0 && i + 1 < argc)
      theta = std::stod(argv[++i]);
    else if (std::strcmp(argv[i], "--cell") == 0 && i + 1 < argc)
      cell_n = std::stoul(argv[++i]);
    else if (std::strcmp(argv[i], "--suction") == 0 && i + 1 < argc)
      suction = std::stod(argv[++i]);
    else if (std::strcmp(argv[i], "--steps") == 0 && i + 1 < argc)
      steps = std::stoul(argv[++i]);
  }
  if (cell_n > 0)
    return cell_cost(cell_n, suction, steps);
  if (acc)
    return accuracy(theta);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
