// PendularBridge: the pair effect of liquid bridges at a controlled matric
// suction (docs/physics.md §2-3; effect interface of micro/effects.h).
//
// Bridge life on a wetting path (as in the study): a bridge forms when the two
// spheres touch (gap <= 0), persists while gap <= D_rupt(s) of the pair
// (attraction at a distance), breaks beyond and does not re-form until the
// spheres touch again. The force is central: an attraction F along the line of
// centres on both spheres. Suction is constant; volumes follow from it.
// Overlap: the bridge of gap 0 is used (clamp, see young_laplace.h).
//
// Models (one Params entry):
//   exact  - YoungLaplaceBridge per distinct radius pair (cached; about 20 us
//            per evaluation): reference and tiny runs only;
//   table  - BridgeTable (shared, built or read from the HDF5 cache by the
//            caller); about 35 ns per evaluation;
//   approx - Willett et al. (2000) force and rupture at the volume of the
//            bridge at contact (from the table if given, else exact), held
//            constant (willett.h); its geometric tensors (chi, B, M) are those
//            of the suction-consistent bridge (table/exact) at the same gap,
//            so the identity residual shows the approximation's inconsistency.
//
// Measured steps accumulate per bridge (bridge_tensors.h, [N m]):
// suction_term (sum -> s chi V), contact_line (-> B V), interface (-> M V),
// and clamp_term = sum F min(gap, 0) e(x)e, the part of f_cap (x) l due to
// overlap with the clamp, so that exactly
//   effect_stress<PendularBridge>() = -(s chi + B + M + clamp)   (compr. +).
#pragma once

#include "micro/capillary/bridge_table.h"
#include "micro/capillary/bridge_tensors.h"
#include "micro/capillary/willett.h"
#include "micro/capillary/young_laplace.h"
#include "micro/effects.h"

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace micro::capillary
{
enum class BridgeModel
{
  exact,
  table,
  approx
};

/// Cache of exact solvers per (radius pair, suction, gamma, theta), shared by
/// copies of a cell; append-only (a State keeps a pointer). Not thread-safe.
class ExactBridgeCache
{
 public:
  const YoungLaplaceBridge &
  get(double r1, double r2, double suction, double gamma, double theta);

 private:
  std::map<std::array<double, 5>, std::unique_ptr<YoungLaplaceBridge>> map_;
};

/// Force curves of a table collapsed per sphere pair (BridgeTable::pair_curve),
/// keyed by (table, ratio, s*); append-only, shared by copies of a cell (a
/// State keeps an index), so a step interpolates in the gap only. Not
/// thread-safe.
class TableCurveCache
{
 public:
  std::uint32_t get(const BridgeTable &t, double ratio, double sstar);
  const double *curve(std::uint32_t k) const { return &curves_[std::size_t(k) * nw_]; }
  double rupture_gap(std::uint32_t k) const { return rupture_[k]; } ///< D*_rupt

 private:
  std::map<std::tuple<const BridgeTable *, double, double>, std::uint32_t> index_;
  std::vector<double> curves_, rupture_;
  std::size_t nw_ = 0;
};

struct PendularBridge
{
  /// The bridges' forces are the capillary share of the stress, -(s chi + B +
  /// M) (docs/physics.md §3): the effective stress excludes them.
  static constexpr StressShare stress_share = StressShare::suction;

  struct Params
  {
    double suction         = 10e3;   ///< matric suction u_g - u_l [Pa] (> 0 for table)
    double surface_tension = 0.0728; ///< gamma [N/m] (water, 20 C)
    double contact_angle   = 0.0;    ///< theta [rad] in [0, pi/2)
    BridgeModel model      = BridgeModel::table;
    /// Table for model table (required; its contact angle must match) and
    /// approx (optional: the contact volume); built by the caller.
    std::shared_ptr<const BridgeTable> table;
    /// Exact solvers (model exact, and approx without a table).
    std::shared_ptr<ExactBridgeCache> exact = std::make_shared<ExactBridgeCache>();
    /// Per-pair force curves of the table (model table).
    std::shared_ptr<TableCurveCache> curves = std::make_shared<TableCurveCache>();

    /// Throws std::invalid_argument naming the entry and its allowed range.
    void validate() const;
  };

  /// Per-pair history. `curve` and `solver` are process-local handles into
  /// the Params caches: to checkpoint a cell store `exists` only and call
  /// reattach() on each pair after loading (the rest follows from the radii
  /// and the suction, which are constant over a bridge's life). Without a
  /// bridge (exists false) a State is State{} (rupture, out of range and
  /// load_state reset it whole; the vectorised kernel relies on it).
  struct State
  {
    bool exists                      = false; ///< a bridge holds the pair
    double rupture_gap               = 0;     ///< D_rupt of this pair [m]
    double volume0                   = 0;     ///< approx: the volume held constant [m^3]
    std::uint32_t curve              = 0; ///< table: the pair's curve in Params::curves
    const YoungLaplaceBridge *solver = nullptr; ///< exact: the pair's solver
  };

  /// Per-effect sums of a measured step (see the top of this file).
  struct Accumulator
  {
    double liquid_volume = 0;            ///< sum of bridge volumes [m^3]
    Mat3 suction_term    = Mat3::Zero(); ///< [N m]
    Mat3 contact_line    = Mat3::Zero(); ///< [N m]
    Mat3 interface       = Mat3::Zero(); ///< [N m]
    Mat3 caps_nn         = Mat3::Zero(); ///< sum R int_cap n(x)n [m^3]
    Mat3 clamp_term      = Mat3::Zero(); ///< sum F min(gap,0) e(x)e [N m]
    std::size_t bridges = 0, contact_bridges = 0, distant_bridges = 0;
  };

  /// Largest rupture gap of any pair with radii <= r_max [m] (r1 = r_max /
  /// ratio, r2 = r_max for a few ratios), plus 1 %.
  static double range(const Params &p, double r_max);

  /// Mirror: micro/capillary/bridge_kernel.h repeats it four pairs at a time
  /// (table model, existing bridges), bit for bit; change both together
  /// (tests/unit/micro_dem_simd_kernels.cc checks both).
  static void apply(const Params &p, const PairGeometry &g, State &s, Vec3 &force)
  {
    if (!s.exists)
    {
      if (g.gap > 0.0)
        return;
      form(p, g, s);
    }
    if (g.gap > s.rupture_gap)
    {
      s = State{};
      return;
    }
    force -= attraction(p, g, s) * g.normal;
  }

  static void accumulate(const Params &p,
                         const PairGeometry &g,
                         const State &s,
                         const Vec3 &force,
                         Accumulator &a);

  static bool active(const PairGeometry &, const State &s) { return s.exists; }

  /// Attractive force [N] of an existing bridge at the pair's current gap.
  /// Mirror: micro/capillary/bridge_kernel.h repeats it (table model);
  /// change both together (tests/unit/micro_dem_simd_kernels.cc checks both).
  static double attraction(const Params &p, const PairGeometry &g, const State &s)
  {
    switch (p.model)
    {
      case BridgeModel::table:
      {
        const double rmin        = g.r1 < g.r2 ? g.r1 : g.r2;
        const TableCurveCache &c = *p.curves;
        return 6.283185307179586 * p.surface_tension * rmin *
               p.table->force_on_curve(
                   c.curve(s.curve), c.rupture_gap(s.curve), g.gap / rmin);
      }
      case BridgeModel::approx:
        return Willett::force(
            g.r1, g.r2, p.surface_tension, p.contact_angle, s.volume0, g.gap);
      case BridgeModel::exact:
      default:
        return s.solver->solve(g.gap).profile.force;
    }
  }

  /// Geometry of the pair's bridge (filling angles in the order g.r1, g.r2);
  /// false when there is no bridge, or (approx) the suction-consistent bridge
  /// does not exist at this gap.
  static bool
  geometry(const Params &p, const PairGeometry &g, const State &s, BridgeGeometry &out);

  /// Start a bridge on a touching pair (rupture gap, model data).
  static void form(const Params &p, const PairGeometry &g, State &s);

  /// Rebuild the model data of a state restored with only `exists` set.
  static void reattach(const Params &p, const PairGeometry &g, State &s)
  {
    if (s.exists)
      form(p, g, s);
    else
      s = State{};
  }

  // State as numbers (micro/effects.h): exists (0 or 1), rupture gap, volume0;
  // load re-attaches the cache handles (curve, solver) from the radii and
  // keeps the saved numbers.
  static constexpr std::size_t state_size = 3;
  static void save_state(const State &s, double *out)
  {
    out[0] = s.exists ? 1.0 : 0.0;
    out[1] = s.rupture_gap;
    out[2] = s.volume0;
  }
  static void
  load_state(const Params &p, const PairGeometry &g, const double *in, State &s);
  // Accumulator as numbers: liquid volume, the five tensors (column-major),
  // the three bridge counts.
  static constexpr std::size_t accumulator_size = 1 + 5 * 9 + 3;
  static void save_accumulator(const Accumulator &a, double *out);
  static void load_accumulator(const double *in, Accumulator &a);
};

/// Stress tensors of a measured step from the accumulator, in the
/// geomechanics convention (compression positive), for a cell of volume
/// [m^3] with void volume [m^3].
struct CapillaryStress
{
  Mat3 s_chi             = Mat3::Zero(); ///< s chi [Pa]
  Mat3 chi               = Mat3::Zero(); ///< chi = (V_l/V) I + (1/V) sum R int nn [-]
  Mat3 B                 = Mat3::Zero(); ///< contact-line tensor [Pa]
  Mat3 M                 = Mat3::Zero(); ///< interface tensor [Pa]
  Mat3 clamp             = Mat3::Zero(); ///< overlap (clamp) part [Pa]
  double liquid_fraction = 0;            ///< V_l / V [-]
  double saturation      = 0;            ///< S_r = V_l / V_voids [-]
  std::size_t bridges = 0, contact_bridges = 0, distant_bridges = 0;

  /// -(s chi + B + M + clamp): what the Love-Weber stress of the bridge forces
  /// must equal [Pa].
  Mat3 predicted_force_stress() const { return -(s_chi + B + M + clamp); }
};

CapillaryStress capillary_stress(const PendularBridge::Accumulator &a,
                                 double cell_volume,
                                 double void_volume);

/// Relative residual |sigma_cap - predicted| / |sigma_cap| (Frobenius; 0 when
/// both vanish) of the identity, sigma_cap the effect's Love-Weber stress.
double identity_residual(const Mat3 &sigma_cap, const CapillaryStress &c);

/// Two wetted caps that intersect on one sphere (the pendular assumption
/// breaks there): sphere and its two neighbours (the caller's indices).
struct MenisciOverlap
{
  std::uint32_t sphere, neighbour_a, neighbour_b;
};

/// Overlapping menisci of a cell whose scene contains PendularBridge: caps of
/// half-angle delta about the axes towards the neighbours intersect when the
/// angle between the axes is below delta_a + delta_b.
template <typename CellT>
std::vector<MenisciOverlap> overlapping_menisci(const CellT &cell)
{
  using Pair    = typename CellT::Pair;
  const auto &p = std::get<Pair::template index<PendularBridge>()>(cell.pair_params());
  struct Cap
  {
    Vec3 axis;
    double delta;
    std::uint32_t other;
  };
  std::vector<std::vector<Cap>> caps(cell.size());
  for (const auto &e : cell.pairs())
  {
    const auto &s = std::get<Pair::template index<PendularBridge>()>(e.state);
    if (!s.exists)
      continue;
    const PairGeometry g = cell.geometry(e);
    BridgeGeometry b;
    if (!PendularBridge::geometry(p, g, s, b))
      continue;
    caps[e.i].push_back({g.normal, b.delta1, cell.id(e.j)});
    caps[e.j].push_back({-g.normal, b.delta2, cell.id(e.i)});
  }
  std::vector<MenisciOverlap> out;
  for (std::size_t k = 0; k < caps.size(); ++k)
    for (std::size_t a = 0; a < caps[k].size(); ++a)
      for (std::size_t b = a + 1; b < caps[k].size(); ++b)
      {
        const double c =
            std::max(-1.0, std::min(1.0, caps[k][a].axis.dot(caps[k][b].axis)));
        if (std::acos(c) < caps[k][a].delta + caps[k][b].delta)
          out.push_back({cell.id(k), caps[k][a].other, caps[k][b].other});
      }
  return out;
}

} // namespace micro::capillary

namespace micro
{
using capillary::PendularBridge;
}
