// Subsections `Micro` and `Coupling` of the DEM points (and the cell entries
// rve shares with Micro, docs/architecture.md "One vocabulary"): defaults parse into
// the documented values, every entry can be set, and bad values are errors
// naming the entry (Patterns for ranges, validate() for the rest).
#include <cmath>
#include <coupling/point/dem_material_point.h>
#include <coupling/point/dem_parameters.h>
#include <coupling/rve/rve_run.h>
#include <deal.II/base/parameter_handler.h>
#include <gtest/gtest.h>
#include <iostream>
#include <sstream>

using namespace coupling;

namespace
{
void declare(dealii::ParameterHandler &prm)
{
  declare_micro_parameters(prm);
  declare_coupling_parameters(prm);
}
} // namespace

TEST(DemParameters, DefaultsMatchTheStructs)
{
  dealii::ParameterHandler prm;
  declare(prm);
  const DemControl c = parse_coupling_parameters(prm);
  const DemControl d;
  EXPECT_DOUBLE_EQ(c.max_inertial_number, d.max_inertial_number);
  EXPECT_DOUBLE_EQ(c.unbalanced_tolerance, d.unbalanced_tolerance);
  EXPECT_DOUBLE_EQ(c.perturbation, d.perturbation);
  EXPECT_NEAR(c.friction_angle, d.friction_angle, 1e-15);
  EXPECT_EQ(c.tangent, d.tangent);
  EXPECT_EQ(c.scheme, d.scheme);
  EXPECT_EQ(c.tangent_update, d.tangent_update);
  EXPECT_DOUBLE_EQ(c.tangent_tolerance, d.tangent_tolerance);
  EXPECT_DOUBLE_EQ(c.tangent_scale, d.tangent_scale);
  EXPECT_EQ(c.max_relaxation_steps, d.max_relaxation_steps);
  EXPECT_EQ(c.relaxation, RelaxationMethod::damping);
  EXPECT_EQ(c.relaxation, d.relaxation);
  EXPECT_DOUBLE_EQ(c.fire.max_time_step_factor, d.fire.max_time_step_factor);
  EXPECT_EQ(c.reuse_trials, d.reuse_trials);
  EXPECT_FALSE(c.reuse_trials);
  const MicroParameters m = parse_micro_parameters(prm);
  EXPECT_EQ(m.packing.n_spheres, 200u);
  EXPECT_EQ(m.rotation, RotationMode::none);
  EXPECT_DOUBLE_EQ(m.contact.friction, 0.5);
  const MicroParameters n; // struct defaults = .prm defaults
  EXPECT_EQ(n.packing.n_spheres, m.packing.n_spheres);
  EXPECT_DOUBLE_EQ(n.packing.size_ratio, m.packing.size_ratio);
  EXPECT_DOUBLE_EQ(n.packing.pressure, m.packing.pressure);
  EXPECT_DOUBLE_EQ(n.contact.youngs_modulus, m.contact.youngs_modulus);
  EXPECT_DOUBLE_EQ(n.cell.safety, m.cell.safety);
  EXPECT_EQ(n.cell.replicate_thin, m.cell.replicate_thin);
  EXPECT_FALSE(m.cell.replicate_thin);
}

TEST(DemParameters, EntriesAreRead)
{
  dealii::ParameterHandler prm;
  declare(prm);
  prm.parse_input_from_string("subsection Coupling\n"
                              "  set Tangent = numerical\n"
                              "  set Perturbation scheme = forward\n"
                              "  set Perturbation = 2e-5\n"
                              "  set Tangent update = step\n"
                              "  set Tangent tolerance = 1e-5\n"
                              "  set Tangent scale = 0.5\n"
                              "  set Friction angle = 35\n"
                              "  set Require equilibrium = true\n"
                              "  set Relaxation = fire\n"
                              "  set FIRE max time step factor = 2\n"
                              "  set Reuse trials = true\n"
                              "end\n"
                              "subsection Micro\n"
                              "  set Number of spheres = 300\n"
                              "  set Rotation = vertical\n"
                              "  set Vertical axis = 2\n"
                              "  set Replicate thin cells = true\n"
                              "end\n");
  const DemControl c = parse_coupling_parameters(prm);
  EXPECT_EQ(c.tangent, TangentType::numerical);
  EXPECT_EQ(c.scheme, PerturbationScheme::forward);
  EXPECT_DOUBLE_EQ(c.perturbation, 2e-5);
  EXPECT_EQ(c.tangent_update, TangentUpdate::step);
  EXPECT_DOUBLE_EQ(c.tangent_tolerance, 1e-5);
  EXPECT_DOUBLE_EQ(c.tangent_scale, 0.5);
  EXPECT_NEAR(c.friction_angle, 35.0 * M_PI / 180.0, 1e-15);
  EXPECT_TRUE(c.require_equilibrium);
  EXPECT_EQ(c.relaxation, RelaxationMethod::fire);
  EXPECT_DOUBLE_EQ(c.fire.max_time_step_factor, 2.0);
  EXPECT_TRUE(c.reuse_trials);
  const MicroParameters m = parse_micro_parameters(prm);
  EXPECT_EQ(m.packing.n_spheres, 300u);
  EXPECT_EQ(m.rotation, RotationMode::vertical);
  EXPECT_EQ(m.vertical_axis, 2u);
  EXPECT_TRUE(m.cell.replicate_thin);
}

TEST(DemParameters, ExtraEffectEntries)
{
  // the extra effects of the contact scenes (coupling/point/scenes.h) in
  // Micro: off by default with the Params defaults, read, the scene chosen
  // from them, an out-of-range value an error naming the entry
  dealii::ParameterHandler prm;
  declare(prm);
  using Rolling           = micro::RollingResistance;
  const MicroParameters d = parse_micro_parameters(prm);
  EXPECT_FALSE(d.effects.any_on());
  EXPECT_DOUBLE_EQ(std::get<Rolling::Params>(d.effects.params).coefficient, 0.0);
  EXPECT_DOUBLE_EQ(std::get<Rolling::Params>(d.effects.params).stiffness_ratio, 1.0);
  const auto scene_of = [](const ExtraEffects &x)
  {
    std::string n;
    with_contact_scene(x,
                       false,
                       [&](auto s)
                       {
                         using S = typename decltype(s)::type;
                         n       = std::is_same_v<S, micro::DryScene>       ? "dry"
                                   : std::is_same_v<S, micro::RollingScene> ? "rolling"
                                                                            : "other";
                       });
    return n;
  };
  EXPECT_EQ(scene_of(d.effects), "dry");
  prm.parse_input_from_string("subsection Micro\n"
                              "  set Rolling resistance coefficient = 0.2\n"
                              "  set Rolling stiffness ratio = 0.5\n"
                              "end\n");
  const MicroParameters m = parse_micro_parameters(prm);
  EXPECT_TRUE(m.effects.on<Rolling>());
  EXPECT_EQ(m.effects.names_on(), "Rolling resistance");
  EXPECT_DOUBLE_EQ(std::get<Rolling::Params>(m.effects.params).coefficient, 0.2);
  EXPECT_DOUBLE_EQ(std::get<Rolling::Params>(m.effects.params).stiffness_ratio, 0.5);
  EXPECT_EQ(scene_of(m.effects), "rolling");
  const auto pp = pair_params<micro::RollingScene>(m.contact, m.effects);
  EXPECT_DOUBLE_EQ(std::get<1>(pp).coefficient, 0.2);
  EXPECT_DOUBLE_EQ(std::get<0>(pp).friction, m.contact.friction);
  EXPECT_ANY_THROW(
      prm.parse_input_from_string("subsection Micro\n"
                                  "  set Rolling resistance coefficient = 1.5\n"
                                  "end\n"));
  prm.parse_input_from_string("subsection Micro\n"
                              "  set Rolling stiffness ratio = 0\n"
                              "end\n");
  try
  {
    (void)parse_micro_parameters(prm);
    ADD_FAILURE() << "stiffness ratio 0 accepted";
  }
  catch (const InputError &e)
  {
    EXPECT_NE(std::string(e.what()).find("Micro/Rolling stiffness ratio"),
              std::string::npos)
        << e.what();
  }
}

TEST(DemParameters, BadValuesNameTheEntry)
{
  dealii::ParameterHandler prm;
  declare(prm);
  EXPECT_ANY_THROW(prm.parse_input_from_string("subsection Coupling\n"
                                               "  set Tangent = exact\n"
                                               "end\n"));
  DemControl c;
  c.perturbation = 0.0;
  try
  {
    c.validate();
    FAIL() << "no error for a zero perturbation";
  }
  catch (const std::invalid_argument &e)
  {
    EXPECT_NE(std::string(e.what()).find("Coupling/Perturbation"), std::string::npos)
        << e.what();
  }
  DemControl d;
  d.unbalanced_tolerance = 1.5;
  EXPECT_THROW(d.validate(), std::invalid_argument);
  EXPECT_THROW(tangent_type("exact"), std::invalid_argument);
  EXPECT_THROW(tangent_update("never"), std::invalid_argument);
  EXPECT_THROW(relaxation_method("kinetic"), std::invalid_argument);
  EXPECT_ANY_THROW(prm.parse_input_from_string("subsection Coupling\n"
                                               "  set FIRE max time step factor = 6\n"
                                               "end\n"));
  DemControl f;
  f.fire.max_time_step_factor = 0.5;
  try
  {
    f.validate();
    FAIL() << "no error for a FIRE time step factor below 1";
  }
  catch (const std::invalid_argument &x)
  {
    EXPECT_NE(std::string(x.what()).find("Coupling/FIRE max time step factor"),
              std::string::npos)
        << x.what();
  }
  DemControl e;
  e.tangent_scale = 0.0;
  EXPECT_THROW(e.validate(), std::invalid_argument);
}

TEST(DemParameters, TemplateCellFollowsTheMicroEntries)
{
  // The template of subsection Micro: 100 spheres, friction 0.3; the
  // generator's own pressure tolerance (1 %) on the packing pressure 50 kPa.
  dealii::ParameterHandler prm;
  declare(prm);
  prm.parse_input_from_string("subsection Micro\n"
                              "  set Number of spheres = 100\n"
                              "  set Friction coefficient = 0.3\n"
                              "end\n");
  const MicroParameters m = parse_micro_parameters(prm);
  micro::PackingReport report;
  const micro::DryCell cell = make_dry_template(m, &report);
  EXPECT_EQ(cell.size(), 100u);
  EXPECT_DOUBLE_EQ(std::get<0>(cell.pair_params()).friction, 0.3);
  EXPECT_NEAR(report.pressure, 50e3, 0.01 * 50e3);
}

TEST(DemParameters, NewNamesAndDeprecatedAliasesAreOneEntry)
{
  // The cell's vocabulary (docs/architecture.md): the envelope's friction angle
  // and cohesion of Coupling and the grains' friction coefficient of Micro,
  // under their names and under the old ones (deprecated aliases, also for set()).
  auto read = [](const std::string &input)
  {
    dealii::ParameterHandler prm;
    declare(prm);
    prm.parse_input_from_string(input);
    return std::make_pair(parse_coupling_parameters(prm), parse_micro_parameters(prm));
  };
  const auto [c_new, m_new] = read("subsection Coupling\n"
                                   "  set Envelope friction angle = 35\n"
                                   "  set Envelope cohesion = 2e3\n"
                                   "end\n"
                                   "subsection Micro\n"
                                   "  set Inter-particle friction coefficient = 0.3\n"
                                   "end\n");
  const auto [c_old, m_old] = read("subsection Coupling\n"
                                   "  set Friction angle = 35\n"
                                   "  set Cohesion = 2e3\n"
                                   "end\n"
                                   "subsection Micro\n"
                                   "  set Friction coefficient = 0.3\n"
                                   "end\n");
  EXPECT_EQ(c_new.friction_angle, 35.0 * M_PI / 180.0);
  EXPECT_EQ(c_new.friction_angle, c_old.friction_angle);
  EXPECT_EQ(c_new.cohesion, 2e3);
  EXPECT_EQ(c_new.cohesion, c_old.cohesion);
  EXPECT_EQ(m_new.contact.friction, 0.3);
  EXPECT_EQ(m_new.contact.friction, m_old.contact.friction);

  dealii::ParameterHandler prm;
  declare(prm);
  prm.enter_subsection("Coupling");
  prm.set("Friction angle", "40");
  EXPECT_EQ(prm.get("Envelope friction angle"), "40");
  prm.leave_subsection();
}

TEST(DemParameters, OneVocabularyForRveAndFe2)
{
  // The DEM cell's shared entries (docs/architecture.md, "One vocabulary"):
  // rve's Packing and Material and fe2's Micro read the same text into the
  // same values; an old name (a deprecated alias) reads as the new one; the
  // deprecated friction coefficient converts and may not be given with the
  // angle.
  const std::string packing = "  set Number of spheres = 300\n"
                              "  set D50 = 2e-5\n"
                              "  set Size ratio = 2.5\n"
                              "  set Seed = 7\n"
                              "  set Target porosity = 0.37\n"
                              "  set Initial solid fraction = 0.2\n";
  dealii::ParameterHandler rve;
  declare_rve_parameters(rve);
  rve.parse_input_from_string("subsection Packing\n" + packing +
                              "  set Packing pressure = 20e3\n"
                              "end\n"
                              "subsection Material\n"
                              "  set Density = 2000\n"
                              "  set Density scaling = 10\n"
                              "  set Inter-particle friction angle = 30\n"
                              "end\n");
  dealii::ParameterHandler fe2;
  declare(fe2);
  fe2.parse_input_from_string("subsection Micro\n" + packing +
                              "  set Packing pressure = 20e3\n"
                              "  set Density = 2000\n"
                              "  set Density scaling = 10\n"
                              "  set Inter-particle friction angle = 30\n"
                              "end\n");
  micro::PackingParameters p_rve;
  rve.enter_subsection("Packing");
  EXPECT_EQ(parse_packing_entries(rve, p_rve), PackingSource::generate);
  rve.leave_subsection();
  rve.enter_subsection("Material");
  const double rho_rve = parse_density_entries(rve);
  const double mu_rve = parse_friction_entries(rve, "Material", CellEntryDefaults::rve());
  rve.leave_subsection();
  const MicroParameters m = parse_micro_parameters(fe2);
  EXPECT_EQ(m.packing.n_spheres, 300u);
  EXPECT_EQ(m.packing.n_spheres, p_rve.n_spheres);
  EXPECT_EQ(m.packing.d50, p_rve.d50);
  EXPECT_EQ(m.packing.size_ratio, p_rve.size_ratio);
  EXPECT_EQ(m.packing.seed, p_rve.seed);
  EXPECT_EQ(m.packing.pressure, 20e3);
  EXPECT_EQ(m.packing.pressure, p_rve.pressure);
  EXPECT_EQ(m.packing.target_porosity, p_rve.target_porosity);
  EXPECT_EQ(m.packing.initial_solid_fraction, 0.2);
  EXPECT_EQ(m.packing.initial_solid_fraction, p_rve.initial_solid_fraction);
  EXPECT_EQ(m.cell.density, 2000.0 * 10.0);
  EXPECT_EQ(m.cell.density, rho_rve);
  EXPECT_EQ(m.contact.friction, std::tan(30.0 * M_PI / 180.0));
  EXPECT_EQ(m.contact.friction, mu_rve);

  // fe2's default angle is atan(0.5): mu = 0.5 exactly, as the coefficient
  // default was; rve's is 26.565 deg, as before
  {
    dealii::ParameterHandler prm;
    declare(prm);
    EXPECT_EQ(parse_micro_parameters(prm).contact.friction, 0.5);
    dealii::ParameterHandler r;
    declare_rve_parameters(r);
    r.enter_subsection("Material");
    EXPECT_EQ(parse_friction_entries(r, "Material", CellEntryDefaults::rve()),
              std::tan(26.565 * M_PI / 180.0));
    r.leave_subsection();
  }

  // old names: the same parsed values
  dealii::ParameterHandler rve_old;
  declare_rve_parameters(rve_old);
  rve_old.parse_input_from_string("subsection Packing\n"
                                  "  set Source = generate\n"
                                  "  set Pressure = 20e3\n"
                                  "end\n"
                                  "subsection Material\n"
                                  "  set Friction angle = 30\n"
                                  "end\n");
  rve_old.enter_subsection("Packing");
  EXPECT_EQ(rve_old.get_double("Packing pressure"), 20e3);
  EXPECT_EQ(rve_old.get("Packing source"), "generate");
  rve_old.leave_subsection();
  rve_old.enter_subsection("Material");
  EXPECT_EQ(parse_friction_entries(rve_old, "Material", CellEntryDefaults::rve()),
            mu_rve);
  rve_old.leave_subsection();

  // the deprecated coefficient (and its older alias) of fe2: used as given,
  // the same value as the angle atan(mu) gives to round-off
  auto micro_of = [](const std::string &micro_entries)
  {
    dealii::ParameterHandler prm;
    declare(prm);
    prm.parse_input_from_string("subsection Micro\n" + micro_entries + "end\n");
    return parse_micro_parameters(prm);
  };
  const double phi = std::atan(0.3) * 180.0 / M_PI;
  const double mu_angle =
      micro_of("  set Inter-particle friction angle = " + std::to_string(phi) + "\n")
          .contact.friction;
  const double mu_new =
      micro_of("  set Inter-particle friction coefficient = 0.3\n").contact.friction;
  const double mu_old = micro_of("  set Friction coefficient = 0.3\n").contact.friction;
  EXPECT_EQ(mu_new, 0.3);
  EXPECT_EQ(mu_old, mu_new);
  EXPECT_NEAR(mu_angle, mu_new, 1e-6);

  // both the angle and the coefficient: an error naming both entries
  try
  {
    (void)micro_of("  set Inter-particle friction angle = 30\n"
                   "  set Friction coefficient = 0.3\n");
    FAIL() << "no error for a friction angle and a friction coefficient";
  }
  catch (const std::invalid_argument &e)
  {
    const std::string w = e.what();
    EXPECT_NE(w.find("Micro/Inter-particle friction angle"), std::string::npos) << w;
    EXPECT_NE(w.find("Micro/Inter-particle friction coefficient"), std::string::npos)
        << w;
  }
  // a bad value names the entry and its range (deal.II's pattern)
  {
    dealii::ParameterHandler prm;
    declare(prm);
    EXPECT_ANY_THROW(prm.parse_input_from_string(
        "subsection Micro\n  set Inter-particle friction angle = 95\nend\n"));
    EXPECT_ANY_THROW(prm.parse_input_from_string(
        "subsection Micro\n  set Inter-particle friction coefficient = -1\nend\n"));
  }
}

TEST(DemParameters, AnAliasAndItsNewNameAreOneEntryWithAWarning)
{
  // An old name and its new one in one file set one entry: the line read
  // last wins, and the old spelling is named in a warning on stderr
  // (deal.II's deprecated alias).
  dealii::ParameterHandler prm;
  declare_rve_parameters(prm);
  std::ostringstream err;
  std::streambuf *const old = std::cerr.rdbuf(err.rdbuf());
  prm.parse_input_from_string("subsection Packing\n"
                              "  set Packing pressure = 30e3\n"
                              "  set Pressure = 20e3\n"
                              "end\n");
  std::cerr.rdbuf(old);
  prm.enter_subsection("Packing");
  EXPECT_EQ(prm.get_double("Packing pressure"), 20e3);
  prm.leave_subsection();
  EXPECT_NE(err.str().find("deprecated spelling"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("Pressure"), std::string::npos) << err.str();
}
