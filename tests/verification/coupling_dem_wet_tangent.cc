// The micromechanical tangent of a wet DEM point (contacts + pendular
// bridges, docs/coupling.md §Tangents "Bridges") against numerical tangents
// of the same cell, and the same for the dry cell.
//
// Cells: 160 spheres, D50 20 um, D_max/D_min 2, E = 10 MPa, ks/kn = 0.5,
// mu = 0.5 (the footing cells of footing_fe2.prm before its dense 30 MPa
// cells), packed at 10 kPa, prepared to an isotropic total stress of 20 kPa,
// then extended isotropically by 1e-3 per axis and relaxed (p = 16.5 kPa, wet
// and dry). Wet: suction 50 kPa, table model (a coarse table built here:
// radius ratio <= 2.5, s* in [1, 100]; the tangent and the time stepping use the same
// table, so its accuracy does not enter); a second wet cell extended by
// 4e-3 (p = 6.6 kPa) also holds bridges across gaps (F' != 0).
// 6x6 matrices: C_ab = C_{ij kl}, a = (ij), b = (kl) in xx yy zz xy xz yz
// order (tension positive). Error of C against a reference R:
// |C - R|_F / |R|_F over the 6x6.
//
// 1. Affine reference (exact check of the formula): the derivative of the
//    Love-Weber stress under a homogeneous affine strain +-h (h = 1e-7 per
//    component) without relaxation: one DEM step with L = e / dt moves every
//    sphere and the cell affinely, the next (measured) step gives the stress
//    at the deformed positions; central difference. Friction is raised to
//    1e6 in these copies (no contact at the Coulomb limit, where the affine
//    response is one-sided). The bridge part: the derivative of the bridges'
//    own Love-Weber stress (Cell::effect_stress) against the bridge term of
//    micromechanical_tangent (with minus without, the `bridges` switch) plus
//    the geometric terms of the bridge stress: error <= 1e-2 (observed when
//    written 2.6e-3 and 2.8e-3); able to fail: without the bridge term the
//    error must exceed 10x that tolerance (observed 0.30 and 0.27). The whole
//    tangent (contacts + bridges + geometric terms) against the derivative
//    of the total stress: <= 2e-2 (observed 6e-3 wet and dry; the remainder
//    is of order p / C, unexplained, docs/coupling.md).
// 2. Relaxed reference (what Newton sees): numerical_tangent (central,
//    h = 1e-5, unbalanced force tolerance 1e-4), wet and dry. The affine
//    tangent is an upper bound (Voigt: the affine field is one admissible
//    field of the energy, the bridge force being conservative): d:C_mm:d >
//    d:C_num:d for 8 seeded random directions d, both cells. The errors are
//    printed, not asserted (observed: wet 0.75, dry 0.82; the bridge term is
//    0.2 % of |C_num| here, far below the Voigt overestimate, so this
//    reference cannot test it).
#include <coupling/point/dem_material_point.h>
#include <cstdio>
#include <gtest/gtest.h>
#include <map>
#include <micro/capillary/bridge_table.h>
#include <micro/packing.h>
#include <random>
#include <type_traits>

using namespace coupling;

namespace
{
constexpr double suction  = 50e3;
constexpr double pressure = 20e3;

const std::array<std::array<unsigned int, 2>, 6> voigt = {
    {{{0, 0}}, {{1, 1}}, {{2, 2}}, {{0, 1}}, {{0, 2}}, {{1, 2}}}};

MicroParameters micro_parameters()
{
  MicroParameters m;
  m.packing.n_spheres      = 160;
  m.packing.d50            = 2e-5;
  m.packing.seed           = 3;
  m.packing.pressure       = 10e3;
  m.contact.youngs_modulus = 1e7;
  return m;
}

const micro::DryCell &dry_template()
{
  static const micro::DryCell c = make_dry_template(micro_parameters());
  return c;
}

/// Prepared to the isotropic `pressure`, then extended isotropically by
/// `extension` per axis (tension +) and relaxed: the stress drops and
/// contacts open, so a wet cell holds bridges across gaps too.
template <typename Scene>
void prepare_and_extend(micro::Cell<Scene> &cell, const double extension)
{
  const DemControl ctl;
  prepare_cell(cell, isotropic_stress(pressure), ctl);
  impose_and_relax(cell,
                   extension * dealii::unit_symmetric_tensor<3>(),
                   bounded_strain_rate(cell, ctl),
                   ctl);
}

const micro::DryCell &dry_cell()
{
  static const micro::DryCell c = []
  {
    micro::DryCell cell = dry_template();
    prepare_and_extend(cell, 1e-3);
    return cell;
  }();
  return c;
}

const micro::WetCell &wet_cell(const double extension)
{
  static std::map<double, micro::WetCell> cells;
  auto it = cells.find(extension);
  if (it != cells.end())
    return it->second;
  static const auto bp = []
  {
    micro::capillary::BridgeTableSpec spec;
    spec.ratio_max        = 2.5;
    spec.sstar_min        = 1.0;
    spec.sstar_max        = 100.0;
    spec.n_ratio          = 4;
    spec.sstar_per_decade = 4;
    spec.n_gap            = 16;
    micro::capillary::PendularBridge::Params p;
    p.suction = suction;
    p.model   = micro::capillary::BridgeModel::table;
    p.table   = std::make_shared<const micro::capillary::BridgeTable>(
        micro::capillary::BridgeTable::build(spec));
    return p;
  }();
  const micro::DryCell &d = dry_template();
  micro::WetCell cell(
      d.packing(), {std::get<0>(d.pair_params()), bp}, d.body_params(), d.parameters());
  prepare_and_extend(cell, extension);
  return cells.emplace(extension, std::move(cell)).first->second;
}

using Bridge = micro::capillary::PendularBridge;

/// Stress [Pa] (tension +) of `cell` after an affine strain e (tension +):
/// one step at L = e / dt, then a measured step at L = 0; `bridge_only`: the
/// Love-Weber stress of the bridges alone (wet scene).
template <typename Scene>
macro::Stress3
affine_stress(micro::Cell<Scene> cell, const macro::Strain3 &e, const bool bridge_only)
{
  cell.set_control(
      micro::BoundaryControl::strain_rate(velocity_gradient(e, cell.time_step())));
  cell.step(1);
  cell.set_control(micro::BoundaryControl::strain_rate(micro::Mat3::Zero()));
  cell.measure_step();
  if constexpr (std::is_same_v<Scene, micro::WetScene>)
    if (bridge_only)
      return to_macro_stress(cell.template effect_stress<Bridge>());
  return to_macro_stress(cell.measure().stress);
}

/// Central-difference affine tangent [Pa] of `cell` (friction raised).
template <typename Scene>
macro::Tangent3
affine_tangent(micro::Cell<Scene> cell, const double h, const bool bridge_only = false)
{
  cell.template params<micro::LinearContact>().friction = 1e6;
  macro::Tangent3 C;
  for (const auto &v : voigt)
  {
    macro::Strain3 e;
    e[v[0]][v[1]] = v[0] == v[1] ? h : 0.5 * h;
    const macro::Stress3 ds =
        (affine_stress(cell, e, bridge_only) - affine_stress(cell, -e, bridge_only)) /
        (2 * h);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = i; j < 3; ++j)
        C[i][j][v[0]][v[1]] = ds[i][j]; // shear: e_ab = e_ba = h/2, C:e = C_ijab h
  }
  return C;
}

template <typename Scene>
macro::Tangent3 friction_raised_mm(micro::Cell<Scene> cell, const bool bridges)
{
  cell.template params<micro::LinearContact>().friction = 1e6;
  return micromechanical_tangent(cell, bridges);
}

/// The geometric terms sigma_il delta_jk - sigma_ij delta_kl [Pa] of a
/// stress (tension +), symmetrised (as in micromechanical_tangent).
macro::Tangent3 geometric_terms(const macro::Stress3 &s)
{
  Stiffness81 C{};
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      for (unsigned int a = 0; a < 3; ++a)
        for (unsigned int b = 0; b < 3; ++b)
          C[i][j][a][b] = (j == a ? s[i][b] : 0.0) - (a == b ? s[i][j] : 0.0);
  return to_macro_tangent(C);
}

/// |C|_F over the 6x6 (each symmetric pair counted once).
double norm66(const macro::Tangent3 &c)
{
  double s = 0.0;
  for (const auto &a : voigt)
    for (const auto &b : voigt)
      s += c[a[0]][a[1]][b[0]][b[1]] * c[a[0]][a[1]][b[0]][b[1]];
  return std::sqrt(s);
}

double error66(const macro::Tangent3 &c, const macro::Tangent3 &ref)
{
  return norm66(c - ref) / norm66(ref);
}

void print66(const char *name, const macro::Tangent3 &c)
{
  std::printf("%s [MPa]:\n", name);
  for (const auto &a : voigt)
  {
    for (const auto &b : voigt)
      std::printf(" %9.4f", 1e-6 * c[a[0]][a[1]][b[0]][b[1]]);
    std::printf("\n");
  }
}

template <typename Scene>
void describe(const char *name, const micro::Cell<Scene> &c)
{
  const auto &m = c.measure();
  std::printf("%s cell: %zu spheres, %zu contacts, %zu interactions, p %.4g Pa, "
              "unbalanced %.2g\n",
              name,
              c.size(),
              m.contacts,
              m.interactions,
              m.inv.p,
              m.unbalanced);
}

std::vector<macro::Strain3> directions()
{
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<macro::Strain3> d(8);
  for (auto &e : d)
  {
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = i; j < 3; ++j)
        e[i][j] = normal(rng);
    e /= frobenius(e);
  }
  return d;
}
} // namespace

TEST(DemWetTangent, AffineDerivativeIncludesTheBridges)
{
  const double h = 1e-7;
  for (const double extension : {1e-3, 4e-3})
  {
    const micro::WetCell &wet = wet_cell(extension);
    std::printf("extension %.0e: ", extension);
    describe("wet", wet);
    // the bridges alone: their Love-Weber stress and its affine derivative
    const macro::Tangent3 ref_b = affine_tangent(wet, h, true);
    const macro::Tangent3 geo_b =
        geometric_terms(to_macro_stress(wet.effect_stress<Bridge>()));
    const macro::Tangent3 term_b =
        friction_raised_mm(wet, true) - friction_raised_mm(wet, false);
    print66("bridges: affine central difference", ref_b);
    print66("bridges: micromechanical bridge term + geometric terms", term_b + geo_b);
    const double e_b   = error66(term_b + geo_b, ref_b);
    const double e_geo = error66(geo_b, ref_b);
    const double e_wet = error66(friction_raised_mm(wet, true), affine_tangent(wet, h));
    std::printf("affine reference: bridge part error %.3g (without the bridge term "
                "%.3g); whole tangent error %.3g; |bridge part| / |C| %.3g\n",
                e_b,
                e_geo,
                e_wet,
                norm66(ref_b) / norm66(affine_tangent(wet, h)));
    EXPECT_LT(e_b, 1e-2);
    EXPECT_GT(e_geo, 10 * 1e-2) << "the bridge stiffness is too small here to be tested";
    EXPECT_LT(e_wet, 2e-2);
  }
  const micro::DryCell &dry = dry_cell();
  describe("dry", dry);
  const double e_dry = error66(friction_raised_mm(dry, true), affine_tangent(dry, h));
  std::printf("affine reference: whole tangent error dry %.3g\n", e_dry);
  EXPECT_LT(e_dry, 2e-2);
}

TEST(DemWetTangent, RelaxedNumericalTangentBelowTheAffineOne)
{
  const micro::WetCell &wet = wet_cell(1e-3);
  const micro::DryCell &dry = dry_cell();
  const DemControl ctl;
  auto t0 = std::chrono::steady_clock::now();
  TrialInfo info_wet, info_dry;
  const macro::Tangent3 num_wet = numerical_tangent(wet, ctl, &info_wet);
  const double s_wet =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t0                            = std::chrono::steady_clock::now();
  const macro::Tangent3 num_dry = numerical_tangent(dry, ctl, &info_dry);
  const double s_dry =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const macro::Tangent3 mm_wet = micromechanical_tangent(wet);
  const macro::Tangent3 mm_nob = micromechanical_tangent(wet, false);
  const macro::Tangent3 mm_dry = micromechanical_tangent(dry);
  print66("wet numerical (central)", num_wet);
  print66("wet micromechanical", mm_wet);
  print66("dry numerical (central)", num_dry);
  print66("dry micromechanical", mm_dry);

  const double e_wet   = error66(mm_wet, num_wet);
  const double e_nob   = error66(mm_nob, num_wet);
  const double e_dry   = error66(mm_dry, num_dry);
  const double bridges = norm66(mm_wet - mm_nob) / norm66(num_wet);
  std::printf("relaxed reference: wet %llu DEM steps %.2f s (converged %d), dry %llu "
              "steps %.2f s (converged %d)\n",
              static_cast<unsigned long long>(info_wet.tangent_steps),
              s_wet,
              info_wet.tangent_converged,
              static_cast<unsigned long long>(info_dry.tangent_steps),
              s_dry,
              info_dry.tangent_converged);
  std::printf("error of the micromechanical tangent: wet %.3f, wet without the bridge "
              "term %.3f, dry %.3f; |C_bridge| / |C_num| %.3f; asymmetry of the "
              "numerical wet %.3f dry %.3f\n",
              e_wet,
              e_nob,
              e_dry,
              bridges,
              major_asymmetry(num_wet),
              major_asymmetry(num_dry));
  for (const macro::Strain3 &d : directions())
  {
    EXPECT_GT(d * (mm_wet * d), d * (num_wet * d)) << "wet: the affine must be stiffer";
    EXPECT_GT(d * (mm_dry * d), d * (num_dry * d)) << "dry: the affine must be stiffer";
  }
}
