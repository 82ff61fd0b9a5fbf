#include "coupling/point/dem_parameters.h"

#include "macro/choice.h"

#include <atomic>
#include <cmath>
#include <deal.II/base/utilities.h>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace coupling
{
namespace
{
void check(const bool ok, const std::string &entry, const std::string &range, double v)
{
  if (!ok)
    throw std::invalid_argument(entry + " = " + std::to_string(v) +
                                " is out of range: " + range);
}
constexpr double deg = M_PI / 180.0;

/// A Double pattern that also takes the empty string (an entry that is
/// derived from another one unless it is given).
class OptionalDouble : public dealii::Patterns::PatternBase
{
 public:
  explicit OptionalDouble(const double lower)
      : value(lower)
  {
  }
  bool match(const std::string &s) const override
  {
    return dealii::Utilities::trim(s).empty() || value.match(s);
  }
  std::string description(const OutputStyle style = Machine) const override
  {
    return value.description(style) + " or empty";
  }
  std::unique_ptr<dealii::Patterns::PatternBase> clone() const override
  {
    return std::make_unique<OptionalDouble>(*this);
  }

 private:
  dealii::Patterns::Double value;
};
} // namespace

CellEntryDefaults CellEntryDefaults::rve()
{
  return {"1000", "3", "100e3", "26.565", true};
}

CellEntryDefaults CellEntryDefaults::fe2()
{
  // atan(0.5) in degrees: tan(26.56505117707799 pi / 180) = 0.5 exactly, the
  // friction coefficient fe2 had before its friction was an angle
  return {"200", "2", "50e3", "26.56505117707799", false};
}

void DemControl::validate() const
{
  check(max_inertial_number > 0.0 && max_inertial_number <= 0.1,
        "Coupling/Max inertial number",
        "(0, 0.1]",
        max_inertial_number);
  check(std::isfinite(max_strain_rate),
        "Coupling/Max strain rate",
        "finite [1/s]",
        max_strain_rate);
  check(reference_pressure > 0.0 && std::isfinite(reference_pressure),
        "Coupling/Reference pressure",
        "> 0 [Pa]",
        reference_pressure);
  check(unbalanced_tolerance > 0.0 && unbalanced_tolerance < 1.0,
        "Coupling/Unbalanced force tolerance",
        "(0, 1)",
        unbalanced_tolerance);
  check(max_relaxation_steps >= 1,
        "Coupling/Max relaxation steps",
        ">= 1",
        static_cast<double>(max_relaxation_steps));
  check(check_interval >= 1,
        "Coupling/Check interval",
        ">= 1",
        static_cast<double>(check_interval));
  try
  {
    fire.validate();
  }
  catch (const std::invalid_argument &e)
  {
    throw std::invalid_argument(std::string("Coupling/FIRE max time step factor: ") +
                                e.what());
  }
  check(perturbation > 0.0 && perturbation <= 1e-2,
        "Coupling/Perturbation",
        "(0, 1e-2]",
        perturbation);
  check(algorithmic_perturbation > 0.0 && algorithmic_perturbation <= 1.0,
        "Coupling/Algorithmic perturbation",
        "(0, 1]",
        algorithmic_perturbation);
  check(tangent_tolerance >= 0.0 && tangent_tolerance < 1.0,
        "Coupling/Tangent tolerance",
        "[0, 1)",
        tangent_tolerance);
  check(tangent_scale > 0.0 && tangent_scale <= 10.0,
        "Coupling/Tangent scale",
        "(0, 10]",
        tangent_scale);
  check(friction_angle > 0.0 && friction_angle < M_PI / 2.0,
        "Coupling/Envelope friction angle",
        "(0, 90) degrees (value shown in radians)",
        friction_angle);
  check(cohesion >= 0.0 && std::isfinite(cohesion),
        "Coupling/Envelope cohesion",
        ">= 0 [Pa]",
        cohesion);
  check(tangent_floor >= 0.0 && tangent_floor < 1.0,
        "Coupling/Tangent floor",
        "[0, 1)",
        tangent_floor);
  check(stress_tolerance > 0.0 && stress_tolerance < 1.0,
        "Coupling/Initial stress tolerance",
        "(0, 1)",
        stress_tolerance);
  check(max_preparation_steps >= 1,
        "Coupling/Max preparation steps",
        ">= 1",
        static_cast<double>(max_preparation_steps));
}

MicroParameters::MicroParameters()
{
  packing.n_spheres       = 200;
  packing.d50             = 1e-3;
  packing.size_ratio      = 2.0;
  packing.seed            = 1;
  packing.pressure        = 50e3;
  packing.target_porosity = 0.0;
  contact.youngs_modulus  = 1e8;
  contact.stiffness_ratio = 0.5;
  contact.friction        = 0.5;
  damping.coefficient     = 0.2;
  cell.density            = 2650.0;
  cell.safety             = 0.2;
}

void MicroParameters::validate() const
{
  if (packing_source != PackingSource::generate)
    throw std::invalid_argument("Micro/Packing source = file: only 'generate' is "
                                "available");
  packing.validate();
  contact.validate();
  damping.validate();
  cell.validate();
  if (vertical_axis > 2)
    throw std::invalid_argument("Micro/Vertical axis must be 0, 1 or 2 (got " +
                                std::to_string(vertical_axis) + ")");
}

namespace
{
// The names of the choice-valued entries, in the order of their Selection.
const macro::Choices<TangentType> tangent_choices = {
    {"micromechanical", TangentType::micromechanical},
    {"numerical", TangentType::numerical},
    {"secant", TangentType::secant},
    {"algorithmic", TangentType::algorithmic}};

const macro::Choices<RelaxationMethod> relaxation_choices = {
    {"damping", RelaxationMethod::damping}, {"fire", RelaxationMethod::fire}};

const macro::Choices<TangentUpdate> tangent_update_choices = {
    {"iteration", TangentUpdate::iteration}, {"step", TangentUpdate::step}};

const macro::Choices<PerturbationScheme> scheme_choices = {
    {"forward", PerturbationScheme::forward}, {"central", PerturbationScheme::central}};

const macro::Choices<PackingSource> packing_source_choices = {
    {"generate", PackingSource::generate}, {"file", PackingSource::file}};

const macro::Choices<RotationMode> rotation_choices = {
    {"none", RotationMode::none},
    {"random", RotationMode::random},
    {"vertical", RotationMode::vertical}};

/// Tangent without contacts: the last tangent with contacts (true) or the floor.
const macro::Choices<bool> contactless_choices = {{"floor", false}, {"last", true}};
} // namespace

TangentType tangent_type(const std::string &n)
{
  return macro::parse_choice(n, tangent_choices, "Coupling/Tangent");
}

RelaxationMethod relaxation_method(const std::string &n)
{
  return macro::parse_choice(n, relaxation_choices, "Coupling/Relaxation");
}

TangentUpdate tangent_update(const std::string &n)
{
  return macro::parse_choice(n, tangent_update_choices, "Coupling/Tangent update");
}

std::string to_string(const TangentType t)
{
  return macro::choice_name(t, tangent_choices);
}

PerturbationScheme perturbation_scheme(const std::string &n)
{
  return macro::parse_choice(n, scheme_choices, "Coupling/Perturbation scheme");
}

PackingSource packing_source(const std::string &n)
{
  return macro::parse_choice(n, packing_source_choices, "Packing source");
}

RotationMode rotation_mode(const std::string &n)
{
  return macro::parse_choice(n, rotation_choices, "Micro/Rotation");
}

void declare_contact_entries(dealii::ParameterHandler &prm)
{
  using namespace dealii::Patterns;
  prm.declare_entry("Young modulus",
                    "1e8",
                    Double(0.0),
                    "Contact modulus E, kn = 2 E R1 R2 / (R1 + R2) [Pa].");
  prm.declare_entry("Stiffness ratio", "0.5", Double(0.0, 10.0), "ks / kn [-].");
  prm.declare_entry(
      "Damping", "0.2", Double(0.0, 0.999), "Local non-viscous damping coefficient [-].");
}

void declare_packing_entries(dealii::ParameterHandler &prm, const CellEntryDefaults &d)
{
  using namespace dealii::Patterns;
  prm.declare_entry("Packing source",
                    "generate",
                    Selection(d.file_source ? "generate|file" : "generate"),
                    d.file_source
                        ? "generate: random cloud compressed isotropically to "
                          "'Packing pressure'; file: read the HDF5 packing 'File'."
                        : "Where the template packing comes from: generate (micro's "
                          "packing generator with the entries below).");
  prm.declare_entry("Number of spheres",
                    d.n_spheres,
                    Integer(2, 10000000),
                    "Number of spheres of a generated packing (per cell) [-].");
  prm.declare_entry("Seed",
                    "1",
                    Integer(0),
                    "Seed of the packing generator (same seed, same packing).");
  prm.declare_entry("D50", "1e-3", Double(1e-9), "Median diameter [m].");
  prm.declare_entry("Size ratio",
                    d.size_ratio,
                    Double(1, 20),
                    "D_max / D_min; diameters uniform in [D_min, D_max] [-].");
  prm.declare_entry("Packing pressure",
                    d.packing_pressure,
                    Double(1e-3),
                    "Isotropic pressure to which the generated packing is compressed "
                    "[Pa].");
  prm.declare_entry("Target porosity",
                    "0",
                    Double(0, 0.9),
                    "Porosity reached by lowering friction during compression (0: none; "
                    "the achieved value is reported) [-].");
  prm.declare_entry("Initial solid fraction",
                    "0.1",
                    Double(0.001, 0.3),
                    "Solid fraction of the random cloud before compression [-].");
}

PackingSource parse_packing_entries(dealii::ParameterHandler &prm,
                                    micro::PackingParameters &p)
{
  p.n_spheres              = prm.get_integer("Number of spheres");
  p.seed                   = prm.get_integer("Seed");
  p.d50                    = prm.get_double("D50");
  p.size_ratio             = prm.get_double("Size ratio");
  p.pressure               = prm.get_double("Packing pressure");
  p.target_porosity        = prm.get_double("Target porosity");
  p.initial_solid_fraction = prm.get_double("Initial solid fraction");
  return packing_source(prm.get("Packing source"));
}

void declare_density_entries(dealii::ParameterHandler &prm)
{
  using namespace dealii::Patterns;
  prm.declare_entry("Density", "2650", Double(1), "Solid density [kg/m^3].");
  prm.declare_entry("Density scaling",
                    "1",
                    Double(1),
                    "Factor on all masses (quasi-static speed-up; the inertial number "
                    "is reported with the scaled density) [-].");
}

double parse_density_entries(dealii::ParameterHandler &prm, double *nominal)
{
  const double rho = prm.get_double("Density");
  if (nominal)
    *nominal = rho;
  return rho * prm.get_double("Density scaling");
}

void declare_time_step_entries(dealii::ParameterHandler &prm)
{
  prm.declare_entry("Time step safety",
                    "0.2",
                    dealii::Patterns::Double(1e-4, 1),
                    "Time step = safety x min sqrt(m/kn) [-].");
}

void declare_friction_entries(dealii::ParameterHandler &prm, const CellEntryDefaults &d)
{
  prm.declare_entry("Inter-particle friction angle",
                    d.friction_angle,
                    dealii::Patterns::Double(0, 89),
                    "Inter-particle friction angle phi_mu [deg], mu = tan(phi_mu) "
                    "(26.565 = tan^-1 0.5 to 5 digits; 26.56505117707799: mu = 0.5 "
                    "exactly).");
  prm.declare_entry("Inter-particle friction coefficient",
                    "",
                    OptionalDouble(0.0),
                    "Deprecated: use Inter-particle friction angle. The inter-particle "
                    "Coulomb coefficient mu [-], used as given when set (then the angle "
                    "must stay at its default); empty: mu = tan(Inter-particle friction "
                    "angle).");
}

double parse_friction_entries(dealii::ParameterHandler &prm,
                              const std::string &subsection,
                              const CellEntryDefaults &d)
{
  const std::string angle_entry = subsection + "/Inter-particle friction angle";
  const std::string mu_entry    = subsection + "/Inter-particle friction coefficient";
  const double angle            = prm.get_double("Inter-particle friction angle");
  const std::string mu_text =
      dealii::Utilities::trim(prm.get("Inter-particle friction coefficient"));
  if (mu_text.empty())
    return std::tan(angle * M_PI / 180.0);
  if (angle != dealii::Utilities::string_to_double(d.friction_angle))
    throw std::invalid_argument(angle_entry + " = " +
                                prm.get("Inter-particle friction angle") + " and " +
                                mu_entry + " = " + mu_text +
                                " are both given: give one, the angle [deg] (the "
                                "coefficient is deprecated)");
  static std::atomic<bool> warned{false};
  if (!warned.exchange(true))
    std::cerr << "warning: " << mu_entry << " is deprecated: use " << angle_entry
              << " [deg] (mu = tan of it); the coefficient " << mu_text
              << " is used as given\n";
  return dealii::Utilities::string_to_double(mu_text);
}

void declare_coupling_parameters(dealii::ParameterHandler &prm)
{
  using namespace dealii::Patterns;
  prm.enter_subsection("Coupling");
  prm.declare_entry("Max inertial number",
                    "1e-3",
                    Double(0.0, 0.1),
                    "Bound on the inertial number I = rate d_mean sqrt(rho/p) while a "
                    "strain increment is imposed on a DEM cell [-]; the strain rate "
                    "follows from it (quasi-static: <= 1e-3).");
  prm.declare_entry("Max strain rate",
                    "0",
                    Double(0.0),
                    "Additional cap on the strain rate |D| of the imposed increments "
                    "[1/s]; 0: only the inertial number bound.");
  prm.declare_entry("Reference pressure",
                    "1e3",
                    Double(0.0),
                    "Floor of the mean stress p used in the inertial-number rate bound "
                    "[Pa] (a cell without contacts has p = 0).");
  prm.declare_entry("Unbalanced force tolerance",
                    "1e-4",
                    Double(0.0, 1.0),
                    "Equilibrium of a cell after an increment: mean resultant force over "
                    "mean contact force below this [-].");
  prm.declare_entry("Max relaxation steps",
                    "50000",
                    Integer(1),
                    "DEM steps allowed to reach equilibrium after an increment [-].");
  prm.declare_entry("Check interval",
                    "25",
                    Integer(1),
                    "DEM steps between equilibrium checks during relaxation [-].");
  prm.declare_entry("Relaxation",
                    "damping",
                    Selection(macro::choice_names(relaxation_choices)),
                    "How a cell is relaxed after its strain increment: damping (DEM "
                    "steps with the local damping of Micro/Damping alone) or fire (the "
                    "same steps plus FIRE, Bitzek et al. 2006: the velocities are mixed "
                    "towards the out-of-balance forces and frozen when the power f.v "
                    "turns negative; docs/coupling.md).");
  prm.declare_entry("FIRE max time step factor",
                    "1",
                    Double(1.0, 5.0),
                    "Relaxation = fire: largest DEM time step during the relaxation as "
                    "a multiple of the cell's time step [-] (1: fixed time step; it "
                    "must stay below the critical time step min sqrt(m/k)).");
  prm.declare_entry(
      "Reuse trials",
      "false",
      Bool(),
      "true: a trial starts from the cell of the previous trial of the "
      "same load step (Newton iteration) when its strain is nearer than the "
      "committed one, and imposes only the difference; false: every trial "
      "restarts from the committed cell (docs/coupling.md §Reuse).");
  prm.declare_entry("Require equilibrium",
                    "false",
                    Bool(),
                    "true: a cell that does not reach the tolerance within the max "
                    "relaxation steps reports failure (ok = false, the FE step is cut); "
                    "false: its stress is used and a warning is counted.");
  prm.declare_entry("Tangent",
                    "micromechanical",
                    Selection(macro::choice_names(tangent_choices)),
                    "Tangent of the DEM point: micromechanical (affine contact "
                    "stiffness, an upper bound), numerical (strain perturbations of the "
                    "cell), secant (micromechanical scaled by the secant ratio of the "
                    "last committed increment), algorithmic (forward differences of the "
                    "step's strain increment replayed from the committed cell: the "
                    "Jacobian of the trial itself, what Newton needs; 6 extra trials per "
                    "trial, 4 in plane strain; always per iteration).");
  prm.declare_entry("Perturbation scheme",
                    "central",
                    Selection(macro::choice_names(scheme_choices)),
                    "Finite differences of the numerical tangent: forward (6 perturbed "
                    "relaxations) or central (12).");
  prm.declare_entry("Perturbation",
                    "1e-5",
                    Double(0.0, 1e-2),
                    "Strain perturbation h of the numerical tangent [-].");
  prm.declare_entry("Algorithmic perturbation",
                    "1e-2",
                    Double(0.0, 1.0),
                    "Algorithmic tangent: perturbation h = max(Perturbation, this x "
                    "|d_eps|) of the trial's increment d_eps since the commit [-] (the "
                    "DEM response is rough below ~1e-3 |d_eps|: benchmarks/"
                    "trial_roughness.cc).");
  prm.declare_entry("Tangent update",
                    "iteration",
                    Selection(macro::choice_names(tangent_update_choices)),
                    "Where the tangent is evaluated: iteration (at the trial cell, in "
                    "every trial) or step (at the committed, relaxed cell, once per load "
                    "step at its first trial, reused in every Newton iteration and step "
                    "cut until the next commit; with Tangent = numerical the strain "
                    "perturbations of the relaxed cell cost once per step).");
  prm.declare_entry(
      "Tangent tolerance",
      "0",
      Double(0.0, 1.0),
      "Unbalanced force tolerance of the perturbed runs of the numerical "
      "tangent [-]; 0: Unbalanced force tolerance. A tighter value than the "
      "trials' tolerance keeps the relaxation drift out of the tangent.");
  prm.declare_entry(
      "Tangent scale",
      "1",
      Double(0.0, 10.0),
      "Factor on the micromechanical (affine) tangent and the secant "
      "tangent [-] (1: the affine upper bound as derived; e.g. 0.5: a fixed "
      "softening towards the relaxed response). Not applied to numerical.");
  prm.declare_entry("Envelope friction angle",
                    "30",
                    Double(0.0, 90.0),
                    "Friction angle of the cells' dry Mohr-Coulomb envelope of the "
                    "utilisation output [deg] (from a calibration run; not the "
                    "inter-particle angle of Micro).");
  prm.declare_alias("Envelope friction angle", "Friction angle", true);
  prm.declare_entry(
      "Envelope cohesion", "0", Double(0.0), "Cohesion of the dry envelope [Pa].");
  prm.declare_alias("Envelope cohesion", "Cohesion", true);
  prm.declare_entry("Tangent floor",
                    "1e-3",
                    Double(0.0, 1.0),
                    "Isotropic stiffness returned by a cell without contacts, as a "
                    "fraction of the initial affine bulk and shear moduli [-].");
  prm.declare_entry(
      "Tangent without contacts",
      "floor",
      Selection(macro::choice_names(contactless_choices)),
      "Tangent of a committed cell that has no contacts: floor (Tangent "
      "floor x the initial moduli) or last (the isotropic part of the last "
      "committed tangent with contacts, x Tangent scale; for Macro/Solution "
      "strategy = impl-ex, whose matrix is the committed one).");
  prm.declare_entry("Initial stress tolerance",
                    "0.01",
                    Double(0.0, 1.0),
                    "Preparation of the initial state: max |sigma_ij - target_ij| over "
                    "the largest target component [-].");
  prm.declare_entry(
      "Max preparation steps",
      "500000",
      Integer(1),
      "DEM steps allowed to bring a template cell to its initial state [-].");
  prm.leave_subsection();
}

DemControl parse_coupling_parameters(dealii::ParameterHandler &prm)
{
  DemControl c;
  prm.enter_subsection("Coupling");
  c.max_inertial_number       = prm.get_double("Max inertial number");
  c.max_strain_rate           = prm.get_double("Max strain rate");
  c.reference_pressure        = prm.get_double("Reference pressure");
  c.unbalanced_tolerance      = prm.get_double("Unbalanced force tolerance");
  c.max_relaxation_steps      = prm.get_integer("Max relaxation steps");
  c.check_interval            = prm.get_integer("Check interval");
  c.require_equilibrium       = prm.get_bool("Require equilibrium");
  c.relaxation                = relaxation_method(prm.get("Relaxation"));
  c.reuse_trials              = prm.get_bool("Reuse trials");
  c.fire.max_time_step_factor = prm.get_double("FIRE max time step factor");
  c.tangent                   = tangent_type(prm.get("Tangent"));
  c.scheme                    = perturbation_scheme(prm.get("Perturbation scheme"));
  c.perturbation              = prm.get_double("Perturbation");
  c.algorithmic_perturbation  = prm.get_double("Algorithmic perturbation");
  c.tangent_update            = tangent_update(prm.get("Tangent update"));
  c.tangent_tolerance         = prm.get_double("Tangent tolerance");
  c.tangent_scale             = prm.get_double("Tangent scale");
  c.friction_angle            = prm.get_double("Envelope friction angle") * deg;
  c.cohesion                  = prm.get_double("Envelope cohesion");
  c.tangent_floor             = prm.get_double("Tangent floor");
  c.contactless_last_tangent  = macro::parse_choice(prm.get("Tangent without contacts"),
                                                   contactless_choices,
                                                   "Coupling/Tangent without contacts");
  c.stress_tolerance          = prm.get_double("Initial stress tolerance");
  c.max_preparation_steps     = prm.get_integer("Max preparation steps");
  prm.leave_subsection();
  c.validate();
  return c;
}

void declare_micro_parameters(dealii::ParameterHandler &prm)
{
  using namespace dealii::Patterns;
  prm.enter_subsection("Micro");
  const CellEntryDefaults d = CellEntryDefaults::fe2();
  declare_packing_entries(prm, d);
  declare_contact_entries(prm);
  declare_friction_entries(prm, d);
  prm.declare_alias("Inter-particle friction coefficient", "Friction coefficient", true);
  declare_density_entries(prm);
  declare_time_step_entries(prm);
  prm.declare_entry(
      "Replicate thin cells",
      "false",
      Bool(),
      "A cell compressed until it is too thin for its neighbour search (smallest "
      "width <= 2 x (2 r_max + range + skin)) is doubled along its thin direction "
      "(micro::Cell::replicate: the same periodic system with twice the spheres, "
      "stress unchanged) instead of failing, up to 8 x the spheres of the template; "
      "false: the point fails, as before.");
  prm.declare_entry("Rotation",
                    "none",
                    Selection(macro::choice_names(rotation_choices)),
                    "Rotation of the prepared template per Gauss point: none, random "
                    "(uniform; isotropic initial states only) or vertical (about the "
                    "vertical axis; keeps a K0 state).");
  prm.declare_entry("Rotation seed", "1", Integer(0), "Seed of the rotations [-].");
  prm.declare_entry("Vertical axis",
                    "1",
                    Integer(0, 2),
                    "Index of the vertical axis (0 x, 1 y, 2 z) [-].");
  declare_effect_entries(prm);
  prm.leave_subsection();
}

MicroParameters parse_micro_parameters(dealii::ParameterHandler &prm)
{
  MicroParameters m;
  prm.enter_subsection("Micro");
  m.packing_source          = parse_packing_entries(prm, m.packing);
  m.contact.youngs_modulus  = prm.get_double("Young modulus");
  m.contact.stiffness_ratio = prm.get_double("Stiffness ratio");
  m.contact.friction    = parse_friction_entries(prm, "Micro", CellEntryDefaults::fe2());
  m.damping.coefficient = prm.get_double("Damping");
  m.cell.density        = parse_density_entries(prm);
  m.cell.safety         = prm.get_double("Time step safety");
  m.cell.replicate_thin = prm.get_bool("Replicate thin cells");
  m.rotation            = rotation_mode(prm.get("Rotation"));
  m.rotation_seed       = prm.get_integer("Rotation seed");
  m.vertical_axis       = prm.get_integer("Vertical axis");
  m.effects             = parse_effect_entries(prm, "Micro");
  prm.leave_subsection();
  m.validate();
  return m;
}

} // namespace coupling
