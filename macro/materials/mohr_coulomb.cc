#include <algorithm>
#include <cmath>
#include <deal.II/base/tensor.h>
#include <macro/lode.h>
#include <macro/materials/mohr_coulomb.h>
#include <sstream>
#include <stdexcept>
#include <string>

namespace macro
{
namespace
{
using Vec           = std::array<double, 3>;
using Mat           = std::array<std::array<double, 3>, 3>;
constexpr double pi = 3.14159265358979323846;

double deg(const double rad)
{
  return rad * 180.0 / pi;
}

Mat identity3()
{
  Mat m{};
  for (unsigned int i = 0; i < 3; ++i)
    m[i][i] = 1.0;
  return m;
}

// Principal elastic matrix D = lambda 1 1^T + 2 G I [Pa].
Mat principal_stiffness(const double G, const double lambda)
{
  Mat d{};
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      d[i][j] = lambda + (i == j ? 2.0 * G : 0.0);
  return d;
}

Vec mul(const Mat &a, const Vec &v)
{
  Vec r{};
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      r[i] += a[i][j] * v[j];
  return r;
}

double dot(const Vec &a, const Vec &b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Gradient of the plane (i, j), i < j (s_i >= s_j), of
// (s_i - s_j) + (s_i + s_j) sin(angle).
Vec plane_gradient(const unsigned int i, const unsigned int j, const double sin_angle)
{
  Vec g{};
  g[i] = 1.0 + sin_angle;
  g[j] = -(1.0 - sin_angle);
  return g;
}

struct PrincipalReturn
{
  Vec stress{};
  Mat jacobian{}; // d stress / d trial stress (principal)
  MohrCoulombRegion region          = MohrCoulombRegion::elastic;
  std::array<double, 2> multipliers = {{0.0, 0.0}};
};

// Yield function of ordered principal stresses s0 >= s1 >= s2 (tension positive).
double yield_principal(const Vec &s, const double sin_phi, const double k)
{
  return (s[0] - s[2]) + (s[0] + s[2]) * sin_phi - k;
}

// Return mapping in ordered principal trial stresses t0 >= t1 >= t2.
PrincipalReturn return_principal(const Vec &t, const MohrCoulombParameters &p)
{
  const double G       = p.shear_modulus();
  const double K       = p.bulk_modulus();
  const double lambda  = K - 2.0 * G / 3.0;
  const double sin_phi = std::sin(p.friction_angle);
  const double sin_psi = std::sin(p.dilatancy_angle);
  const double k       = 2.0 * p.cohesion * std::cos(p.friction_angle);
  const Mat D          = principal_stiffness(G, lambda);

  PrincipalReturn r;
  r.stress   = t;
  r.jacobian = identity3();

  const double scale = std::max({std::abs(t[0]), std::abs(t[2]), p.cohesion});
  const double tol   = 1e-13 * scale;
  const double f_tr  = yield_principal(t, sin_phi, k);
  if (f_tr <= tol)
    return r;

  // one-vector return to the main plane (0, 2)
  {
    const Vec m     = plane_gradient(0, 2, sin_phi);
    const Vec Dn    = mul(D, plane_gradient(0, 2, sin_psi));
    const double a  = dot(m, Dn);
    const double dg = f_tr / a;
    Vec s;
    for (unsigned int i = 0; i < 3; ++i)
      s[i] = t[i] - dg * Dn[i];
    if (s[0] >= s[1] - tol && s[1] >= s[2] - tol)
    {
      r.stress      = s;
      r.region      = MohrCoulombRegion::main_plane;
      r.multipliers = {{dg, 0.0}};
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          r.jacobian[i][j] = (i == j ? 1.0 : 0.0) - Dn[i] * m[j] / a;
      return r;
    }
  }

  // two-vector returns; the side of the plane through the hydrostatic axis
  // and the deviatoric flow direction decides which edge to try first
  // (de Souza Neto et al. 2008, Box 8.5).
  const bool tc_first =
      (1.0 - sin_psi) * t[0] - 2.0 * t[1] + (1.0 + sin_psi) * t[2] > 0.0;
  for (unsigned int attempt = 0; attempt < 2; ++attempt)
  {
    const bool tc = (attempt == 0) == tc_first;
    // edge TC: planes (0,2) and (1,2) meet at s0 = s1; edge TE: (0,2) and (0,1)
    const unsigned int bi = tc ? 1 : 0, bj = tc ? 2 : 1;
    const Vec ma     = plane_gradient(0, 2, sin_phi);
    const Vec mb     = plane_gradient(bi, bj, sin_phi);
    const Vec Dna    = mul(D, plane_gradient(0, 2, sin_psi));
    const Vec Dnb    = mul(D, plane_gradient(bi, bj, sin_psi));
    const double A00 = dot(ma, Dna), A01 = dot(ma, Dnb);
    const double A10 = dot(mb, Dna), A11 = dot(mb, Dnb);
    const double det = A00 * A11 - A01 * A10;
    const double fa  = f_tr;
    const double fb  = dot(mb, t) - k;
    // inverse of A
    const double I00 = A11 / det, I01 = -A01 / det;
    const double I10 = -A10 / det, I11 = A00 / det;
    const double dga = I00 * fa + I01 * fb;
    const double dgb = I10 * fa + I11 * fb;
    Vec s;
    for (unsigned int i = 0; i < 3; ++i)
      s[i] = t[i] - dga * Dna[i] - dgb * Dnb[i];
    const double dg_tol = 1e-12 * (std::abs(dga) + std::abs(dgb));
    const bool ordered  = s[0] >= s[1] - tol && s[1] >= s[2] - tol;
    if (dga >= -dg_tol && dgb >= -dg_tol && ordered)
    {
      // make the two equal principal stresses exactly equal
      if (tc)
        s[0] = s[1] = 0.5 * (s[0] + s[1]);
      else
        s[1] = s[2] = 0.5 * (s[1] + s[2]);
      r.stress      = s;
      r.region      = tc ? MohrCoulombRegion::edge_tc : MohrCoulombRegion::edge_te;
      r.multipliers = {{dga, dgb}};
      // d dg / d t = A^-1 [ma; mb]
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
        {
          const double dga_dt = I00 * ma[j] + I01 * mb[j];
          const double dgb_dt = I10 * ma[j] + I11 * mb[j];
          r.jacobian[i][j]    = (i == j ? 1.0 : 0.0) - Dna[i] * dga_dt - Dnb[i] * dgb_dt;
        }
      return r;
    }
  }

  // apex: perfect plasticity, the stress is fixed at p = c cot(phi)
  const double pa = p.apex_mean_stress();
  r.stress        = {{pa, pa, pa}};
  r.region        = MohrCoulombRegion::apex;
  r.multipliers   = {{((t[0] + t[1] + t[2]) / 3.0 - pa) / K, 0.0}};
  r.jacobian      = Mat{};
  return r;
}

// Principal values, descending, by the Jacobi method (principal_values()
// loses accuracy, O(sqrt(eps)), near repeated eigenvalues).
std::array<double, 3> principal_values(const Stress3 &s)
{
  const auto e =
      dealii::eigenvectors(s, dealii::SymmetricTensorEigenvectorMethod::jacobi);
  return {{e[0].first, e[1].first, e[2].first}};
}

dealii::SymmetricTensor<2, 3> dyad(const dealii::Tensor<1, 3> &a,
                                   const dealii::Tensor<1, 3> &b)
{
  // a (x) b + b (x) a
  dealii::SymmetricTensor<2, 3> s;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      s[i][j] = a[i] * b[j] + b[i] * a[j];
  return s;
}

} // namespace

// ---------------------------------------------------------------------------

void MohrCoulombParameters::validate() const
{
  std::ostringstream msg;
  if (!(youngs_modulus > 0.0) || !std::isfinite(youngs_modulus))
    msg << "Mohr-Coulomb: Young's modulus E = " << youngs_modulus
        << " Pa is not allowed (E > 0). ";
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    msg << "Mohr-Coulomb: Poisson ratio nu = " << poisson_ratio
        << " is not allowed (-1 < nu < 0.5). ";
  if (!(friction_angle > 0.0 && friction_angle < 0.5 * pi))
    msg << "Mohr-Coulomb: friction angle phi = " << deg(friction_angle)
        << " deg is not allowed (0 < phi < 90 deg). ";
  if (!(cohesion >= 0.0) || !std::isfinite(cohesion))
    msg << "Mohr-Coulomb: cohesion c = " << cohesion << " Pa is not allowed (c >= 0). ";
  if (!(dilatancy_angle >= 0.0 && dilatancy_angle <= friction_angle * (1.0 + 1e-12)))
    msg << "Mohr-Coulomb: dilatancy angle psi = " << deg(dilatancy_angle)
        << " deg is not allowed (0 <= psi <= phi = " << deg(friction_angle) << " deg). ";
  if (softening_plastic_strain != 0.0 || residual_friction_angle != 0.0)
  {
    if (!(softening_plastic_strain > 0.0) || !std::isfinite(softening_plastic_strain))
      msg << "Mohr-Coulomb: softening plastic strain kappa_r = "
          << softening_plastic_strain
          << " is not allowed (kappa_r > 0 with a residual friction angle). ";
    if (!(residual_friction_angle > 0.0 &&
          residual_friction_angle <= friction_angle * (1.0 + 1e-12)))
      msg << "Mohr-Coulomb: residual friction angle phi_r = "
          << deg(residual_friction_angle)
          << " deg is not allowed (0 < phi_r <= phi = " << deg(friction_angle)
          << " deg with softening). ";
  }
  const std::string m = msg.str();
  if (!m.empty())
    throw std::invalid_argument(m.substr(0, m.size() - 1));
}

MohrCoulombParameters MohrCoulombParameters::softened(const double kappa) const
{
  if (!softens())
    return *this;
  const double w = std::max(0.0, 1.0 - kappa / softening_plastic_strain);
  const double t = std::tan(residual_friction_angle) +
                   w * (std::tan(friction_angle) - std::tan(residual_friction_angle));
  MohrCoulombParameters s = *this;
  s.friction_angle        = std::atan(t);
  s.dilatancy_angle       = std::min(dilatancy_angle, s.friction_angle);
  return s;
}

double MohrCoulombParameters::shear_modulus() const
{
  return youngs_modulus / (2.0 * (1.0 + poisson_ratio));
}

double MohrCoulombParameters::bulk_modulus() const
{
  return youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio));
}

double MohrCoulombParameters::apex_mean_stress() const
{
  return cohesion / std::tan(friction_angle);
}

double mohr_coulomb_yield(const Stress3 &effective_stress, const MohrCoulombParameters &p)
{
  const auto ev = principal_values(effective_stress); // descending
  return (ev[0] - ev[2]) + (ev[0] + ev[2]) * std::sin(p.friction_angle) -
         2.0 * p.cohesion * std::cos(p.friction_angle);
}

double mohr_coulomb_utilisation(const Stress3 &effective_stress,
                                const MohrCoulombParameters &p)
{
  const auto ev = principal_values(effective_stress); // descending, tension +
  // compression positive S1 >= S2 >= S3
  const double S1 = -ev[2], S2 = -ev[1], S3 = -ev[0];
  const double pm = (S1 + S2 + S3) / 3.0;
  const double a = S1 - pm, b = S2 - pm, c = S3 - pm;
  const double q     = std::sqrt(1.5 * (a * a + b * b + c * c));
  const double theta = q > 0.0 ? std::atan2(S2 - S3, std::sqrt(3.0) * a) : 0.0;
  const double available =
      mohr_coulomb_M(theta, p.friction_angle) * (pm + p.apex_mean_stress());
  const double scale = std::abs(S1) + std::abs(S3) + p.cohesion;
  if (available <= 1e-14 * scale)
    return 1.0;
  return q / available;
}

Tangent3 isotropic_stiffness(const double youngs_modulus, const double poisson_ratio)
{
  const double G      = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  const double lambda = youngs_modulus * poisson_ratio /
                        ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
  const dealii::SymmetricTensor<2, 3> I = dealii::unit_symmetric_tensor<3>();
  return 2.0 * G * dealii::identity_tensor<3>() + lambda * dealii::outer_product(I, I);
}

MohrCoulombReturn mohr_coulomb_return(const Stress3 &trial_stress,
                                      const MohrCoulombParameters &p,
                                      const bool want_tangent)
{
  MohrCoulombReturn out;
  const double G      = p.shear_modulus();
  const double K      = p.bulk_modulus();
  const double lambda = K - 2.0 * G / 3.0;

  const auto eig           = dealii::eigenvectors(trial_stress,
                                        dealii::SymmetricTensorEigenvectorMethod::jacobi);
  const Vec t              = {{eig[0].first, eig[1].first, eig[2].first}};
  const PrincipalReturn pr = return_principal(t, p);
  out.region               = pr.region;
  out.multipliers          = pr.multipliers;

  if (pr.region == MohrCoulombRegion::elastic)
  {
    out.stress  = trial_stress;
    out.tangent = isotropic_stiffness(p.youngs_modulus, p.poisson_ratio);
    return out;
  }

  std::array<dealii::SymmetricTensor<2, 3>, 3> E;
  for (unsigned int i = 0; i < 3; ++i)
    E[i] = dealii::symmetrize(dealii::outer_product(eig[i].second, eig[i].second));

  out.stress = 0;
  for (unsigned int i = 0; i < 3; ++i)
    out.stress += pr.stress[i] * E[i];

  // plastic strain increment D^-1 (t - s), principal
  {
    Vec dsig, deps;
    for (unsigned int i = 0; i < 3; ++i)
      dsig[i] = t[i] - pr.stress[i];
    const double tr = dsig[0] + dsig[1] + dsig[2];
    for (unsigned int i = 0; i < 3; ++i)
      deps[i] =
          ((1.0 + p.poisson_ratio) * dsig[i] - p.poisson_ratio * tr) / p.youngs_modulus;
    out.plastic_strain_increment = std::sqrt(dot(deps, deps));
  }

  if (!want_tangent)
  {
    out.tangent = isotropic_stiffness(p.youngs_modulus, p.poisson_ratio);
    return out;
  }

  // principal part: (d s / d t) D
  const Mat D = principal_stiffness(G, lambda);
  out.tangent = 0;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
    {
      double JD = 0.0;
      for (unsigned int l = 0; l < 3; ++l)
        JD += pr.jacobian[i][l] * D[l][j];
      if (JD != 0.0)
        out.tangent += JD * dealii::outer_product(E[i], E[j]);
    }
  // spin part: for each pair i < j, G (s_i - s_j)/(t_i - t_j) S_ij (x) S_ij with
  // S_ij = e_i (x) e_j + e_j (x) e_i; the limit for t_i = t_j is
  // d s_i/d t_i - d s_i/d t_j (de Souza Neto et al. 2008, eq. A.46).
  const double scale = std::max({std::abs(t[0]), std::abs(t[2]), p.cohesion, 1e-300});
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i + 1; j < 3; ++j)
    {
      const double dt = t[i] - t[j];
      double ratio;
      if (std::abs(dt) > 1e-9 * scale)
        ratio = (pr.stress[i] - pr.stress[j]) / dt;
      else
        ratio = pr.jacobian[i][i] - pr.jacobian[i][j];
      if (ratio != 0.0)
      {
        const auto S = dyad(eig[i].second, eig[j].second);
        out.tangent += G * ratio * dealii::outer_product(S, S);
      }
    }
  return out;
}

// ---------------------------------------------------------------------------

MohrCoulombPoint::MohrCoulombPoint(const MohrCoulombParameters &parameters,
                                   const double suction,
                                   const double suction_stress)
    : original(parameters)
    , params(parameters)
    , suction_value(suction)
    , p_s(suction_stress)
{
  params.validate();
  if (!(suction >= 0.0) || !std::isfinite(suction))
    throw std::invalid_argument("Mohr-Coulomb point: suction s = " +
                                std::to_string(suction) + " Pa is not allowed (s >= 0)");
  if (!(suction_stress >= 0.0) || !std::isfinite(suction_stress))
    throw std::invalid_argument(
        "Mohr-Coulomb point: suction stress p_s = " + std::to_string(suction_stress) +
        " Pa is not allowed (p_s >= 0)");
  stiffness = isotropic_stiffness(params.youngs_modulus, params.poisson_ratio);
  set_initial_stress(Stress3());
}

void MohrCoulombPoint::set_initial_stress(const Stress3 &total_stress, const bool project)
{
  plastic_n = 0.0; // no plastic history: the unsoftened surface
  update_parameters();
  Stress3 eff    = total_stress - p_s * dealii::unit_symmetric_tensor<3>();
  const double f = mohr_coulomb_yield(eff, params);
  const auto ev  = principal_values(eff);
  const double scale =
      std::max({std::abs(ev[0]), std::abs(ev[2]), params.cohesion, 1e-300});
  if (f > 1e-10 * scale)
  {
    if (!project)
    {
      std::ostringstream msg;
      msg << "Mohr-Coulomb point: the initial effective stress (principal, tension "
             "positive: "
          << ev[0] << ", " << ev[1] << ", " << ev[2]
          << " Pa) lies outside the Mohr-Coulomb surface (f = " << f << " Pa > 0)";
      throw std::invalid_argument(msg.str());
    }
    eff = mohr_coulomb_return(eff, params, false).stress;
  }
  strain_n     = Strain3();
  stress_eff_n = eff;
  failure_n    = false;
  has_trial    = false;
}

void MohrCoulombPoint::set_strength_reduction(const double factor)
{
  if (!(factor > 0.0) || !std::isfinite(factor))
    throw std::invalid_argument("Mohr-Coulomb point: strength reduction factor " +
                                std::to_string(factor) + " is not allowed (F > 0)");
  reduction_factor = factor;
  update_parameters();
}

void MohrCoulombPoint::update_parameters()
{
  params = original.softened(plastic_n);
  if (reduction_factor != 1.0) // F = 1 keeps the angles bit for bit
  {
    params.friction_angle = std::atan(std::tan(params.friction_angle) / reduction_factor);
    params.cohesion       = params.cohesion / reduction_factor;
    params.dilatancy_angle = std::min(params.dilatancy_angle, params.friction_angle);
  }
  // params is the surface of the next step; the softening law stays in `original`
  params.residual_friction_angle  = 0.0;
  params.softening_plastic_strain = 0.0;
  params.validate();
}

bool MohrCoulombPoint::set_suction(const double suction)
{
  if (!suction_curve)
    return false;
  if (!(suction >= 0.0) || !std::isfinite(suction))
    throw std::invalid_argument("Mohr-Coulomb point: suction s = " +
                                std::to_string(suction) + " Pa is not allowed (s >= 0)");
  suction_pending = true;
  suction_trial   = suction;
  p_s_trial       = (*suction_curve)(suction);
  return true;
}

MaterialResponse MohrCoulombPoint::trial(const Strain3 &strain)
{
  const Strain3 de          = strain - strain_n;
  const Stress3 sigma_tr    = stress_eff_n + stiffness * de;
  const MohrCoulombReturn r = mohr_coulomb_return(sigma_tr, params, true);

  has_trial    = true;
  strain_t     = strain;
  stress_eff_t = r.stress;
  plastic_t    = plastic_n + r.plastic_strain_increment;
  failure_t    = r.region != MohrCoulombRegion::elastic;
  trial_region = r.region;

  MaterialResponse out;
  const double ps = suction_pending ? p_s_trial : p_s;
  out.stress      = r.stress + ps * dealii::unit_symmetric_tensor<3>();
  out.tangent     = r.tangent;
  out.ok          = std::isfinite(out.stress.norm());
  return out;
}

void MohrCoulombPoint::commit()
{
  if (suction_pending)
  {
    suction_value   = suction_trial;
    p_s             = p_s_trial;
    suction_pending = false;
  }
  if (!has_trial)
    return;
  strain_n     = strain_t;
  stress_eff_n = stress_eff_t;
  plastic_n    = plastic_t;
  failure_n    = failure_t;
  has_trial    = false;
  if (original.softens())
    update_parameters();
}

void MohrCoulombPoint::revert()
{
  suction_pending = false;
  has_trial       = false;
  trial_region    = MohrCoulombRegion::elastic;
}

MaterialState MohrCoulombPoint::state() const
{
  MaterialState s;
  s.effective_stress   = stress_eff_n;
  s.suction_stress     = p_s;
  s.suction            = suction_value;
  s.utilisation        = mohr_coulomb_utilisation(stress_eff_n, params);
  s.at_failure         = failure_n;
  s.plastic_multiplier = plastic_n;
  return s;
}

namespace
{
constexpr double save_tag     = 7301.0; // identifies a MohrCoulombPoint record, version 1
constexpr unsigned int n_save = 1 + 6 + 6 + 5;
} // namespace

void MohrCoulombPoint::save(std::vector<double> &data) const
{
  data.clear();
  data.reserve(n_save);
  data.push_back(save_tag);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      data.push_back(strain_n[i][j]);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      data.push_back(stress_eff_n[i][j]);
  data.push_back(plastic_n);
  data.push_back(failure_n ? 1.0 : 0.0);
  data.push_back(suction_value);
  data.push_back(p_s);
  data.push_back(reduction_factor);
}

void MohrCoulombPoint::load(const std::vector<double> &data)
{
  if (data.size() != n_save || data[0] != save_tag)
    throw std::invalid_argument(
        "Mohr-Coulomb point: load() got " + std::to_string(data.size()) +
        " numbers that are not a saved Mohr-Coulomb state (expected " +
        std::to_string(n_save) + " starting with the tag 7301)");
  unsigned int k = 1;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      strain_n[i][j] = data[k++];
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      stress_eff_n[i][j] = data[k++];
  plastic_n     = data[k++];
  failure_n     = data[k++] != 0.0;
  suction_value = data[k++];
  p_s           = data[k++];
  set_strength_reduction(data[k++]); // also softens to plastic_n
  has_trial       = false;
  suction_pending = false;
}

std::unique_ptr<MaterialPoint> MohrCoulombPoint::clone() const
{
  return std::make_unique<MohrCoulombPoint>(*this);
}

} // namespace macro
