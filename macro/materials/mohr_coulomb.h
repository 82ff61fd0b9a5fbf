// Elastoplastic Mohr-Coulomb material point on effective stress (isotropic
// linear elasticity + perfectly plastic Mohr-Coulomb, non-associated flow with
// a dilatancy angle). Return mapping in principal stresses as in
// E. A. de Souza Neto, D. Peric, D. R. J. Owen, "Computational Methods for
// Plasticity", Wiley 2008, section 8.2.2 (Boxes 8.4-8.5, one-vector return to
// the main plane, two-vector returns to the edges, return to the apex), here
// without hardening; consistent tangent from the spectral decomposition
// (ibid. appendix A, derivative of an isotropic tensor function).
//
// Sign conventions (see docs/mohr_coulomb.md):
// * inside macro/ stresses and strains are *tension positive*;
// * the suction stress p_s = s chi(s) >= 0 [Pa] acts as an isotropic
//   compressive pre-stress on the skeleton. In compression-positive notation
//   (Bishop, u_g = 0): sigma'_c = sigma_c + p_s I; in the tension-positive
//   notation used here: sigma' = sigma - p_s I, i.e. sigma = sigma' + p_s I.
//   The skeleton (elasticity and yield) responds to sigma'; the total stress
//   sigma is what the FE solver balances.
// * Yield function in tension-positive ordered principal effective stresses
//   s1 >= s2 >= s3 (de Souza Neto eq. 8.23):
//     f = (s1 - s3) + (s1 + s3) sin(phi) - 2 c cos(phi),
//   identical to the compression-positive form
//     f = (S1 - S3) - (S1 + S3) sin(phi) - 2 c cos(phi), S1 >= S3.
#pragma once

#include <array>
#include <macro/material_point.h>
#include <macro/materials/suction_stress.h>
#include <memory>
#include <optional>
#include <vector>

namespace macro
{
/// Parameters of the Mohr-Coulomb skeleton. Angles in radians.
struct MohrCoulombParameters
{
  double youngs_modulus  = 0.0; ///< E [Pa], > 0
  double poisson_ratio   = 0.0; ///< nu [-], -1 < nu < 0.5
  double friction_angle  = 0.0; ///< phi [rad], 0 < phi < pi/2
  double cohesion        = 0.0; ///< c [Pa], >= 0
  double dilatancy_angle = 0.0; ///< psi [rad], 0 <= psi <= phi (psi = phi: associated)
  /// Friction softening (see the header comment); both 0: none.
  double residual_friction_angle  = 0.0; ///< phi_r [rad], 0 < phi_r <= phi
  double softening_plastic_strain = 0.0; ///< kappa_r [-], > 0 with phi_r

  /// Whether friction softening is on (softening_plastic_strain > 0).
  bool softens() const { return softening_plastic_strain > 0.0; }
  /// The parameters at the accumulated plastic strain `kappa` >= 0: phi,
  /// psi softened as in the header comment; *this when softens() is false.
  MohrCoulombParameters softened(double kappa) const;

  /// Throws std::invalid_argument naming the offending parameter and the
  /// allowed range (angles reported in degrees).
  void validate() const;
  double shear_modulus() const; ///< G = E / (2 (1 + nu)) [Pa]
  double bulk_modulus() const;  ///< K = E / (3 (1 - 2 nu)) [Pa]
  /// Tension-positive mean effective stress of the apex, c cot(phi) [Pa].
  double apex_mean_stress() const;
};

/// Which part of the Mohr-Coulomb surface a return mapping ended on.
enum class MohrCoulombRegion
{
  elastic,    ///< trial stress inside or on the surface
  main_plane, ///< one-vector return to the face s1-s3
  edge_tc,    ///< two-vector return to the edge s1 = s2 (tension positive), i.e.
              ///< triaxial compression (Lode angle 0) in compression positive
  edge_te,    ///< two-vector return to the edge s2 = s3 (tension positive), i.e.
              ///< triaxial extension (Lode angle 60 deg)
  apex        ///< return to the apex p' = c cot(phi) (tension positive)
};

/// Result of one return mapping of a trial effective stress.
struct MohrCoulombReturn
{
  Stress3 stress;   ///< returned effective stress [Pa], tension positive
  Tangent3 tangent; ///< consistent tangent d stress / d strain [Pa]
  MohrCoulombRegion region = MohrCoulombRegion::elastic;
  /// Plastic multipliers of the active planes (main plane first) [-].
  std::array<double, 2> multipliers = {{0.0, 0.0}};
  /// Frobenius norm of the plastic strain increment C^-1 : (trial - stress) [-].
  double plastic_strain_increment = 0.0;
};

/// Mohr-Coulomb yield function f of an effective stress (tension positive)
/// [Pa]; f <= 0 is admissible, f = 0 on the surface.
double mohr_coulomb_yield(const Stress3 &effective_stress,
                          const MohrCoulombParameters &p);

/// Utilisation of an effective stress (tension positive): mobilised over
/// available strength at the same mean stress and Lode angle,
/// u = q / (M(theta) (p' + c cot(phi))) in compression-positive invariants
/// (macro/lode.h); 1 on the surface, 0 for an isotropic state inside; 1 when
/// the available strength is not positive (apex or beyond).
double mohr_coulomb_utilisation(const Stress3 &effective_stress,
                                const MohrCoulombParameters &p);

/// Return mapping of the elastic trial effective stress `trial_stress`
/// (tension positive) onto the Mohr-Coulomb surface, exact (backward Euler)
/// for perfect plasticity with linear elasticity. With `want_tangent` the
/// consistent tangent d stress / d strain is returned (otherwise elastic).
MohrCoulombReturn mohr_coulomb_return(const Stress3 &trial_stress,
                                      const MohrCoulombParameters &p,
                                      bool want_tangent = true);

/// Isotropic elastic stiffness C = 2 G I_sym + lambda 1 x 1 [Pa].
Tangent3 isotropic_stiffness(double youngs_modulus, double poisson_ratio);

/// Mohr-Coulomb material point on effective stress with a constant suction
/// stress p_s (see the header comment for the sign convention). The strain
/// passed to trial() is the total strain since the initial state (tension
/// positive); the initial state has zero strain and the total stress given to
/// set_initial_stress() (zero by default, i.e. sigma' = -p_s I).
class MohrCoulombPoint : public MaterialPoint
{
 public:
  /// `suction` s [Pa] >= 0 and `suction_stress` p_s = s chi(s) [Pa] >= 0.
  /// Throws std::invalid_argument on bad parameters.
  MohrCoulombPoint(const MohrCoulombParameters &parameters,
                   double suction        = 0.0,
                   double suction_stress = 0.0);

  /// Set the committed state to total stress `total_stress` [Pa] (tension
  /// positive, e.g. geostatic) at zero strain, with no plastic history. The
  /// effective stress sigma' = total - p_s I must be admissible (f <= 1e-10
  /// relative); otherwise std::invalid_argument, unless `project` is true, in
  /// which case it is returned onto the surface first.
  void set_initial_stress(const Stress3 &total_stress, bool project = false);

  /// Reduce the strength by the factor F > 0 for strength-reduction
  /// analyses: tan(phi_F) = tan(phi)/F, c_F = c/F, psi_F = min(psi, phi_F),
  /// always from the original parameters (softened to the committed plastic
  /// strain first). Affects subsequent trials only.
  void set_strength_reduction(double factor);

  /// The suction stress curve p_s(s) that set_suction() reads (without it,
  /// set_suction() returns false: the point keeps its constant p_s).
  void set_suction_curve(const SuctionStress &curve) { suction_curve = curve; }
  /// The suction of the following trials, p_s = p_s(s) from the curve; the
  /// effective stress is kept, so the total stress sigma = sigma' + p_s I
  /// follows p_s (a drop in p_s at fixed strain loads the skeleton through
  /// equilibrium). Committed by commit(), undone by revert().
  bool set_suction(double suction) override;

  MaterialResponse trial(const Strain3 &strain) override;
  void commit() override;
  void revert() override;
  MaterialState state() const override;
  void save(std::vector<double> &data) const override;
  void load(const std::vector<double> &data) override;
  std::unique_ptr<MaterialPoint> clone() const override;

  /// Parameters in use (softened to the committed plastic strain, after
  /// strength reduction).
  const MohrCoulombParameters &parameters() const { return params; }
  /// Region of the last trial.
  MohrCoulombRegion last_region() const { return trial_region; }
  /// Committed total strain since the initial state [-], tension positive.
  const Strain3 &committed_strain() const { return strain_n; }

 private:
  MohrCoulombParameters original;             // as given (strength reduction 1)
  MohrCoulombParameters params;               // in use: softened to plastic_n, reduced
  double reduction_factor = 1.0;              // F [-]
  double suction_value    = 0.0;              // s [Pa]
  double p_s              = 0.0;              // suction stress [Pa]
  std::optional<SuctionStress> suction_curve; // p_s(s) for set_suction()
  // suction of the trials since the last commit (set_suction), if changed
  bool suction_pending = false;
  double suction_trial = 0.0; // s [Pa]
  double p_s_trial     = 0.0; // p_s [Pa]
  Tangent3 stiffness;         // [Pa]

  // committed state
  Strain3 strain_n;       // [-]
  Stress3 stress_eff_n;   // effective stress [Pa]
  double plastic_n = 0.0; // accumulated plastic strain norm [-]
  bool failure_n   = false;

  // last trial
  bool has_trial = false;
  Strain3 strain_t;
  Stress3 stress_eff_t;
  double plastic_t               = 0.0;
  bool failure_t                 = false;
  MohrCoulombRegion trial_region = MohrCoulombRegion::elastic;

  // params from original, the committed plastic strain and reduction_factor
  void update_parameters();
};

} // namespace macro
