// The constitutive seam of the macro solver: one MaterialPoint per quadrature
// point. Continuum models (macro/) and DEM cells (coupling/) implement it.
//
// Conventions inside macro/: small strain, *tension positive* (the usual FE
// sign); stresses and strains are converted to compression positive in one
// place only, when written for users (output) or handed to DEM (coupling).
// The interface is always 3D: a plane-strain problem passes a strain with
// zz = xz = yz = 0 and reads the out-of-plane stress from the 3D result.
#pragma once

#include <deal.II/base/symmetric_tensor.h>
#include <memory>
#include <string>
#include <vector>

namespace macro
{
using Strain3  = dealii::SymmetricTensor<2, 3>; ///< small strain [-], tension positive
using Stress3  = dealii::SymmetricTensor<2, 3>; ///< stress [Pa], tension positive
using Tangent3 = dealii::SymmetricTensor<4, 3>; ///< d stress / d strain [Pa]

/// Result of a trial evaluation.
struct MaterialResponse
{
  Stress3 stress;   ///< total stress [Pa], tension positive
  Tangent3 tangent; ///< consistent (or chosen) tangent [Pa]
  bool ok = true;   ///< false: the point could not be evaluated (step must be cut)
};

/// State of the last committed step, for the effective-stress check and output.
struct MaterialState
{
  Stress3 effective_stress; ///< sigma' = sigma - p_s I [Pa], tension positive (sigma'_c =
                            ///< sigma_c + p_s I compression positive)
  double suction_stress = 0.0; ///< p_s = s chi [Pa] (>= 0)
  double suction        = 0.0; ///< matric suction s [Pa]
  /// Mohr-Coulomb utilisation of the effective stress: mobilised over
  /// available strength at the same p' and Lode angle; 1 on the envelope.
  double utilisation        = 0.0;
  bool at_failure           = false; ///< on the envelope (plastic) in the last step
  double plastic_multiplier = 0.0;   ///< accumulated plastic strain measure [-]
};

/// One material point. trial() always starts from the committed state, so it
/// may be called any number of times (Newton iterations) before commit() or
/// revert().
class MaterialPoint
{
 public:
  virtual ~MaterialPoint() = default;

  /// Response to the total strain `strain` (tension positive).
  virtual MaterialResponse trial(const Strain3 &strain) = 0;
  /// Accept the last trial as the new committed state.
  virtual void commit() = 0;
  /// Forget every trial since the last commit.
  virtual void revert() = 0;
  /// Committed state for checks and output.
  virtual MaterialState state() const = 0;
  /// Committed state as plain numbers (checkpoints); load() restores it.
  virtual void save(std::vector<double> &data) const = 0;
  virtual void load(const std::vector<double> &data) = 0;
  /// Independent copy (same parameters and committed state).
  virtual std::unique_ptr<MaterialPoint> clone() const = 0;
  /// Extra scalars of the committed state for the field output, in the order
  /// of ProblemSettings::point_field_names (default: none; values missing at
  /// the end are written as 0).
  virtual void output_fields(std::vector<double> &values) const { values.clear(); }
  /// Why the last trial was not ok, in words (default: nothing known).
  virtual std::string last_trial_problem() const { return {}; }
  /// A stage that changes the suction (LoadStage::suction): the matric
  /// suction s [Pa] >= 0 of the following trials. commit() makes it the
  /// committed suction, revert() returns to the committed one, so a trial
  /// path stays restorable. Returns false when the model cannot follow a
  /// suction change (the default); throws std::invalid_argument on s < 0.
  virtual bool set_suction(double suction)
  {
    (void)suction;
    return false;
  }
  /// The point's own degree of saturation S_r [-] in [0, 1] at its current
  /// suction (the one of the last set_suction, else the committed one), for
  /// its unit weight (ProblemSettings::body_force_at_saturation): a DEM cell's
  /// liquid over void volume. Negative (the default): the point has none of
  /// its own, and the unit weight comes from Material's S_r(s) or S_r.
  virtual double degree_of_saturation() const { return -1.0; }
};
} // namespace macro
