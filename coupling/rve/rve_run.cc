#include "coupling/rve/rve_run.h"

#include "coupling/app/cli.h"
#include "coupling/app/provenance.h"
#include "coupling/app/run_log.h"
#include "coupling/calibration/cell_tests.h"
#include "coupling/calibration/dry_calibration.h"
#include "coupling/io/cell_state_io.h"
#include "coupling/io/checkpoint.h"
#include "coupling/io/csv_units.h"
#include "coupling/io/hdf5_file.h"
#include "coupling/io/packing_io.h"
#include "coupling/io/particle_output.h"
#include "coupling/point/dem_parameters.h"
#include "coupling/point/scenes.h"
#include "coupling/rve/rve_lode.h"
#include "coupling/rve/rve_wet.h"
#include "macro/atomic_file.h"
#include "macro/choice.h"
#include "micro/capillary/suction.h"
#include "micro/packing.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace coupling
{
namespace fs = std::filesystem;
using micro::Mat3;

namespace
{
// The names of the choice-valued entries, in the order of their Selection
// (Loading/Path and Loading/Calibration test: coupling/calibration/loading_path.cc).
/// Cell/Boundary: walls (true) or periodic (false).
const macro::Choices<bool> boundary_choices = {{"periodic", false}, {"walls", true}};

const macro::Choices<micro::ServoStress> servo_stress_choices = {
    {"total", micro::ServoStress::total}, {"contact", micro::ServoStress::contact}};

/// rve's subsection `Packing`.
void declare_rve_packing_entries(dealii::ParameterHandler &prm)
{
  using dealii::Patterns::FileName;
  prm.enter_subsection("Packing");
  const CellEntryDefaults d = CellEntryDefaults::rve();
  declare_packing_entries(prm, d);
  prm.declare_alias("Packing source", "Source", true);
  prm.declare_alias("Packing pressure", "Pressure", true);
  prm.declare_entry("File",
                    "",
                    FileName(FileName::input),
                    "HDF5 packing to load when Packing source = file (written by 'Save "
                    "as').");
  prm.declare_entry("Save as",
                    "",
                    FileName(FileName::output),
                    "If not empty: file name (in Output/Directory) of the HDF5 packing "
                    "used, saved after a successful run.");
  // 'final' lets a packing prepared under one scene (e.g. consolidated with
  // capillary bridges) be loaded by another (sheared dry): the fabric of the
  // first without its forces.
  prm.declare_entry("Save state",
                    "initial",
                    dealii::Patterns::Selection("initial|final"),
                    "Which packing 'Save as' writes: initial (the packing the path "
                    "started from, as loaded or generated; wall box: after the wall "
                    "compaction and wetting) or final (the cell at the end of the "
                    "loading path, after consolidation and loading; not with "
                    "Loading/Path = calibration).");
  prm.leave_subsection();
}

/// rve's subsection `Material`.
void declare_rve_material_entries(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Material");
  const CellEntryDefaults d = CellEntryDefaults::rve();
  declare_density_entries(prm);
  declare_contact_entries(prm);
  declare_friction_entries(prm, d);
  prm.declare_alias("Inter-particle friction angle", "Friction angle", true);
  declare_effect_entries(prm);
  prm.leave_subsection();
}

/// rve's subsection `Cell`.
void declare_rve_cell_entries(dealii::ParameterHandler &prm)
{
  using dealii::Patterns::Double;
  using dealii::Patterns::Selection;
  prm.enter_subsection("Cell");
  prm.declare_entry(
      "Boundary",
      "periodic",
      Selection(macro::choice_names(boundary_choices)),
      "periodic: the deforming periodic cell; walls: six rigid frictionless "
      "walls around the generated (or loaded) packing (micro/walls.h, "
      "docs/rve.md 'Wall box'): stresses are wall forces over the current "
      "wall areas, strains from the wall positions. Simple shear needs "
      "periodic.");
  prm.declare_entry("Host factor",
                    "1.5",
                    Double(1.05, 4),
                    "walls: the periodic host cell is this factor times the initial box "
                    "(plus a margin of the search range); the box may not grow beyond "
                    "it [-].");
  prm.declare_entry(
      "Wall compaction friction",
      "-1",
      Double(-1, 10),
      "walls: before consolidation the box is compressed, dry, to "
      "Packing/Packing pressure with this inter-particle friction coefficient "
      "tan(phi), then friction is restored and the box re-equilibrated "
      "(the packing's loose layer along the new walls densifies; a wet "
      "scene is wetted after). -1: the friction the generator lowered to "
      "reach Packing/Target porosity (a loaded packing: the material "
      "friction, i.e. no low-friction stage) [-].");
  prm.leave_subsection();
}

/// rve's subsection `Loading`.
void declare_rve_loading_entries(dealii::ParameterHandler &prm)
{
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::List;
  using dealii::Patterns::Selection;
  prm.enter_subsection("Loading");
  prm.declare_entry("Path",
                    "triaxial",
                    Selection(loading_path_names()),
                    "isotropic: eps_xx = eps_yy = eps_zz rate imposed; triaxial: "
                    "sigma_xx = sigma_zz held at the confining pressure, eps_yy rate "
                    "imposed; plane strain: sigma_xx held, eps_zz = 0, eps_yy rate "
                    "imposed (biaxial); simple shear: dv_x/dy imposed, sigma_yy = "
                    "sigma_zz held, eps_xx = 0; calibration: the 'Calibration test' at "
                    "each 'Calibration pressures' and a Mohr-Coulomb fit; suction: "
                    "the suction goes from Capillary bridges/Suction through each "
                    "'Suction path' value in 'Suction steps' equal steps per leg, "
                    "at the constant total isotropic stress 'Confining pressure' "
                    "(the consolidation servo), relaxed at every step (wet periodic "
                    "cells only).");
  prm.declare_entry(
      "Confining pressure",
      "100e3",
      Double(1e-3),
      "Held stress of triaxial / simple shear, consolidation pressure [Pa].");
  prm.declare_entry("Strain rate",
                    "0",
                    Double(0),
                    "Imposed rate (compression positive): eps_yy rate (triaxial), each "
                    "normal rate (isotropic), dv_x/dy (simple shear) [1/s]; 0: from "
                    "'Inertial number'.");
  prm.declare_entry("Inertial number",
                    "2.5e-4",
                    Double(1e-7, 0.1),
                    "Used when Strain rate = 0: rate = I sqrt(p/rho)/d_mean [-].");
  prm.declare_entry("Target strain",
                    "0.15",
                    Double(1e-6, 10),
                    "End of the path: eps_yy (triaxial, plane strain), volumetric strain "
                    "(isotropic), "
                    "gamma (simple shear) [-].");
  prm.declare_entry("Suction path",
                    "",
                    List(Double(0), 0, 1000),
                    "Path = suction: the suctions reached in turn from Capillary "
                    "bridges/Suction, e.g. '10e3, 100e3' for a wetting-drying cycle "
                    "from 100 kPa [Pa]. Each must be covered by the bridge table (s* = "
                    "s R / gamma in its range for every radius), checked before any "
                    "work.");
  prm.declare_entry("Suction steps",
                    "10",
                    Integer(1, 100000),
                    "Path = suction: equal suction steps per leg of 'Suction path'; "
                    "the cell is relaxed at the held stress after each (every "
                    "|sigma_ii - p*|/p* and the unbalanced force ratio below "
                    "Control/Consolidation tolerance) and writes one history row [-].");
  prm.declare_entry("Calibration pressures",
                    "50e3, 100e3, 200e3",
                    List(Double(1e-3), 2, 20),
                    "Confining pressures of the calibration tests [Pa].");
  prm.declare_entry("Calibration test",
                    "triaxial",
                    Selection(calibration_test_names()),
                    "calibration: triaxial compression (fit of the peaks (p, q)) or "
                    "plane strain (fit of the in-plane peaks (s, t)).");
  prm.leave_subsection();
}

/// rve's subsection `Control`.
void declare_rve_control_entries(dealii::ParameterHandler &prm)
{
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;
  prm.enter_subsection("Control");
  prm.declare_entry("Servo gain",
                    "0.05",
                    Double(1e-6, 1),
                    "Fraction of the stress error corrected per step [-].");
  prm.declare_entry("Max strain rate",
                    "0",
                    Double(0),
                    "Cap of servoed strain rates [1/s]; 0: 1e-4 per time step while "
                    "consolidating, 10 x the loading rate while loading.");
  declare_time_step_entries(prm);
  prm.declare_entry(
      "Skin factor", "0.3", Double(0.01, 2), "Verlet skin / mean radius [-].");
  prm.declare_entry("Max skew",
                    "0.75",
                    Double(0.51, 5),
                    "Cell re-map when |a_i.a_j|/|a_i|^2 exceeds this [-].");
  prm.declare_entry("Consolidation tolerance",
                    "0.01",
                    Double(1e-6, 0.5),
                    "Consolidation ends when every |sigma_ii - p*|/p* and the "
                    "unbalanced force ratio are below this [-].");
  prm.declare_entry("Max steps",
                    "100000000",
                    Integer(1),
                    "A stage that needs more steps is an error (nothing is written).");
  prm.declare_entry("Servo interval",
                    "1",
                    Integer(1, 1000),
                    "Steps between servo updates (stress measured, strain rates re-set; "
                    "the rate is divided by it so each update corrects 'Servo gain' of "
                    "the error). A measured step of a wet scene evaluates every bridge's "
                    "stress tensors: 10 makes examples/rve/triaxial_wet.prm 4x faster, "
                    "but the held stress then drifts by ~15 % at I = 1e-3 [-].");
  prm.declare_entry("Servo stress",
                    "total",
                    Selection(macro::choice_names(servo_stress_choices)),
                    "Stress the servo holds (consolidation and the stress-controlled "
                    "components of the path): total = Love-Weber stress of all forces "
                    "(what a boundary carries; a triaxial at 10 kPa confinement has "
                    "10 kPa of total lateral stress), contact = sigma_c, the stress of "
                    "the contact forces alone (the same in a dry scene).");
  prm.leave_subsection();
}

/// rve's subsection `Output`.
void declare_rve_output_entries(dealii::ParameterHandler &prm)
{
  using dealii::Patterns::Bool;
  using dealii::Patterns::FileName;
  using dealii::Patterns::Integer;
  prm.enter_subsection("Output");
  prm.declare_entry("Directory",
                    "out/rve",
                    FileName(FileName::output),
                    "Directory that receives history.csv, summary.json and the used "
                    "parameters.");
  prm.declare_entry("History rows",
                    "400",
                    Integer(2, 10000000),
                    "Approximate number of rows of history.csv over the loading path.");
  prm.declare_entry("Progress",
                    "true",
                    Bool(),
                    "Progress line with ETA on stderr (refreshed in place on a "
                    "terminal, else a line every 10 s).");
  prm.declare_entry("Checkpoint interval",
                    "200000",
                    Integer(0),
                    "Write checkpoint.h5 (the cell and the history so far) every this "
                    "many DEM steps of the loading path (0: never); rve FILE.prm "
                    "--restart DIR continues from it and ends as the uninterrupted run. "
                    "Periodic cells and one loading path only (not Loading/Path = "
                    "calibration, not Cell/Boundary = walls); removed when the run "
                    "finishes.");
  prm.declare_entry("Particle interval",
                    "0",
                    Integer(0),
                    "0: off. N > 0: write the cell for ParaView (spheres, contacts "
                    "and bridges as lines, the box; VTU files with .pvd time series) "
                    "at every N-th history row (rows 0, N, 2N, ...) and the last, "
                    "into Output/Directory/particles (calibration: particles_K, one "
                    "per test). Files and arrays: docs/rve.md, Particle output.");
  prm.leave_subsection();
}

} // namespace

void declare_rve_parameters(dealii::ParameterHandler &prm)
{
  declare_rve_packing_entries(prm);
  declare_rve_material_entries(prm);
  declare_rve_cell_entries(prm);
  declare_rve_loading_entries(prm);
  declare_rve_control_entries(prm);
  declare_bridge_parameters(prm);
  declare_rve_output_entries(prm);
}

micro::ServoStress servo_stress(const std::string &name)
{
  return macro::parse_choice(name, servo_stress_choices, "Control/Servo stress");
}

std::string to_string(const micro::ServoStress s)
{
  return macro::choice_name(s, servo_stress_choices);
}

namespace
{
/// Output files of a run, kept in memory until commit() writes each under a
/// hidden temporary name (.rve.NAME.tmp) and renames them, so that a run that
/// fails or is killed never leaves a result file half-written or empty: a
/// killed run leaves at most hidden temporaries, removed by the next run in
/// that directory.
class OutputSet
{
 public:
  explicit OutputSet(const fs::path &dir)
      : dir_(dir)
  {
    std::error_code ec;
    for (const auto &e : fs::directory_iterator(dir_, ec))
    {
      const std::string n = e.path().filename().string();
      if (n.rfind(".rve.", 0) == 0 && n.size() > 9 && n.substr(n.size() - 4) == ".tmp")
        fs::remove(e.path(), ec);
    }
  }
  std::ostream &open(const std::string &name)
  {
    auto s = std::make_unique<std::ostringstream>();
    *s << std::setprecision(10);
    files_.emplace_back(name, std::move(s));
    return *files_.back().second;
  }
  fs::path path(const std::string &name) const { return dir_ / name; }
  /// Hidden temporary name of `name` (also for files written by others).
  fs::path tmp(const std::string &name) const { return dir_ / (".rve." + name + ".tmp"); }
  void commit()
  {
    // summary.json last: a reader that finds the new summary finds the new rest
    // (macro/atomic_file.h: all temporaries written and synced, then renamed)
    std::stable_partition(files_.begin(),
                          files_.end(),
                          [](const auto &f) { return f.first != "summary.json"; });
    std::vector<macro::AtomicFile> all;
    for (auto &f : files_)
      all.push_back({(dir_ / f.first).string(), f.second->str(), tmp(f.first).string()});
    try
    {
      macro::write_files_atomically(all);
    }
    catch (const std::runtime_error &e)
    {
      throw std::runtime_error(std::string("rve: ") + e.what());
    }
  }

 private:
  fs::path dir_;
  std::vector<std::pair<std::string, std::unique_ptr<std::ostringstream>>> files_;
};

/// rve's settings; those of the cell tests (rate, inertial, target, servo,
/// tolerance, steps, rows, particle interval) in CellTestSettings.
struct Settings : CellTestSettings
{
  micro::PackingParameters packing;
  PackingSource source = PackingSource::generate;
  std::string file, save_as;
  bool save_final = false; ///< Packing/Save state = final
  micro::LinearContact::Params contact;
  micro::LocalDamping::Params damping;
  micro::CellParameters cell;
  LoadingPath path = LoadingPath::triaxial;
  double confining = 0;
  std::vector<double> calibration;
  std::vector<double> suction_path;      ///< Path = suction: the suctions reached [Pa]
  unsigned suction_steps           = 10; ///< Path = suction: steps per leg
  CalibrationTest calibration_test = CalibrationTest::triaxial;
  std::string dir;
  std::uint64_t checkpoint_interval = 0; ///< DEM steps between checkpoints (0: none)
  bool progress                     = true;
  double density_nominal            = 0;
  BridgeParameters bridges;     ///< wet scene when bridges.enabled
  ExtraEffects effects;         ///< extra contact effects (coupling/point/scenes.h)
  bool walls           = false; ///< Cell/Boundary = walls
  double host_factor   = 1.5;
  double wall_friction = -1; ///< Cell/Wall compaction friction
};

/// Path = suction: every suction of Loading/Suction path must be one the
/// bridge model takes for radii in [r_min, r_max] (the table's s* range);
/// an InputError names the entry, the suction and both ranges.
void check_suction_path(const Settings &s, double r_min, double r_max)
{
  if (s.path != LoadingPath::suction || !s.bridges.enabled)
    return;
  for (const double v : s.suction_path)
  {
    BridgeParameters b = s.bridges;
    b.suction          = v;
    try
    {
      check_bridge_parameters(b, r_min, r_max);
    }
    catch (const InputError &e)
    {
      std::ostringstream m;
      m << "rve: Loading/Suction path: the suction " << v
        << " Pa is not covered: " << e.what();
      throw InputError(m.str());
    }
  }
}

/// What the run asks of its scene (coupling/point/scenes.h).
SceneRequest scene_request(const Settings &s)
{
  return {&s.effects, s.bridges.enabled, s.walls};
}

Settings read_settings(const dealii::ParameterHandler &prm_in)
{
  auto &prm = const_cast<dealii::ParameterHandler &>(prm_in);
  Settings s;
  prm.enter_subsection("Packing");
  s.source     = parse_packing_entries(prm, s.packing);
  s.file       = prm.get("File");
  s.save_as    = prm.get("Save as");
  s.save_final = prm.get("Save state") == "final";
  prm.leave_subsection();
  prm.enter_subsection("Material");
  s.cell.density            = parse_density_entries(prm, &s.density_nominal);
  s.contact.youngs_modulus  = prm.get_double("Young modulus");
  s.contact.stiffness_ratio = prm.get_double("Stiffness ratio");
  try
  {
    s.contact.friction =
        parse_friction_entries(prm, "Material", CellEntryDefaults::rve());
  }
  catch (const std::invalid_argument &e)
  {
    throw InputError(std::string("rve: ") + e.what());
  }
  s.damping.coefficient = prm.get_double("Damping");
  s.effects             = parse_effect_entries(prm, "Material");
  prm.leave_subsection();
  prm.enter_subsection("Cell");
  s.walls = macro::parse_choice(prm.get("Boundary"), boundary_choices, "Cell/Boundary");
  s.host_factor   = prm.get_double("Host factor");
  s.wall_friction = prm.get_double("Wall compaction friction");
  prm.leave_subsection();
  prm.enter_subsection("Loading");
  s.path      = loading_path(prm.get("Path"));
  s.confining = prm.get_double("Confining pressure");
  s.rate      = prm.get_double("Strain rate");
  s.inertial  = prm.get_double("Inertial number");
  s.target    = prm.get_double("Target strain");
  for (const auto &v :
       dealii::Utilities::split_string_list(prm.get("Calibration pressures")))
    s.calibration.push_back(dealii::Utilities::string_to_double(v));
  s.calibration_test = calibration_test(prm.get("Calibration test"));
  for (const auto &v : dealii::Utilities::split_string_list(prm.get("Suction path")))
    s.suction_path.push_back(dealii::Utilities::string_to_double(v));
  s.suction_steps = prm.get_integer("Suction steps");
  prm.leave_subsection();
  prm.enter_subsection("Control");
  s.gain           = prm.get_double("Servo gain");
  s.max_rate       = prm.get_double("Max strain rate");
  s.cell.safety    = prm.get_double("Time step safety");
  s.cell.skin      = -prm.get_double("Skin factor"); // resolved with the mean radius
  s.cell.max_skew  = prm.get_double("Max skew");
  s.tol            = prm.get_double("Consolidation tolerance");
  s.max_steps      = prm.get_integer("Max steps");
  s.servo_interval = prm.get_integer("Servo interval");
  s.servo_stress   = servo_stress(prm.get("Servo stress"));
  prm.leave_subsection();
  s.bridges = parse_bridge_parameters(prm);
  prm.enter_subsection("Output");
  s.dir                 = prm.get("Directory");
  s.rows                = prm.get_integer("History rows");
  s.checkpoint_interval = prm.get_integer("Checkpoint interval");
  s.particle_interval   = prm.get_integer("Particle interval");
  s.progress            = prm.get_bool("Progress");
  prm.leave_subsection();

  // the scene of the run is a listed one (run_scene), refused before any work
  require_scene<Scenes>(scene_request(s),
                        {"Material",
                         "Capillary bridges/Enabled = true",
                         "Cell/Boundary = walls",
                         "COUPLING_SCENES"});
  if (s.walls && s.path == LoadingPath::simple_shear)
    throw InputError("rve: Loading/Path = simple shear needs Cell/Boundary = periodic "
                     "(the wall box has no shear walls)");
  if (s.path == LoadingPath::suction)
  {
    if (!s.bridges.enabled)
      throw InputError("rve: Loading/Path = suction needs Capillary bridges/Enabled = "
                       "true");
    if (s.walls)
      throw InputError("rve: Loading/Path = suction needs Cell/Boundary = periodic");
    if (s.suction_path.empty())
      throw InputError("rve: Loading/Path = suction needs Loading/Suction path (the "
                       "suctions to reach, Pa)");
  }
  if (s.save_final && s.path == LoadingPath::calibration)
    throw InputError(
        "rve: Packing/Save state = final is not available with Loading/Path = "
        "calibration (each test starts from the same packing)");
  if (s.source == PackingSource::file && s.file.empty())
    throw InputError("rve: Packing/Packing source = file needs Packing/File");
  if (s.source == PackingSource::file && !fs::exists(s.file))
    throw InputError("rve: Packing/File '" + s.file + "' does not exist");
  try
  {
    s.packing.validate();
    s.contact.validate();
    s.damping.validate();
  }
  catch (const std::invalid_argument &e)
  {
    throw InputError(std::string("rve: ") + e.what());
  }
  // radii of a generated packing: diameters uniform in [D_min, ratio D_min],
  // median D50 (a packing file is checked when it is loaded)
  const double d_min = 2.0 * s.packing.d50 / (1.0 + s.packing.size_ratio);
  if (s.source == PackingSource::generate)
  {
    check_bridge_settings(s.bridges, 0.5 * d_min, 0.5 * d_min * s.packing.size_ratio);
    check_suction_path(s, 0.5 * d_min, 0.5 * d_min * s.packing.size_ratio);
  }
  else
    check_bridge_settings(s.bridges, 0, 0);
  return s;
}

/// The packing of Packing/File (Packing source = file), checked like the rest of the
/// input: a missing, non-HDF5, truncated or malformed file is an InputError
/// naming the entry and the file.
micro::Packing read_packing_file(const Settings &s)
{
  try
  {
    return load_packing(s.file);
  }
  catch (const std::exception &e)
  {
    throw InputError(std::string("rve: Packing/File: ") + e.what());
  }
}

/// Extra history columns of a wall box (docs/rve.md).
const char *const wall_columns[] = {"lw_xx",
                                    "lw_yy",
                                    "lw_zz",
                                    "lw_p",
                                    "lw_q",
                                    "wall_identity_residual",
                                    "wall_contacts",
                                    "box_x",
                                    "box_y",
                                    "box_z"};

void write_history(std::ostream &o, const std::vector<Row> &rows)
{
  const char *c = "xyz";
  std::ostringstream h;
  h << "step,time";
  for (const char *t : {"eps", "sig"})
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        h << ',' << t << '_' << c[i] << c[j];
  h << ",p,q,lode_deg,porosity,coordination,unbalanced,kinetic_energy,inertial_number";
  if (!rows.empty() && !rows.front().wall.empty())
    for (const char *n : wall_columns)
      h << ',' << n;
  if (!rows.empty() && !rows.front().wet.empty())
    for (const std::string &n : wet_history_columns())
      h << ',' << n;
  o << h.str() << '\n' << csv_units_line(h.str()); // coupling/io/csv_units.h
  for (const Row &r : rows)
  {
    o << r.step << ',' << r.time;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        o << ',' << r.strain(i, j);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        o << ',' << r.stress(i, j);
    o << ',' << r.p << ',' << r.q << ',' << r.lode * 180.0 / M_PI << ',' << r.porosity
      << ',' << r.coordination << ',' << r.unbalanced << ',' << r.kinetic << ','
      << r.inertial;
    for (double v : r.wall)
      o << ',' << v;
    for (double v : r.wet)
      o << ',' << v;
    o << '\n';
  }
}

/// The suctions of Loading/Path = suction, in order: each leg from the
/// previous suction to the next in `steps` equal steps (the last exact).
std::vector<double>
suction_levels(double start, const std::vector<double> &path, unsigned steps)
{
  std::vector<double> out;
  double from = start;
  for (const double to : path)
  {
    for (unsigned k = 1; k < steps; ++k)
      out.push_back(from + (to - from) * k / steps);
    out.push_back(to);
    from = to;
  }
  return out;
}

/// Loading/Path = suction on a wet periodic cell: after each suction step
/// (micro::capillary::set_suction) the cell is relaxed under the isotropic
/// servo at `confining` (Control/Servo stress) until every normal component
/// is within Control/Consolidation tolerance of it and the unbalanced force
/// ratio below it; one history row per step (row 0: the state before the
/// path). Strain and time since the start of the path.
template <typename S>
PathResult run_suction_path(micro::Cell<S> &cell,
                            const Settings &s,
                            const double confining,
                            Progress *pr,
                            std::vector<std::uint64_t> *steps_per_level)
{
  static_assert(has_bridges<S> && !has_walls<S>,
                "the suction path is that of a periodic cell with bridges");
  PathResult r;
  const double cap         = s.max_rate > 0 ? s.max_rate : 1e-4 / cell.time_step();
  micro::BoundaryControl c = micro::BoundaryControl::isotropic(confining, cap);
  c.gain                   = s.gain;
  c.servo_interval         = s.servo_interval;
  c.servo_stress           = s.servo_stress;
  cell.set_control(c);
  Mat3 L_last = cell.velocity_gradient();
  advance(cell, 1, L_last);
  const Mat3 e0          = cell.measure().strain;
  const double t0        = cell.time();
  const std::uint64_t n0 = cell.steps();
  auto push_row          = [&]()
  {
    const micro::CellMeasure &m = cell.measure();
    Row row                     = measured_row(m, n0, t0, e0);
    fill_wet(cell, L_last, row);
    r.rows.push_back(row);
  };
  push_row();
  const double s0 = std::get<micro::PendularBridge::Params>(cell.pair_params()).suction;
  const std::vector<double> levels = suction_levels(s0, s.suction_path, s.suction_steps);
  for (std::size_t k = 0; k < levels.size(); ++k)
  {
    try
    {
      micro::capillary::set_suction(cell, levels[k]);
    }
    catch (const std::exception &e)
    {
      throw std::runtime_error("rve: suction path, step to " + std::to_string(levels[k]) +
                               " Pa: " + e.what());
    }
    std::uint64_t n = 0;
    while (true)
    {
      advance(cell, 100, L_last);
      n += 100;
      const micro::CellMeasure &m = cell.measure();
      const Mat3 held             = held_stress(cell, s.servo_stress);
      double err                  = 0.0;
      for (int i = 0; i < 3; ++i)
        err = std::max(err, std::abs(held(i, i) - confining));
      if (err < s.tol * confining && m.unbalanced < s.tol)
        break;
      if (n > s.max_steps)
      {
        std::ostringstream e;
        e << "rve: suction path: the cell at " << levels[k]
          << " Pa did not relax within Control/Max steps = " << s.max_steps
          << " steps (p = " << m.inv.p << " Pa, unbalanced " << m.unbalanced << ")";
        throw std::runtime_error(e.str());
      }
    }
    if (steps_per_level)
      steps_per_level->push_back(n);
    push_row();
    if (pr)
    {
      std::ostringstream i;
      i << "suction " << std::setprecision(4) << levels[k] << " Pa, S_r "
        << r.rows.back().wet[wet_history_column("Sr")];
      pr->update(double(k + 1) / levels.size(), i.str());
    }
  }
  r.steps = cell.steps() - n0;
  return r;
}

/// The members of a loading path's summary (peak, residual; in-plane for
/// `plane` strain), added to `o`.
void add_path(Json &o, const PathSummary &ps, const bool plane)
{
  const Row &pk = ps.peak;
  if (plane)
  {
    const auto [sp, tp] = inplane_circle(ps.peak_plane.stress);
    o["peak_inplane_s"] = json_number(sp);
    o["peak_inplane_t"] = json_number(tp);
    o["peak_inplane_friction_angle_deg"] =
        json_number(sp > 0 ? std::asin(std::min(1.0, tp / sp)) * 180.0 / M_PI : 0.0);
  }
  o["peak_q"]                  = json_number(pk.q);
  o["p_at_peak"]               = json_number(pk.p);
  o["q_over_p_at_peak"]        = json_number(pk.p > 0 ? pk.q / pk.p : 0);
  o["strain_at_peak"]          = {json_number(pk.strain(0, 0)),
                                  json_number(pk.strain(1, 1)),
                                  json_number(pk.strain(2, 2)),
                                  json_number(pk.strain(0, 1))};
  o["peak_friction_angle_deg"] = json_number(ps.peak_phi);
  o["residual_q"]              = json_number(ps.residual.q);
  o["residual_p"]              = json_number(ps.residual.p);
  o["residual_q_over_p"] =
      json_number(ps.residual.p > 0 ? ps.residual.q / ps.residual.p : 0);
  o["residual_friction_angle_deg"] = json_number(ps.residual.phi);
  o["residual_porosity"]           = json_number(ps.residual.porosity);
  o["residual_coordination"]       = json_number(ps.residual.coordination);
}
/// Capillary summary of a wet path (nothing for a dry one): S_r at the start
/// of the loading path (after consolidation) and at its end, the largest
/// identity residual.
void add_wet(Json &o, const std::vector<Row> &rows, const BridgeParameters &b)
{
  if (rows.empty() || rows.front().wet.empty())
    return;
  const std::size_t sr = wet_history_column("Sr");
  const std::size_t ir = wet_history_column("identity_residual");
  double res           = 0;
  for (const Row &r : rows)
    res = std::max(res, r.wet[ir]);
  Json c;
  c["suction"]               = json_number(b.suction);
  c["model"]                 = to_string(b.model);
  c["initial_saturation"]    = json_number(rows.front().wet[sr]);
  c["final_saturation"]      = json_number(rows.back().wet[sr]);
  c["max_identity_residual"] = json_number(res);
  o["capillary"]             = c;
}

/// The summary written before a loading path, as a checkpoint holds it: a
/// JSON object; or, in a checkpoint of an earlier version, the text of the
/// hand-written summary up to there (its closing brace missing).
Json parse_summary_head(const std::string &head)
{
  const Json j = Json::parse(head, nullptr, false);
  if (!j.is_discarded())
    return j;
  const Json old = Json::parse(head + "\n}", nullptr, false);
  if (old.is_discarded() || !old.is_object())
    throw InputError("rve --restart: the checkpoint's summary_head is not JSON");
  return old;
}

/// summary.json "suction_path" of Loading/Path = suction: the path entries,
/// the DEM steps of each suction step, and per row (row 0 the start) the
/// suction, S_r, the suction stress p_s = sigc_p - sigtot_p and the
/// volumetric strain since the start of the path (compression positive).
void add_suction_path(Json &o,
                      const std::vector<Row> &rows,
                      const Settings &s,
                      const std::vector<std::uint64_t> &level_steps)
{
  auto list = [&](auto value)
  {
    Json t = Json::array();
    for (const Row &r : rows)
      t.push_back(json_number(value(r)));
    return t;
  };
  const std::size_t su = wet_history_column("suction"), sr = wet_history_column("Sr");
  const std::size_t sc = wet_history_column("sigc_p"),
                    st = wet_history_column("sigtot_p");
  Json path = Json::array(), steps = Json::array();
  for (const double v : s.suction_path)
    path.push_back(json_number(v));
  for (const std::uint64_t n : level_steps)
    steps.push_back(n);
  Json c;
  c["start"]             = json_number(s.bridges.suction);
  c["path"]              = path;
  c["steps_per_leg"]     = s.suction_steps;
  c["dem_steps"]         = steps;
  c["suction"]           = list([&](const Row &r) { return r.wet[su]; });
  c["saturation"]        = list([&](const Row &r) { return r.wet[sr]; });
  c["suction_stress"]    = list([&](const Row &r) { return r.wet[sc] - r.wet[st]; });
  c["volumetric_strain"] = list([&](const Row &r) { return r.strain.trace(); });
  o["suction_path"]      = c;
}

/// The stress measures of a path for summary.json "lode_limit_states"
/// (coupling/rve/rve_lode.h): "stress" (the sig_* columns) and in a wet path
/// "effective" (sigeff_*: total + s chi + B) and "effective_M" (+ M + clamp).
std::vector<StressSeries> lode_series(const std::vector<Row> &rows)
{
  std::vector<StressSeries> s(rows.empty() || rows.front().wet.empty() ? 1 : 3);
  s[0].name = "stress";
  for (const Row &r : rows)
    s[0].stress.push_back(r.stress);
  if (s.size() == 3)
  {
    s[1].name = "effective";
    s[2].name = "effective_M";
    for (const Row &r : rows)
    {
      s[1].stress.push_back(wet_tensor(r.wet, "sigeff"));
      s[2].stress.push_back(
          Mat3(s[1].stress.back() + wet_tensor(r.wet, "M") + wet_tensor(r.wet, "clamp")));
    }
  }
  return s;
}
} // namespace

void check_rve(const dealii::ParameterHandler &prm)
{
  const Settings s = read_settings(prm);
  if (s.source == PackingSource::file)
    (void)read_packing_file(s);
}

/// The wall box of Cell/Boundary = walls after its dry compaction.
struct WallInfo
{
  micro::WallMeasure measure; ///< the wall box after its compaction
  double friction      = 0;   ///< friction coefficient during compaction
  double core_porosity = 0;   ///< porosity away from the walls (micro::core_porosity)
  double core_inset    = 0;   ///< distance of that core from every wall [m]
};

/// One rve run, in the order of its steps (run()): the restart's checkpoint
/// and a packing file are read before anything is written (read_restart,
/// read_input_packing); then the output directory and log are opened, the
/// packing generated (generate_packing_if_asked), the cell of the scene built
/// (run_scene; the wall box first compacted, compacted_wall_box), and the cell
/// runs its loading path (run_loading_path) or the calibration tests
/// (run_calibration); write_results commits every file at once.
class RveRun
{
 public:
  RveRun(const dealii::ParameterHandler &prm, const std::string &restart_dir);
  void run();

 private:
  bool read_restart(const std::string &restart_dir);
  void read_input_packing();
  void generate_packing_if_asked();
  void scale_cell_parameters();
  ParticleSeries *new_series(const std::string &name);
  double sim_seconds() const;
  template <class C>
  Json head_summary(const C &base) const;
  template <class C>
  void run_cell(C &base);
  template <class C>
  void run_loading_path(const C &base, const std::string &head);
  template <class C>
  void run_calibration(const C &base);
  micro::WallBox compacted_wall_box();
  void run_scene();
  void write_results();

  const dealii::ParameterHandler &prm;
  const std::string restart_dir;
  const std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  Settings s;
  std::string fingerprint;
  std::optional<PathCheckpoint> resumed;
  const PathCheckpoint *resume = nullptr;
  micro::Packing packing;
  micro::PackingReport rep;
  bool generated = false;
  // a failing run removes what it wrote: the particle series first, then the
  // output set, then the directory (the reverse of the declaration order)
  std::optional<OutputDirectory> directory;
  std::optional<OutputSet> out;
  std::vector<std::unique_ptr<ParticleSeries>> particle_series;
  micro::CellParameters cp;
  double r_min = 0.0, r_max = 0.0;
  std::uint64_t particle_steps = 0;
  WallInfo wall_info;
  Json summary; // summary.json, written at the end
};

RveRun::RveRun(const dealii::ParameterHandler &prm_, const std::string &restart_dir_)
    : prm(prm_)
    , restart_dir(restart_dir_)
    , s(read_settings(prm_))
{
  std::ostringstream printed;
  prm.print_parameters(printed, dealii::ParameterHandler::PRM);
  fingerprint = restart_fingerprint(printed.str());
}

/// A restart: its checkpoint is input, read and checked before any work.
/// False: the run had finished, nothing to do.
bool RveRun::read_restart(const std::string &dir)
{
  if (dir.empty())
    return true;
  if (s.path == LoadingPath::calibration || s.path == LoadingPath::suction || s.walls)
    throw InputError("rve --restart: Loading/Path = calibration or suction and "
                     "Cell/Boundary = walls write no checkpoints");
  const fs::path file = fs::path(dir) / "checkpoint.h5";
  if (!fs::exists(file) && fs::exists(fs::path(dir) / "summary.json"))
  {
    std::printf("rve: the run in %s already finished (summary.json is there, its "
                "checkpoint was removed at the end); nothing to do, nothing written\n",
                dir.c_str());
    return false;
  }
  resumed = read_path_checkpoint(file.string(), fingerprint);
  resume  = &*resumed;
  std::fprintf(stderr,
               "rve: restart from %s at path step %llu (%zu history rows)\n",
               file.c_str(),
               static_cast<unsigned long long>(resumed->rows.back().step),
               resumed->rows.size());
  return true;
}

/// The packing of a restart or of Packing/Packing source = file: input, read before
/// anything is written.
void RveRun::read_input_packing()
{
  if (resume)
    packing = resume->base;
  else if (s.source == PackingSource::file)
    packing = read_packing_file(s);
}

void RveRun::generate_packing_if_asked()
{
  if (resume || s.source == PackingSource::file)
    return;
  micro::CellParameters gp = s.cell;
  gp.skin                  = -gp.skin * 0.5 * s.packing.d50; // mean radius
  Progress pr(s.progress, "rve: generating packing");
  packing   = micro::generate_packing(s.packing, s.contact, s.damping, gp, &rep);
  generated = true;
  pr.done();
}

/// The cell's skin in radii of the packing, and its radius range.
void RveRun::scale_cell_parameters()
{
  double r_mean = 0;
  for (double r : packing.radius)
    r_mean += r / packing.size();
  cp                 = s.cell;
  cp.skin            = -cp.skin * r_mean;
  cp.print_time_step = true;
  r_min = r_max = packing.radius.front();
  for (double r : packing.radius)
  {
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
  }
}

/// Particle series (kept at the end; a failing run removes what it wrote).
ParticleSeries *RveRun::new_series(const std::string &name)
{
  if (s.particle_interval == 0)
    return nullptr;
  particle_series.push_back(std::make_unique<ParticleSeries>(
      (fs::path(s.dir) / name).string(), resume != nullptr));
  return particle_series.back().get();
}

double RveRun::sim_seconds() const
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
}

/// The summary up to the loading path.
template <class C>
Json RveRun::head_summary(const C &base) const
{
  Json hj;
  hj["path"]             = loading_path_name(s.path);
  hj["spheres"]          = base.size();
  hj["time_step"]        = json_number(base.time_step());
  hj["density_scaled"]   = json_number(s.cell.density);
  hj["initial_porosity"] = json_number(1.0 - packing.solid_fraction());
  if constexpr (has_walls<C>)
  {
    const micro::WallMeasure &wm = wall_info.measure;
    hj["boundary"]               = "walls";
    Json &w                      = hj["wall_box"];
    w["porosity"]                = json_number(wm.porosity);
    w["pressure"]                = json_number(wm.stress.trace() / 3.0);
    w["compaction_friction"]     = json_number(wall_info.friction);
    w["core_porosity"]           = json_number(wall_info.core_porosity);
    w["core_inset"]              = json_number(wall_info.core_inset);
    w["lengths"]                 = {json_number(wm.lengths[0]),
                                    json_number(wm.lengths[1]),
                                    json_number(wm.lengths[2])};
  }
  else
    hj["boundary"] = "periodic";
  if (generated)
  {
    Json &g                          = hj["generation"];
    g["porosity"]                    = json_number(rep.porosity);
    g["pressure"]                    = json_number(rep.pressure);
    g["coordination"]                = json_number(rep.coordination);
    g["friction_during_compression"] = json_number(rep.friction_used);
    g["steps"]                       = rep.steps;
  }
  return hj;
}

template <class C>
void RveRun::run_cell(C &base)
{
  static_assert(listed_scene<typename C::Scene>,
                "rve runs the scenes of COUPLING_SCENES (coupling/point/scenes.h)");
  std::fprintf(
      stderr,
      "rve: %zu spheres, time step %.4g s (%.3g x min sqrt(m/kn)), skin %.3g m\n",
      base.size(),
      base.time_step(),
      base.time_step() / base.critical_time_step(),
      base.skin());
  // a restart writes the checkpoint's head
  const Json hj          = head_summary(base);
  summary                = resume ? parse_summary_head(resume->head) : hj;
  const std::string head = summary.dump(); // what a checkpoint holds
  if (s.path != LoadingPath::calibration)
    run_loading_path(base, head);
  else
    run_calibration(base);
}

/// Consolidation to Loading/Confining pressure, then the path (checkpointed
/// on periodic cells), history.csv and the summary of the path.
template <class C>
void RveRun::run_loading_path(const C &base, const std::string &head)
{
  auto cell        = base;
  double porosity0 = 0.0;
  if (resume)
  {
    particle_steps = resume->particle_steps;
    porosity0      = resume->porosity0;
  }
  else
  {
    Progress pc(s.progress, "rve: consolidation");
    particle_steps += consolidate(cell, s.confining, s, &pc) * cell.size();
    pc.done();
    porosity0 = cell.measure().porosity;
    if constexpr (has_walls<C>)
      porosity0 = micro::wall_measure(cell, walls_of(cell).lengths()).porosity;
  }
  PathCheckpointing ckp;
  if (!has_walls<C>)
  {
    ckp.interval                   = s.checkpoint_interval;
    ckp.file                       = out->path("checkpoint.h5").string();
    ckp.temp                       = out->tmp("checkpoint.h5").string();
    ckp.fingerprint                = fingerprint;
    ckp.fixed.head                 = head;
    ckp.fixed.base                 = packing;
    ckp.fixed.porosity0            = porosity0;
    ckp.fixed.wall_before          = resume ? resume->wall_before : 0.0;
    ckp.wall_seconds               = [this]() { return sim_seconds(); };
    ckp.particle_steps_before_path = particle_steps;
    ckp.resume                     = resume;
  }
  Progress pl(s.progress, "rve:");
  PathResult r;
  std::vector<std::uint64_t> level_steps;
  if constexpr (has_bridges<C> && !has_walls<C>)
  {
    if (s.path == LoadingPath::suction)
      r = run_suction_path(cell, s, s.confining, &pl, &level_steps);
  }
  if (s.path != LoadingPath::suction)
    r = run_path(cell, s.path, s.confining, s, &pl, &ckp, new_series("particles"));
  pl.done();
  particle_steps += r.steps * cell.size();
  write_history(out->open("history.csv"), r.rows);
  const PathSummary ps                    = summarise(r.rows);
  summary["confining_pressure"]           = json_number(s.confining);
  summary["strain_rate"]                  = json_number(r.rate);
  summary["porosity_after_consolidation"] = json_number(porosity0);
  summary["steps"]                        = r.steps;
  summary["remaps"]                       = cell.remaps();
  add_path(summary, ps, s.path == LoadingPath::plane_strain);
  add_wet(summary, r.rows, s.bridges);
  if (s.path == LoadingPath::suction)
    add_suction_path(summary, r.rows, s, level_steps);
  add_lode_limit_states(summary, lode_series(r.rows));
  if (!s.save_as.empty())
    packing = s.save_final ? cell.packing() : base.packing();
}

/// Loading/Path = calibration: a test per confining pressure from the same
/// cell, the Mohr-Coulomb fits of their peaks and residuals, calibration.json.
template <class C>
void RveRun::run_calibration(const C &base)
{
  std::vector<PathSummary> peaks;
  std::vector<SecantStiffness> secants;
  const bool plane            = s.calibration_test == CalibrationTest::plane_strain;
  summary["calibration_test"] = calibration_test_name(s.calibration_test);
  Json &tests = summary["tests"] = Json::array();
  for (std::size_t k = 0; k < s.calibration.size(); ++k)
  {
    auto cell       = base;
    const double pc = s.calibration[k];
    Progress pr(s.progress,
                "rve: calibration " + std::to_string(k + 1) + "/" +
                    std::to_string(s.calibration.size()));
    particle_steps += consolidate(cell, pc, s, &pr) * cell.size();
    PathResult r = run_path(cell,
                            calibration_path(s.calibration_test),
                            pc,
                            s,
                            &pr,
                            nullptr,
                            new_series("particles_" + std::to_string(k + 1)));
    pr.done();
    particle_steps += r.steps * cell.size();
    write_history(out->open("history_" + std::to_string(k + 1) + ".csv"), r.rows);
    const PathSummary sm = summarise(r.rows);
    peaks.push_back(sm);
    secants.push_back(secant_of(r.rows, s.calibration_test));
    Json t;
    t["confining_pressure"]    = json_number(pc);
    t["history"]               = "history_" + std::to_string(k + 1) + ".csv";
    t["secant_youngs_modulus"] = json_number(secants.back().youngs_modulus);
    t["secant_poisson_ratio"]  = json_number(secants.back().poisson_ratio);
    add_path(t, sm, plane);
    add_wet(t, r.rows, s.bridges);
    tests.push_back(t);
  }
  const MohrCoulombFit f     = fit_states(peaks, s.calibration_test);
  const MohrCoulombFit fr    = fit_states(peaks, s.calibration_test, true);
  const SecantStiffness mean = mean_secant(secants);
  Json cj;
  cj["model"] = plane ? "Mohr-Coulomb, t = s sin phi + c cos phi, plane strain"
                      : "Mohr-Coulomb, q = M (p + c cot phi), triaxial compression";
  cj["friction_angle_deg"]                  = json_number(f.friction_angle);
  cj["cohesion"]                            = json_number(f.cohesion);
  cj[plane ? "slope_sin_phi" : "slope_M"]   = json_number(f.slope);
  cj[plane ? "intercept_t" : "intercept_q"] = json_number(f.intercept);
  cj["rms_residual"]                        = json_number(f.rms_residual);
  cj["residual_friction_angle_deg"]         = json_number(fr.friction_angle);
  cj["residual_cohesion"]                   = json_number(fr.cohesion);
  cj["residual_rms_residual"]               = json_number(fr.rms_residual);
  cj["secant_youngs_modulus"]               = json_number(mean.youngs_modulus);
  cj["secant_poisson_ratio"]                = json_number(mean.poisson_ratio);
  Json &states = cj["limit_states"] = Json::array();
  for (std::size_t k = 0; k < peaks.size(); ++k)
  {
    const Row &pk       = peaks[k].peak;
    const auto [sp, tp] = inplane_circle(peaks[k].peak_plane.stress);
    Json st;
    st["p"] = json_number(pk.p);
    st["q"] = json_number(pk.q);
    if (plane)
    {
      st["s"] = json_number(sp);
      st["t"] = json_number(tp);
    }
    states.push_back(st);
  }
  out->open("calibration.json") << json_text(cj);
  Json &mc                 = summary["mohr_coulomb"];
  mc["friction_angle_deg"] = json_number(f.friction_angle);
  mc["cohesion"]           = json_number(f.cohesion);
  mc["rms_residual"]       = json_number(f.rms_residual);
}

// Wall box: walls tangent to the outer spheres in a host cell with a margin
// beyond any interaction range (a bridge lives at most to r_max of gap),
// compacted dry: the loose layer along the new walls densifies at low
// friction, then the friction is restored (the tangential spring history of
// this stage is not carried over to the run's cell).
micro::WallBox RveRun::compacted_wall_box()
{
  micro::WallBox b =
      micro::make_wall_box(packing, s.host_factor, 2.0 * (3.0 * r_max + cp.skin));
  b.walls.modulus = s.contact.youngs_modulus;
  const double f0 = s.contact.friction;
  const double fc = s.wall_friction >= 0 ? s.wall_friction
                    : generated          ? std::min(f0, rep.friction_used)
                                         : f0;
  // the compaction's scene: the listed wall box of contacts alone, whatever
  // the run's (its bridges and extra effects come after the compaction)
  using C = scene_like_t<Scenes, micro::DryScene, false, true>;
  EffectInputs in;
  in.contact = &s.contact;
  in.damping = &s.damping;
  in.walls   = &b.walls;
  micro::Cell<C> dry(b.packing, pair_params<C>(in), body_params<C>(in), cp);
  Progress pw(s.progress, "rve: wall compaction");
  auto &fr = dry.params<micro::LinearContact>().friction;
  if (fc != f0)
  {
    fr = fc;
    particle_steps += consolidate(dry, s.packing.pressure, s, &pw) * dry.size();
    fr = f0;
  }
  particle_steps += consolidate(dry, s.packing.pressure, s, &pw) * dry.size();
  pw.done();
  wall_info.measure  = micro::wall_measure(dry, walls_of(dry).lengths());
  wall_info.friction = fc;
  // the core one largest diameter away from every wall, sampled at r_min / 10
  const micro::Walls::Params &wp = walls_of(dry);
  wall_info.core_inset           = 2.0 * r_max;
  wall_info.core_porosity        = micro::core_porosity(
      dry.packing(), wp.lo, wp.hi, wall_info.core_inset, 0.1 * r_min);
  std::fprintf(
      stderr,
      "rve: wall box at %.4g Pa: porosity %.4f, %.4f at more than %.3g m from the "
      "walls (compaction friction %.3g)\n",
      wall_info.measure.stress.trace() / 3.0,
      wall_info.measure.porosity,
      wall_info.core_porosity,
      wall_info.core_inset,
      fc);
  b.packing = dry.packing();
  b.walls   = walls_of(dry);
  return b;
}

/// The cell of the run's scene: the listed scene of what the run switches on
/// (the extra effects, the bridges, the walls; coupling/point/scenes.h), with
/// the parameters of its effects.
void RveRun::run_scene()
{
  std::optional<micro::capillary::PendularBridge::Params> bridge;
  if (s.bridges.enabled)
  {
    check_suction_path(s, r_min, r_max); // a loaded packing's radii
    bridge = make_pendular_params(s.bridges, r_min, r_max);
  }
  std::optional<micro::WallBox> box;
  if (s.walls)
    box = compacted_wall_box();
  EffectInputs in;
  in.contact = &s.contact;
  in.effects = &s.effects;
  in.bridge  = bridge ? &*bridge : nullptr;
  in.damping = &s.damping;
  in.walls   = box ? &box->walls : nullptr;
  with_scene<Scenes>(scene_request(s),
                     true,
                     [&](auto scene)
                     {
                       using S = typename decltype(scene)::type;
                       micro::Cell<S> base(box ? box->packing : packing,
                                           pair_params<S>(in),
                                           body_params<S>(in),
                                           cp);
                       run_cell(base);
                     });
}

/// summary.json, used.prm and the particle series, committed together; the
/// checkpoint goes (the results are complete).
void RveRun::write_results()
{
  const double wall    = sim_seconds() + (resume ? resume->wall_before : 0.0);
  summary["wall_time"] = json_number(wall);
  summary["particle_steps_per_second"] = json_number(particle_steps / wall);
  summary["provenance"]                = provenance(MPI_COMM_WORLD);
  out->open("summary.json") << json_text(summary);
  prm.print_parameters(out->open("used.prm"), dealii::ParameterHandler::PRM);
  out->commit();
  for (auto &p : particle_series)
    p->keep();
  if (!s.save_as.empty())
    save_packing(packing, out->path(s.save_as).string(), out->tmp(s.save_as).string());
  directory->keep();
  std::error_code ec;
  fs::remove(out->path("checkpoint.h5"), ec);
  std::fprintf(stderr,
               "rve: done in %.1f s (%.3g particle-steps/s); results in %s\n",
               wall,
               particle_steps / wall,
               s.dir.c_str());
}

void RveRun::run()
{
  if (!read_restart(restart_dir))
    return;
  read_input_packing();
  // log.txt (a failed run's goes with the directory it made, as the rest)
  directory.emplace(s.dir, "rve", std::vector<std::string>{"log.txt", ".log.txt.tmp"});
  run_log::open(s.dir, resume != nullptr); // a restart appends
  out.emplace(s.dir);
  generate_packing_if_asked();
  scale_cell_parameters();
  run_scene();
  write_results();
}

void run_rve(const dealii::ParameterHandler &prm, const std::string &restart_dir)
{
  RveRun(prm, restart_dir).run();
}

} // namespace coupling
