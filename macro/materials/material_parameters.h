// Parameters of the continuum soil model of the macro solver (.prm subsection
// `Material`) and the factory of the material points that use them.
// Units SI; angles in degrees in the .prm, radians inside the models.
#pragma once

#include <deal.II/base/parameter_handler.h>
#include <macro/material_point.h>
#include <macro/materials/mohr_coulomb.h>
#include <macro/materials/suction_stress.h>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace macro
{
/// Subsection `Material`: elastic constants, Mohr-Coulomb strength of the
/// skeleton (on effective stress), suction stress table, and the phase
/// densities that give the unit weight.
struct MaterialParameters
{
  enum class Model
  {
    linear_elastic, ///< Hooke's law (suction stress has no mechanical effect)
    mohr_coulomb    ///< elastic perfectly plastic Mohr-Coulomb on effective stress
  };

  Model model            = Model::mohr_coulomb;
  double youngs_modulus  = 20e6; ///< E [Pa]
  double poisson_ratio   = 0.3;  ///< nu [-]
  double friction_angle  = 30.0; ///< phi' [deg]
  double cohesion        = 0.0;  ///< c' [Pa]
  double dilatancy_angle = 0.0;  ///< psi [deg]
  /// Friction softening (macro/materials/mohr_coulomb.h); both 0: none.
  double residual_friction_angle  = 0.0; ///< phi_r [deg]
  double softening_plastic_strain = 0.0; ///< kappa_r [-]
  SuctionStress suction_stress;          ///< p_s(s) = s chi(s) [Pa]
  double solid_density        = 2650.0;  ///< rho_s [kg/m^3]
  double porosity             = 0.4;     ///< n [-]
  double degree_of_saturation = 0.0;     ///< S_r [-] (without a table)
  /// Retention curve S_r(s) as (s [Pa], S_r [-]) pairs, suctions strictly
  /// increasing; linear between the pairs, constant beyond the ends; empty:
  /// S_r = degree_of_saturation at every suction.
  std::vector<std::pair<double, double>> saturation_table;
  double water_density = 1000.0; ///< rho_w [kg/m^3]

  /// Declare the entries of subsection `Material` with defaults, ranges and
  /// documentation.
  static void declare_parameters(dealii::ParameterHandler &prm);
  /// Read subsection `Material`; throws std::invalid_argument naming the
  /// entry and the allowed range on values the patterns cannot check
  /// (psi > phi, nu = 0.5, bad suction table).
  void parse_parameters(dealii::ParameterHandler &prm);
  /// Checks of parse_parameters() on the current values.
  void validate() const;

  /// The Mohr-Coulomb parameters in radians.
  MohrCoulombParameters mohr_coulomb() const;
  /// Unit weight gamma = g [(1 - n) rho_s + n S_r rho_w] [N/m^3] for the
  /// gravitational acceleration `gravity` [m/s^2].
  double unit_weight(double gravity = 9.81) const;
  /// S_r(s) [-] at suction s [Pa] >= 0: the saturation table, else the
  /// constant degree_of_saturation.
  double degree_of_saturation_at(double suction) const;
  /// Unit weight at suction s, gamma(s) = g [(1 - n) rho_s + n S_r(s) rho_w]
  /// [N/m^3].
  double unit_weight_at(double suction, double gravity = 9.81) const;
  /// Unit weight at degree of saturation S_r [-] in [0, 1], g [(1 - n) rho_s +
  /// n S_r rho_w] [N/m^3] (a DEM cell's own S_r).
  double unit_weight_at_saturation(double saturation, double gravity = 9.81) const;
  /// Apparent cohesion of the suction stress at suction s, p_s(s) tan(phi)
  /// [Pa] (docs/physics.md §4).
  double apparent_cohesion(double suction) const;
};

/// A material point of the chosen model at suction `suction` [Pa] >= 0, with
/// the initial total stress `initial_stress` [Pa] (tension positive) at zero
/// strain. A Mohr-Coulomb point has its strength reduced by
/// `strength_reduction` F > 0 (tan(phi)/F, c/F, psi <= phi_F; the apparent
/// cohesion p_s tan(phi) is reduced with it) and throws std::invalid_argument
/// if the initial effective stress lies outside the (reduced) surface, unless
/// `project_initial_stress`, which returns it onto the surface. The linear
/// elastic model ignores suction and strength reduction.
std::unique_ptr<MaterialPoint>
make_material_point(const MaterialParameters &parameters,
                    double suction,
                    const Stress3 &initial_stress = Stress3(),
                    double strength_reduction     = 1.0,
                    bool project_initial_stress   = false);
} // namespace macro
