#include <cmath>
#include <macro/materials/linear_elastic.h>
#include <macro/materials/material_parameters.h>
#include <sstream>
#include <stdexcept>

namespace macro
{
namespace
{
constexpr double pi = 3.14159265358979323846;

/// "s1:v1, s2:v2, ..." as pairs; throws std::invalid_argument naming
/// `entry` on a malformed pair, suctions not strictly increasing or < 0, or a
/// degree of saturation outside [0, 1].
std::vector<std::pair<double, double>> parse_saturation_table(const std::string &text,
                                                              const std::string &entry)
{
  std::vector<std::pair<double, double>> table;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
  {
    if (item.find_first_not_of(" \t") == std::string::npos && table.empty() && ss.eof())
      break; // an empty entry
    std::istringstream is(item);
    double s = 0, v = 0;
    char colon = 0;
    std::string rest;
    if (!(is >> s >> colon >> v) || colon != ':' || (is >> rest))
      throw std::invalid_argument(entry + ": '" + item +
                                  "' is not of the form suction:S_r (e.g. "
                                  "\"0:1, 10e3:0.5, 100e3:0.2\")");
    std::ostringstream where;
    where << entry << ": pair " << table.size() + 1 << " (" << s << ":" << v << ")";
    if (!(s >= 0.0) || !std::isfinite(s))
      throw std::invalid_argument(where.str() +
                                  " has a suction < 0 (allowed: s >= 0 Pa)");
    if (!(v >= 0.0 && v <= 1.0))
      throw std::invalid_argument(where.str() +
                                  " has a degree of saturation outside 0 <= S_r <= 1");
    if (!table.empty() && !(s > table.back().first))
      throw std::invalid_argument(where.str() + ": suctions must be strictly increasing");
    table.emplace_back(s, v);
  }
  return table;
}
} // namespace

void MaterialParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  using dealii::Patterns::Anything;
  using dealii::Patterns::Double;
  using dealii::Patterns::Selection;
  prm.enter_subsection("Material");
  prm.declare_entry(
      "Model",
      "mohr coulomb",
      Selection("linear elastic|mohr coulomb"),
      "Constitutive model of the soil skeleton: 'linear elastic' (Hooke) or "
      "'mohr coulomb' (elastic perfectly plastic on effective stress, "
      "non-associated with the dilatancy angle; optional friction softening: "
      "Softening plastic strain).");
  prm.declare_entry("Young modulus",
                    "20e6",
                    Double(0.0),
                    "Young's modulus E of the skeleton [Pa], > 0.");
  prm.declare_entry("Poisson ratio",
                    "0.3",
                    Double(-1.0, 0.5),
                    "Poisson's ratio nu [-], -1 < nu < 0.5.");
  prm.declare_entry("Friction angle",
                    "30",
                    Double(0.0, 90.0),
                    "Effective friction angle phi' [deg], 0 < phi' < 90 (mohr coulomb).");
  prm.declare_entry("Cohesion",
                    "0",
                    Double(0.0),
                    "Effective cohesion c' [Pa], >= 0 (mohr coulomb). Suction adds the "
                    "apparent cohesion p_s tan(phi').");
  prm.declare_entry("Dilatancy angle",
                    "0",
                    Double(0.0, 90.0),
                    "Dilatancy angle psi [deg], 0 <= psi <= phi' (psi = phi': associated "
                    "flow).");
  prm.declare_entry("Residual friction angle",
                    "0",
                    Double(0.0, 90.0),
                    "Friction angle phi_r' reached at Softening plastic strain [deg], "
                    "0 < phi_r' <= phi' with softening; 0: no softening (mohr coulomb).");
  prm.declare_entry(
      "Softening plastic strain",
      "0",
      Double(0.0),
      "Accumulated plastic strain kappa_r (sum of the Frobenius norms of the plastic "
      "strain increments) at which tan(phi') has fallen linearly to tan(phi_r'), "
      "with psi <= phi' on the way [-]; 0: no softening. Each load step uses the "
      "strength of its committed kappa (explicit: first order in the step size).");
  prm.declare_entry(
      "Suction stress table",
      "",
      Anything(),
      "Suction stress p_s = s chi(s) as pairs 'suction:value' [Pa:Pa] separated "
      "by commas, e.g. '0:0, 10e3:8e3, 100e3:30e3'; suctions strictly "
      "increasing and >= 0, values >= 0; linear interpolation, from (0,0) "
      "below the first pair, constant above the last; empty: dry (p_s = 0).");
  prm.declare_entry("Solid density",
                    "2650",
                    Double(0.0),
                    "Density of the solid grains rho_s [kg/m^3], > 0.");
  prm.declare_entry("Porosity", "0.4", Double(0.0, 1.0), "Porosity n [-], 0 <= n < 1.");
  prm.declare_entry("Degree of saturation",
                    "0",
                    Double(0.0, 1.0),
                    "Degree of saturation S_r [-], 0 <= S_r <= 1 (enters the unit weight "
                    "only).");
  prm.declare_entry(
      "Degree of saturation table",
      "",
      Anything(),
      "Retention curve S_r(s) as pairs 'suction:S_r' [Pa:-] separated by commas, "
      "e.g. '0:1, 10e3:0.5, 100e3:0.2'; suctions strictly increasing and >= 0, "
      "0 <= S_r <= 1; linear interpolation, constant beyond the first and last "
      "pairs. Each point's unit weight is g [(1-n) rho_s + n S_r(s) rho_w] at its "
      "suction (a stage that changes the suction changes it). Empty: Degree of "
      "saturation everywhere.");
  prm.declare_entry("Water density",
                    "1000",
                    Double(0.0),
                    "Density of the pore water rho_w [kg/m^3], >= 0.");
  prm.leave_subsection();
}

void MaterialParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Material");
  model =
      prm.get("Model") == "linear elastic" ? Model::linear_elastic : Model::mohr_coulomb;
  youngs_modulus           = prm.get_double("Young modulus");
  poisson_ratio            = prm.get_double("Poisson ratio");
  friction_angle           = prm.get_double("Friction angle");
  cohesion                 = prm.get_double("Cohesion");
  dilatancy_angle          = prm.get_double("Dilatancy angle");
  residual_friction_angle  = prm.get_double("Residual friction angle");
  softening_plastic_strain = prm.get_double("Softening plastic strain");
  const std::string t      = prm.get("Suction stress table");
  solid_density            = prm.get_double("Solid density");
  porosity                 = prm.get_double("Porosity");
  degree_of_saturation     = prm.get_double("Degree of saturation");
  const std::string sr     = prm.get("Degree of saturation table");
  water_density            = prm.get_double("Water density");
  prm.leave_subsection();
  suction_stress   = SuctionStress::parse(t, "Material/Suction stress table");
  saturation_table = parse_saturation_table(sr, "Material/Degree of saturation table");
  validate();
}

void MaterialParameters::validate() const
{
  auto fail = [](const std::string &entry, const double value, const std::string &range)
  {
    std::ostringstream msg;
    msg << "Material/" << entry << " = " << value << " is not allowed (" << range << ")";
    throw std::invalid_argument(msg.str());
  };
  if (!(youngs_modulus > 0.0))
    fail("Young modulus", youngs_modulus, "E > 0 Pa");
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    fail("Poisson ratio", poisson_ratio, "-1 < nu < 0.5");
  if (!(solid_density > 0.0))
    fail("Solid density", solid_density, "rho_s > 0 kg/m^3");
  if (!(porosity >= 0.0 && porosity < 1.0))
    fail("Porosity", porosity, "0 <= n < 1");
  if (!(degree_of_saturation >= 0.0 && degree_of_saturation <= 1.0))
    fail("Degree of saturation", degree_of_saturation, "0 <= S_r <= 1");
  if (!(water_density >= 0.0))
    fail("Water density", water_density, "rho_w >= 0 kg/m^3");
  if (model == Model::mohr_coulomb)
  {
    if (!(friction_angle > 0.0 && friction_angle < 90.0))
      fail("Friction angle", friction_angle, "0 < phi < 90 deg");
    if (!(cohesion >= 0.0))
      fail("Cohesion", cohesion, "c >= 0 Pa");
    if (!(dilatancy_angle >= 0.0 && dilatancy_angle <= friction_angle))
    {
      std::ostringstream r;
      r << "0 <= psi <= Friction angle = " << friction_angle << " deg";
      fail("Dilatancy angle", dilatancy_angle, r.str());
    }
    if (softening_plastic_strain > 0.0 &&
        !(residual_friction_angle > 0.0 && residual_friction_angle <= friction_angle))
    {
      std::ostringstream r;
      r << "0 < phi_r <= Friction angle = " << friction_angle
        << " deg when Softening plastic strain > 0";
      fail("Residual friction angle", residual_friction_angle, r.str());
    }
    if (residual_friction_angle > 0.0 && !(softening_plastic_strain > 0.0))
      fail("Softening plastic strain",
           softening_plastic_strain,
           "kappa_r > 0 when Residual friction angle is set");
  }
}

MohrCoulombParameters MaterialParameters::mohr_coulomb() const
{
  MohrCoulombParameters p;
  p.youngs_modulus           = youngs_modulus;
  p.poisson_ratio            = poisson_ratio;
  p.friction_angle           = friction_angle * pi / 180.0;
  p.cohesion                 = cohesion;
  p.dilatancy_angle          = dilatancy_angle * pi / 180.0;
  p.residual_friction_angle  = residual_friction_angle * pi / 180.0;
  p.softening_plastic_strain = softening_plastic_strain;
  return p;
}

double MaterialParameters::unit_weight(const double gravity) const
{
  return gravity * ((1.0 - porosity) * solid_density +
                    porosity * degree_of_saturation * water_density);
}

double MaterialParameters::degree_of_saturation_at(const double suction) const
{
  if (saturation_table.empty())
    return degree_of_saturation;
  if (suction <= saturation_table.front().first)
    return saturation_table.front().second;
  for (std::size_t k = 1; k < saturation_table.size(); ++k)
    if (suction <= saturation_table[k].first)
    {
      const auto &[s0, v0] = saturation_table[k - 1];
      const auto &[s1, v1] = saturation_table[k];
      return v0 + (v1 - v0) * (suction - s0) / (s1 - s0);
    }
  return saturation_table.back().second;
}

double MaterialParameters::unit_weight_at(const double suction,
                                          const double gravity) const
{
  return gravity * ((1.0 - porosity) * solid_density +
                    porosity * degree_of_saturation_at(suction) * water_density);
}

double MaterialParameters::unit_weight_at_saturation(const double saturation,
                                                     const double gravity) const
{
  return gravity *
         ((1.0 - porosity) * solid_density + porosity * saturation * water_density);
}

double MaterialParameters::apparent_cohesion(const double suction) const
{
  return suction_stress(suction) * std::tan(friction_angle * pi / 180.0);
}

std::unique_ptr<MaterialPoint> make_material_point(const MaterialParameters &parameters,
                                                   const double suction,
                                                   const Stress3 &initial_stress,
                                                   const double strength_reduction,
                                                   const bool project_initial_stress)
{
  parameters.validate();
  if (parameters.model == MaterialParameters::Model::linear_elastic)
    return std::make_unique<LinearElastic>(
        parameters.youngs_modulus, parameters.poisson_ratio, initial_stress);
  auto mp = std::make_unique<MohrCoulombPoint>(
      parameters.mohr_coulomb(), suction, parameters.suction_stress(suction));
  mp->set_suction_curve(parameters.suction_stress);
  if (strength_reduction != 1.0)
    mp->set_strength_reduction(strength_reduction);
  mp->set_initial_stress(initial_stress, project_initial_stress);
  return mp;
}
} // namespace macro
