// dem_bench: speed of the DEM cell on a standard scene (issues 3 and 4).
//
//   dem_bench [--particles N] [--steps S] [--skin F] [--repeat K] [--seed S]
//             [--cache FILE]   (raw binary packing: loaded if present, else saved)
//             [--null-effect]  (scene with an extra no-op effect: composition cost)
//             [--suction S [--model table|approx|exact]]  (the scene wet)
//             [--servo]        (the normal stresses servo-controlled: every
//                              step measured at the stress level)
//             [--scalar]       (the scalar loops even where a kernel runs)
//             [--simd L[,L...]] (scalar or avx2 kernels; a list such as
//                              scalar,avx2 alternates them run by run for A/B
//                              timing in one process and prints medians per path)
//
// Scene (comparable with other DEM codes): radii uniform in [15, 45] um,
// density 2500 kg/m^3, kn = 100 N/m, ks = 2/7 kn, friction 0.5, local damping
// 0.2, packed by isotropic compression to solid fraction 0.64 (friction lowered
// during compression, then restored), time step 1e-7 s, then constant-volume
// simple shear at 1e-5 strain per step (L_xy = 100 1/s). Single-threaded.
// Only the stepping is timed. The Verlet skin is F x mean radius (default
// 0.15, i.e. 4.5 um; 0.1-0.3 measured within 5 %). Prints the median over K repeats,
// memory per particle, and as its last line particle_steps_per_second=<value>.
//
// --suction S [Pa]: the same scene wet (micro::WetCell): pendular bridges at
// suction S, water (surface tension 0.0728 N/m), contact angle 0, formed on
// every touching pair of the (dry-generated) packing at the first step, alive
// to their rupture gap; model table (default: built once before the timing
// over radius ratio <= 3.05 and s* = s R/gamma in [s_min R_min, s_max R_max]
// from the radii, default resolution), approx (Willett, volume from the
// table) or exact (Young-Laplace per radius pair: slow, use few steps).
// Only the last step of a run is measured (stresses, bridge tensors).
//
// --servo: the shear at constant mean stress instead of constant volume: the
// three normal components are stress controlled (held at the packing's mean
// stress after the first step, servo every step, cap 100 1/s), so every
// step is a servo step (Cell::step_impl<true, false>: stresses per effect,
// servo stiffness, counts), as in an rve triaxial or an FE² cell.
#include "micro/capillary/wet.h"
#include "micro/packing.h"
#include "micro/simd_kernels.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>
#include <type_traits>
#include <unsat_fe2_version.h>
#include <vector>

namespace
{
bool load_cache(const std::string &f, micro::Packing &p)
{
  std::ifstream in(f, std::ios::binary);
  if (!in)
    return false;
  std::uint64_t n = 0;
  in.read(reinterpret_cast<char *>(&n), sizeof n);
  p.radius.resize(n);
  p.position.resize(n);
  in.read(reinterpret_cast<char *>(p.h.data()), 9 * sizeof(double));
  in.read(reinterpret_cast<char *>(p.radius.data()), n * sizeof(double));
  for (auto &x : p.position)
    in.read(reinterpret_cast<char *>(x.data()), 3 * sizeof(double));
  return static_cast<bool>(in);
}
void save_cache(const std::string &f, const micro::Packing &p)
{
  std::ofstream out(f, std::ios::binary);
  const std::uint64_t n = p.size();
  out.write(reinterpret_cast<const char *>(&n), sizeof n);
  out.write(reinterpret_cast<const char *>(p.h.data()), 9 * sizeof(double));
  out.write(reinterpret_cast<const char *>(p.radius.data()), n * sizeof(double));
  for (const auto &x : p.position)
    out.write(reinterpret_cast<const char *>(x.data()), 3 * sizeof(double));
}
/// A pair effect that does nothing: the compile-time composition with it
/// must cost no memory (empty State) and no time.
struct NullEffect
{
  struct Params
  {
    void validate() const {}
  };
  struct State
  {
  };
  static double range(const Params &, double) { return 0.0; }
  static void apply(const Params &, const micro::PairGeometry &, State &, micro::Vec3 &)
  {
  }
};
using NullCell =
    micro::Cell<micro::Scene<micro::PairModel<micro::LinearContact, NullEffect>,
                             micro::BodyModel<micro::LocalDamping>>>;
template <typename T>
struct Tag
{
  using type = T;
};
template <typename CellT>
CellT make_cell(const micro::Packing &p,
                const micro::LinearContact::Params &c,
                const micro::LocalDamping::Params &d,
                const micro::CellParameters &cp,
                const micro::PendularBridge::Params &bridges)
{
  if constexpr (std::is_same_v<CellT, micro::DryCell>)
    return CellT(p, {c}, {d}, cp);
  else if constexpr (std::is_same_v<CellT, micro::WetCell>)
    return CellT(p, {c, bridges}, {d}, cp);
  else
    return CellT(p, {c, NullEffect::Params{}}, {d}, cp);
}
} // namespace

int main(int argc, char **argv)
{
  if (unsat_fe2::print_version_if_asked("dem_bench", argc, argv))
    return 0;
  std::size_t n = 10000, steps = 2000, repeat = 5;
  double skin_factor = 0.15;
  std::uint64_t seed = 1;
  std::string cache;
  bool null_effect  = false;
  bool servo        = false;
  double suction    = -1.0; // < 0: dry
  std::string model = "table";
  std::vector<bool> levels; // kernels on/off per run (alternating); empty: default
  for (int k = 1; k < argc; ++k)
  {
    const std::string a = argv[k];
    auto next           = [&]() -> const char *
    {
      if (k + 1 >= argc)
      {
        std::fprintf(stderr, "dem_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++k];
    };
    if (a == "--particles")
      n = std::strtoul(next(), nullptr, 10);
    else if (a == "--steps")
      steps = std::strtoul(next(), nullptr, 10);
    else if (a == "--repeat")
      repeat = std::strtoul(next(), nullptr, 10);
    else if (a == "--skin")
      skin_factor = std::strtod(next(), nullptr);
    else if (a == "--null-effect")
      null_effect = true;
    else if (a == "--scalar")
      levels.assign(1, false);
    else if (a == "--servo")
      servo = true;
    else if (a == "--simd")
    {
      levels.clear();
      std::string list = next();
      for (std::size_t b = 0; b <= list.size();)
      {
        const std::size_t c = std::min(list.find(',', b), list.size());
        const std::string l = list.substr(b, c - b);
        if (l != "scalar" && l != "avx2")
        {
          std::fprintf(stderr,
                       "dem_bench: --simd takes scalar or avx2 (a comma list alternates "
                       "them run by run), got '%s'\n",
                       l.c_str());
          return 2;
        }
        levels.push_back(l == "avx2");
        b = c + 1;
      }
    }
    else if (a == "--cache")
      cache = next();
    else if (a == "--seed")
      seed = std::strtoull(next(), nullptr, 10);
    else if (a == "--suction")
      suction = std::strtod(next(), nullptr);
    else if (a == "--model")
      model = next();
    else
    {
      std::fprintf(stderr,
                   "usage: dem_bench [--particles N] [--steps S] [--skin F] [--repeat K] "
                   "[--seed S] [--cache FILE] [--null-effect] [--servo] [--scalar] "
                   "[--simd scalar|avx2[,...]] [--suction S "
                   "[--model table|approx|exact]]\n");
      return a == "--help" ? 0 : 2;
    }
  }
  if (!levels.empty())
    micro::simd::set_enabled(levels[0]);
  try
  {
    micro::PackingParameters pp;
    pp.n_spheres       = n;
    pp.d50             = 60e-6;
    pp.size_ratio      = 3.0;
    pp.seed            = seed;
    pp.pressure        = 2e3;
    pp.target_porosity = 0.36;
    micro::LinearContact::Params contact;
    contact.normal_stiffness = 100.0;
    contact.stiffness_ratio  = 2.0 / 7.0;
    contact.friction         = 0.5;
    micro::LocalDamping::Params damping;
    damping.coefficient = 0.2;
    micro::CellParameters cp;
    cp.density    = 2500.0;
    cp.skin       = skin_factor * 30e-6;
    cp.safety     = 0.15;
    const auto t0 = std::chrono::steady_clock::now();
    micro::PackingReport rep;
    micro::Packing packing;
    if (cache.empty() || !load_cache(cache, packing) || packing.size() != n)
    {
      packing = micro::generate_packing(pp,
                                        contact,
                                        damping,
                                        cp,
                                        &rep,
                                        [](const std::string &s)
                                        { std::fprintf(stderr, "%s\n", s.c_str()); });
      if (!cache.empty())
        save_cache(cache, packing);
    }
    else
      rep.porosity = 1.0 - packing.solid_fraction();
    const double t_gen =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("packing: N=%zu solid_fraction=%.4f coordination=%.3f p=%.4g Pa "
                "(%.1f s, %llu steps)\n",
                n,
                1.0 - rep.porosity,
                rep.coordination,
                rep.pressure,
                t_gen,
                static_cast<unsigned long long>(rep.steps));

    // The wet scene's bridges (--suction): water, theta = 0.
    micro::PendularBridge::Params bridges;
    if (suction >= 0.0)
    {
      using micro::capillary::BridgeModel;
      if (model != "table" && model != "approx" && model != "exact")
        throw std::invalid_argument("--model must be table, approx or exact (got " +
                                    model + ")");
      bridges.suction         = suction;
      bridges.surface_tension = 0.0728;
      bridges.contact_angle   = 0.0;
      bridges.model           = model == "table"    ? BridgeModel::table
                                : model == "approx" ? BridgeModel::approx
                                                    : BridgeModel::exact;
      if (model != "exact")
      {
        const auto [r_min, r_max] =
            std::minmax_element(packing.radius.begin(), packing.radius.end());
        micro::capillary::BridgeTableSpec spec;
        spec.ratio_max = 1.02 * *r_max / *r_min;
        spec.sstar_min = 0.9 * suction * *r_min / bridges.surface_tension;
        spec.sstar_max = 1.1 * suction * *r_max / bridges.surface_tension;
        const auto tb  = std::chrono::steady_clock::now();
        bridges.table  = std::make_shared<const micro::capillary::BridgeTable>(
            micro::capillary::BridgeTable::build(spec));
        std::printf(
            "bridge table: ratio <= %.3g, s* in [%.3g, %.3g], built in %.1f s\n",
            spec.ratio_max,
            spec.sstar_min,
            spec.sstar_max,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - tb).count());
      }
      bridges.validate();
    }

    cp.time_step = 1e-7;
    if (servo)
      std::printf("control: normal stresses servo-controlled every step, L_xy "
                  "prescribed\n");
    std::printf("pair kernel: %s\n",
                micro::simd::enabled()
                    ? "AVX2 (LinearContact scenes)"
                    : (micro::simd::supported() ? "scalar (--scalar)"
                                                : "scalar (no AVX2 on this CPU)"));
    std::vector<double> rates, cpu_rates;
    std::vector<bool> run_level; // kernels on in each run
    std::size_t mem = 0;
    auto time_scene = [&](auto tag)
    {
      using CellT = typename decltype(tag)::type;
      rates.clear();
      cpu_rates.clear();
      run_level.clear();
      for (std::size_t r = 0; r < repeat; ++r)
      {
        if (!levels.empty())
          micro::simd::set_enabled(levels[r % levels.size()]);
        run_level.push_back(micro::simd::enabled());
        CellT cell    = make_cell<CellT>(packing, contact, damping, cp, bridges);
        micro::Mat3 L = micro::Mat3::Zero();
        L(0, 1)       = 1e-5 / cp.time_step;
        cell.set_control(micro::BoundaryControl::strain_rate(L));
        cell.step(1); // first neighbour build outside the timing
        if (servo)
        {
          micro::BoundaryControl b = micro::BoundaryControl::isotropic(
              cell.measure().inv.p, 1e-5 / cp.time_step);
          b.velocity_gradient = L;
          cell.set_control(b);
        }
        const std::uint64_t rb0 = cell.rebuilds();
        const auto t1           = std::chrono::steady_clock::now();
        const std::clock_t c1   = std::clock();
        cell.step(steps - 1);
        cell.measure_step(); // one measured step: coordination and p for the report
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
        const double tc = double(std::clock() - c1) / CLOCKS_PER_SEC;
        rates.push_back(static_cast<double>(n) * steps / t);
        cpu_rates.push_back(static_cast<double>(n) * steps / tc);
        mem = cell.memory_bytes();
        if constexpr (std::is_same_v<CellT, micro::WetCell>)
        {
          const auto &a = cell.template accumulator<micro::PendularBridge>();
          std::printf("  bridges %zu (%zu at contact, %zu distant) per sphere %.2f\n",
                      a.bridges,
                      a.contact_bridges,
                      a.distant_bridges,
                      double(a.bridges) / n);
        }
        std::printf(
            "run %zu (%s): %.3f s (cpu %.3f s), %.4g particle-steps/s (cpu: %.4g), "
            "rebuilds %llu, pairs/sphere "
            "%.2f, coordination %.3f, gamma %.4f, p %.4g Pa\n",
            r,
            micro::simd::enabled() ? "avx2" : "scalar",
            t,
            tc,
            rates.back(),
            cpu_rates.back(),
            static_cast<unsigned long long>(cell.rebuilds() - rb0),
            double(cell.pairs().size()) / n,
            cell.measure().coordination,
            cell.cell().deformation_gradient()(0, 1),
            cell.measure().inv.p);
      }
    };
    if (suction >= 0.0)
    {
      std::printf("scene: wet (LinearContact + PendularBridge %s, s = %.4g Pa) + "
                  "LocalDamping, pair entry %zu B\n",
                  model.c_str(),
                  suction,
                  sizeof(typename micro::WetCell::PairEntry));
      time_scene(Tag<micro::WetCell>{});
    }
    else if (null_effect)
    {
      std::printf("scene: LinearContact + NullEffect (empty State, no-op apply), "
                  "pair entry %zu B\n",
                  sizeof(typename NullCell::PairEntry));
      time_scene(Tag<NullCell>{});
    }
    else
    {
      std::printf("scene: dry (LinearContact + LocalDamping), pair entry %zu B\n",
                  sizeof(typename micro::DryCell::PairEntry));
      time_scene(Tag<micro::DryCell>{});
    }
    if (levels.size() > 1)
      for (const bool l : {false, true})
      {
        std::vector<double> w, c;
        for (std::size_t r = 0; r < rates.size(); ++r)
          if (run_level[r] == l)
          {
            w.push_back(rates[r]);
            c.push_back(cpu_rates[r]);
          }
        std::sort(w.begin(), w.end());
        std::sort(c.begin(), c.end());
        if (!w.empty())
          std::printf("median over %zu runs at %s: %.4g particle-steps/s (cpu: %.4g)\n",
                      w.size(),
                      l ? "avx2" : "scalar",
                      w[w.size() / 2],
                      c[c.size() / 2]);
      }
    std::sort(rates.begin(), rates.end());
    std::sort(cpu_rates.begin(), cpu_rates.end());
    std::printf("median over %zu runs, cpu time: %.4g particle-steps/s\n",
                repeat,
                cpu_rates[cpu_rates.size() / 2]);
    std::printf("time_step=%.3g s skin=%.3g m memory_per_particle=%.1f B\n",
                cp.time_step,
                cp.skin,
                double(mem) / n);
    std::printf("particle_steps_per_second=%.6g\n", rates[rates.size() / 2]);
  }
  catch (const std::exception &e)
  {
    std::fprintf(stderr, "dem_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
