#include "macro/parameters.h"

#include "macro/choice.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace macro
{
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::Selection;

namespace
{
// The names of the choice-valued entries, in the order of their Selection.
const Choices<Geometry> geometry_choices = {{"footing", Geometry::footing},
                                            {"slope", Geometry::slope}};

const Choices<bool> quadrature_choices = {{"full", false}, {"reduced", true}};

const Choices<LinearSolver> linear_solver_choices = {{"direct", LinearSolver::direct},
                                                     {"cg", LinearSolver::cg},
                                                     {"gmres", LinearSolver::gmres}};

const Choices<SolutionStrategy> solution_strategy_choices = {
    {"newton", SolutionStrategy::newton},
    {"impl-ex", SolutionStrategy::impl_ex},
    {"explicit", SolutionStrategy::explicit_dynamics}};

const Choices<LoadingType> loading_type_choices = {
    {"settlement", LoadingType::settlement},
    {"gravity increase", LoadingType::gravity_increase},
    {"strength reduction", LoadingType::strength_reduction},
    {"suction change", LoadingType::suction_change}};

const Choices<SuctionDistribution> suction_distribution_choices = {
    {"uniform", SuctionDistribution::uniform},
    {"hydrostatic", SuctionDistribution::hydrostatic}};

const Choices<SuctionChange> suction_change_choices = {
    {"uniform", SuctionChange::uniform},
    {"water table", SuctionChange::water_table},
    {"wetting front", SuctionChange::wetting_front}};

const Choices<SuctionPath> suction_path_choices = {{"linear", SuctionPath::linear},
                                                   {"geometric", SuctionPath::geometric}};
} // namespace

std::string to_string(const Geometry g)
{
  return choice_name(g, geometry_choices);
}

std::string to_string(const LoadingType t)
{
  return choice_name(t, loading_type_choices);
}

std::string to_string(const SuctionChange c)
{
  return choice_name(c, suction_change_choices);
}

namespace
{
/// Subsection `Macro`, the geometry and the coarse mesh: Dimension, Geometry, Mesh file,
/// the footing and slope dimensions, the cells of the generated meshes.
void declare_domain_entries(dealii::ParameterHandler &prm)
{
  prm.declare_entry("Dimension", "2", Integer(2, 3), "2: plane strain, 3: 3D.");
  prm.declare_entry(
      "Geometry",
      "footing",
      Selection(choice_names(geometry_choices)),
      "footing: half domain [0, Width] x [-Depth, 0] with a rigid strip footing "
      "at x in [0, B/2] (x = 0 symmetry); slope: plane-strain slope or vertical "
      "cut (Slope angle 90), crest at y = 0.");
  prm.declare_entry(
      "Mesh file",
      "",
      dealii::Patterns::Anything(),
      "Optional mesh file (gmsh .msh, .ucd, .inp) instead of the generated mesh; "
      "boundary ids 0 left, 1 right, 2 base, 3 surface (4, 5 z faces in 3D). "
      "Empty: generated.");
  prm.declare_entry(
      "Width", "10", Double(0.0), "[m] footing: half-domain width; slope: domain width.");
  prm.declare_entry(
      "Depth", "6", Double(0.0), "[m] footing: depth of the domain below the surface.");
  prm.declare_entry("Length", "1", Double(0.0), "[m] extent in z (3D only).");
  prm.declare_entry(
      "Footing width", "2", Double(0.0), "[m] full width B of the strip footing.");
  prm.declare_entry("Rough footing",
                    "true",
                    Bool(),
                    "true: no horizontal displacement under the footing; false: smooth.");
  prm.declare_entry("Cells under footing",
                    "4",
                    Integer(1, 1000),
                    "Uniform cells under the half footing (coarse mesh).");
  prm.declare_entry("Cells beside footing",
                    "10",
                    Integer(1, 1000),
                    "Cells from the footing edge to x = Width, growing geometrically.");
  prm.declare_entry("Cells in depth",
                    "8",
                    Integer(1, 1000),
                    "Cells from the surface to the base, growing geometrically.");
  prm.declare_entry("Cells in length", "2", Integer(1, 1000), "Uniform cells in z (3D).");
  prm.declare_entry("Slope height", "5", Double(0.0), "[m] H, toe to crest.");
  prm.declare_entry("Slope angle", "90", Double(1.0, 90.0), "[deg] 90: vertical cut.");
  prm.declare_entry("Toe distance", "10", Double(0.0), "[m] from x = 0 to the toe.");
  prm.declare_entry("Depth below toe", "5", Double(0.0), "[m] soil below the toe level.");
  prm.declare_entry(
      "Cell size", "1", Double(0.0), "[m] coarse cell size of the slope mesh.");
}

/// Subsection `Macro`, the finite element: Global refinements, Finite element degree,
/// Quadrature, B-bar.
void declare_discretisation_entries(dealii::ParameterHandler &prm)
{
  prm.declare_entry("Global refinements",
                    "0",
                    Integer(0, 8),
                    "Uniform refinements of the coarse mesh.");
  prm.declare_entry(
      "Finite element degree", "2", Integer(1, 2), "Degree of FE_Q (1 or 2).");
  prm.declare_entry(
      "Quadrature",
      "full",
      Selection(choice_names(quadrature_choices)),
      "full: QGauss(k+1); reduced: QGauss(k), 2x2 (2x2x2) points for Q2, the "
      "classical choice for plastic limit loads (fully integrated elements lock "
      "under plastic flow and over-estimate them, docs/fe2.md); degree 2 only.");
  prm.declare_entry("B-bar",
                    "false",
                    Bool(),
                    "true: B-bar strain, the volumetric strain of each cell projected "
                    "onto polynomials of degree k-1 (Q1: cell mean, Q2: linear); cures "
                    "the volumetric locking of full integration under plastic flow, "
                    "which over-estimates limit loads (docs/fe2.md).");
}

/// Subsection `Macro`, the linear solves and the assembly: Linear solver, Linear
/// tolerance, Threads per rank.
void declare_linear_solver_entries(dealii::ParameterHandler &prm)
{
  prm.declare_entry(
      "Linear solver",
      "direct",
      Selection(choice_names(linear_solver_choices)),
      "direct: MUMPS (small problems); cg / gmres with BoomerAMG (large; gmres "
      "for non-associated flow).");
  prm.declare_entry(
      "Linear tolerance", "1e-10", Double(0.0, 1.0), "Relative tolerance of cg / gmres.");
  prm.declare_entry(
      "Threads per rank",
      "1",
      Integer(1, 256),
      "Threads of each MPI rank that run its mesh cells' material points in the "
      "assembly (the DEM cells of a rank's Gauss points run in parallel). Results are "
      "bit for bit those of 1 thread: the cells' contributions "
      "are added in the same order. Ranks x threads should not exceed the cores.");
}

/// Subsection `Macro`, Newton: its tolerances, noise floor, patience, iterations, line
/// search.
void declare_newton_entries(dealii::ParameterHandler &prm)
{
  prm.declare_entry("Newton tolerance",
                    "1e-8",
                    Double(0.0, 1.0),
                    "Relative residual |r| / (|f_int| + |f_ext|) for convergence.");
  prm.declare_entry(
      "Newton noise tolerance",
      "0",
      Double(0.0, 1.0),
      "Noise floor of the relative residual (DEM points: the stress noise left by "
      "their unbalanced-force tolerance): a step whose residual is below this and "
      "stagnates (|r_k| > Newton stagnation ratio |r_k-1|, from the second iteration "
      "on) is accepted and marked in curve.csv (newton_at_floor = 1); 0: off (only "
      "Newton tolerance).");
  prm.declare_entry("Newton stagnation ratio",
                    "0.5",
                    Double(0.0, 1.0),
                    "Newton noise tolerance: the residual stagnates when it fell by "
                    "less than this factor in the last iteration [-].");
  prm.declare_entry(
      "Newton patience",
      "0",
      Integer(0, 200),
      "Iterations in a row without a new smallest residual after which Newton "
      "gives up on a step (0: only Max Newton iterations). With Newton noise "
      "tolerance > 0 a step that ends so, or at Max Newton iterations, is "
      "accepted at its best iterate (smallest residual from the first iteration "
      "on) when that lies below the noise tolerance; curve.csv residual_ratio "
      "gives the residual of every accepted step.");
  prm.declare_entry("Max Newton iterations",
                    "15",
                    Integer(1, 200),
                    "Iterations per step before the step is cut.");
  prm.declare_entry(
      "Line search", "true", Bool(), "Backtrack when an iteration raises the residual.");
}

/// Subsection `Macro`, Solution strategy and the entries of impl-ex and explicit.
void declare_strategy_entries(dealii::ParameterHandler &prm)
{
  prm.declare_entry(
      "Solution strategy",
      "newton",
      Selection(choice_names(solution_strategy_choices)),
      "How a load step finds its state (docs/fe2.md, \"Solution strategies\"). "
      "newton: Newton-Raphson to the Newton tolerance (cuts the step otherwise; "
      "stalls once softening points localise). impl-ex: one linear solve per step "
      "with the committed tangent, the points run once to the new strain, the "
      "out-of-balance force carried into the next step (no iteration; error of "
      "first order in the step). explicit: quasi-static explicit dynamics (lumped "
      "stiffness-scaled mass, local damping, no tangent solve; Explicit substeps "
      "time steps per load step, the step size kept fixed at Loading/Initial step).");
  prm.declare_entry("IMPL-EX tolerance",
                    "0",
                    Double(0.0, 1.0),
                    "impl-ex: cut a step whose out-of-balance force after the points "
                    "ran exceeds this share of |f_int| + |f_ext| (0: never cut).");
  prm.declare_entry("IMPL-EX iterations",
                    "1",
                    Integer(1, 100),
                    "impl-ex: evaluations of the points per step at most (1: pure "
                    "IMPL-EX); each further one follows a solve with the same committed "
                    "matrix for the out-of-balance force, until it is below IMPL-EX "
                    "tolerance / 2, or below the tolerance when an iteration gained "
                    "less than 20 % (the points' noise floor). What remains is "
                    "carried into the next step.");
  prm.declare_entry("IMPL-EX acceleration",
                    "0",
                    Integer(0, 20),
                    "impl-ex with IMPL-EX iterations > 1: Anderson acceleration of the "
                    "corrector over this many previous corrections (0: plain corrector "
                    "with the committed matrix, which converges slowly once points "
                    "soften).");
  prm.declare_entry("Explicit substeps",
                    "50",
                    Integer(1, 1000000),
                    "explicit: time steps per load step; the loading rate is one load "
                    "step per this many time steps (twice as many halve the rate).");
  prm.declare_entry(
      "Explicit mass safety",
      "2",
      Double(1.0001, 1e6),
      "explicit: nodal masses m_i = safety sum_j |K_ij| dt^2 / 4 from the committed "
      "tangent (Gershgorin: the central-difference step is stable for safety > 1; "
      "smaller values are refused as unstable).");
  prm.declare_entry("Explicit damping",
                    "0.8",
                    Double(0.0, 0.99),
                    "explicit: local non-viscous damping coefficient (force -d |r_i| "
                    "sign v_i per dof).");
  prm.declare_entry("Explicit tolerance",
                    "0",
                    Double(0.0, 1.0),
                    "explicit: a load step whose out-of-balance force after its "
                    "substeps exceeds this share of |f_int| + |f_ext| continues with "
                    "the boundary held (dynamic relaxation) until it is below, at most "
                    "Explicit hold substeps time steps (0: no hold; the out-of-balance "
                    "is whatever the loading rate leaves).");
  prm.declare_entry("Explicit hold substeps",
                    "1000",
                    Integer(0, 1000000),
                    "explicit with Explicit tolerance > 0: time steps of the hold at "
                    "most; a step still above the tolerance is kept and its "
                    "residual_ratio in curve.csv says so.");
  prm.declare_entry("Explicit motion tolerance",
                    "0",
                    Double(0.0, 1.0),
                    "explicit: the hold also runs until the largest nodal velocity of "
                    "the free dofs is at most this share of the load step's velocity "
                    "(its largest displacement component over Explicit substeps); 0: "
                    "off. A local mechanism (a slope's sliding block) does not come to "
                    "rest: a hold that has run 5 times Explicit substeps with the free "
                    "dofs still at the loading's velocity or faster ends, and a "
                    "load-controlled stage stops there with a collapse at the step "
                    "before (curve.csv motion_ratio; docs/fe2.md).");
}

} // namespace

void MacroParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Macro");
  declare_domain_entries(prm);
  declare_discretisation_entries(prm);
  declare_linear_solver_entries(prm);
  declare_newton_entries(prm);
  declare_strategy_entries(prm);
  prm.leave_subsection();
}

void MacroParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Macro");
  dimension     = prm.get_integer("Dimension");
  geometry      = parse_choice(prm.get("Geometry"), geometry_choices, "Macro/Geometry");
  mesh_file     = prm.get("Mesh file");
  width         = prm.get_double("Width");
  depth         = prm.get_double("Depth");
  length        = prm.get_double("Length");
  footing_width = prm.get_double("Footing width");
  rough_footing = prm.get_bool("Rough footing");
  cells_under_footing  = prm.get_integer("Cells under footing");
  cells_beside_footing = prm.get_integer("Cells beside footing");
  cells_in_depth       = prm.get_integer("Cells in depth");
  cells_in_length      = prm.get_integer("Cells in length");
  slope_height         = prm.get_double("Slope height");
  slope_angle          = prm.get_double("Slope angle");
  toe_distance         = prm.get_double("Toe distance");
  depth_below_toe      = prm.get_double("Depth below toe");
  cell_size            = prm.get_double("Cell size");
  refinements          = prm.get_integer("Global refinements");
  fe_degree            = prm.get_integer("Finite element degree");
  b_bar                = prm.get_bool("B-bar");
  reduced_integration =
      parse_choice(prm.get("Quadrature"), quadrature_choices, "Macro/Quadrature");
  linear_solver = parse_choice(
      prm.get("Linear solver"), linear_solver_choices, "Macro/Linear solver");
  linear_tolerance        = prm.get_double("Linear tolerance");
  threads_per_rank        = prm.get_integer("Threads per rank");
  newton_tolerance        = prm.get_double("Newton tolerance");
  newton_noise_tolerance  = prm.get_double("Newton noise tolerance");
  newton_stagnation_ratio = prm.get_double("Newton stagnation ratio");
  newton_patience         = prm.get_integer("Newton patience");
  max_newton_iterations   = prm.get_integer("Max Newton iterations");
  line_search             = prm.get_bool("Line search");
  solution_strategy       = parse_choice(
      prm.get("Solution strategy"), solution_strategy_choices, "Macro/Solution strategy");
  impl_ex_tolerance         = prm.get_double("IMPL-EX tolerance");
  impl_ex_iterations        = prm.get_integer("IMPL-EX iterations");
  impl_ex_acceleration      = prm.get_integer("IMPL-EX acceleration");
  explicit_substeps         = prm.get_integer("Explicit substeps");
  explicit_mass_safety      = prm.get_double("Explicit mass safety");
  explicit_damping          = prm.get_double("Explicit damping");
  explicit_tolerance        = prm.get_double("Explicit tolerance");
  explicit_hold_substeps    = prm.get_integer("Explicit hold substeps");
  explicit_motion_tolerance = prm.get_double("Explicit motion tolerance");
  prm.leave_subsection();
  if (geometry == Geometry::footing &&
      !(footing_width > 0.0 && footing_width / 2 < width))
    throw std::invalid_argument("Macro/Footing width = " + std::to_string(footing_width) +
                                " m must lie in (0, 2 Width)");
  if (reduced_integration && fe_degree != 2)
    throw std::invalid_argument("Macro/Quadrature = reduced needs Macro/Finite element "
                                "degree = 2 (Q1 with one point has hourglass modes)");
  if (geometry == Geometry::slope && dimension != 2)
    throw std::invalid_argument("Macro/Geometry = slope needs Macro/Dimension = 2");
}

void LoadingParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Loading");
  prm.declare_entry(
      "Type",
      "settlement",
      Selection(choice_names(loading_type_choices)),
      "settlement: footing pushed down to Maximum settlement, limit = peak load; "
      "gravity increase: gravity multiplied up to Maximum gravity factor, limit = "
      "no equilibrium; strength reduction: factor of safety by bisection on "
      "c/F, tan(phi)/F under gravity; suction change (slope): gravity to 1, then "
      "the suction field changes as Suction change says, limit = collapse (the "
      "suction at failure).");
  prm.declare_entry(
      "Self weight",
      "false",
      Bool(),
      "Gravity acts (unit weight from Material densities, porosity, S_r). For "
      "settlement: geostatic initial stress with K0 = 1 - sin(phi) first.");
  prm.declare_entry("Gravitational acceleration", "9.81", Double(0.0, 100.0), "[m/s^2]");
  prm.declare_entry(
      "Surcharge",
      "0",
      Double(0.0, 1e9),
      "[Pa] settlement: uniform vertical pressure on the free ground surface "
      "beside the footing (an overburden, e.g. of an embedment), a dead load "
      "from the start; the initial vertical stress is Surcharge (+ gamma depth "
      "with Self weight), K0 times that horizontally, and the footing starts "
      "at the same pressure.");
  prm.declare_entry(
      "Maximum settlement", "0.1", Double(0.0), "[m] end of the settlement ramp.");
  prm.declare_entry(
      "Maximum gravity factor", "5", Double(0.0), "[-] end of the gravity ramp.");
  prm.declare_entry(
      "FS lower bound", "0.5", Double(0.0), "[-] strength reduction: stable factor.");
  prm.declare_entry(
      "FS upper bound", "3", Double(0.0), "[-] strength reduction: unstable factor.");
  prm.declare_entry(
      "FS tolerance", "0.01", Double(0.0), "[-] bisection stops at this bracket.");
  prm.declare_entry(
      "Suction distribution",
      "uniform",
      Selection(choice_names(suction_distribution_choices)),
      "uniform: Suction everywhere; hydrostatic: rho_w g (y - y_w) above the "
      "water table y_w = -Water table depth, capped at Suction cap, 0 below.");
  prm.declare_entry("Suction", "0", Double(0.0), "[Pa] uniform matric suction.");
  prm.declare_entry("Water table depth", "1", Double(0.0), "[m] below y = 0.");
  prm.declare_entry(
      "Suction cap", "1e5", Double(0.0), "[Pa] maximum hydrostatic suction.");
  prm.declare_entry(
      "Suction change",
      "uniform",
      Selection(choice_names(suction_change_choices)),
      "Type = suction change: uniform: from the initial field linearly to Final "
      "suction everywhere; water table: the table of the hydrostatic field moves "
      "linearly from Water table depth to Final water table depth (a rise when "
      "smaller; needs Suction distribution = hydrostatic); wetting front: a "
      "horizontal front descends linearly from y = 0 to Final front depth, Final "
      "suction above it, the initial field below.");
  prm.declare_entry("Final suction",
                    "0",
                    Double(0.0),
                    "[Pa] Type = suction change, uniform: the suction at the end; "
                    "wetting front: the suction above the front. >= 0.");
  prm.declare_entry(
      "Suction path",
      "linear",
      Selection(choice_names(suction_path_choices)),
      "Type = suction change, Suction change = uniform: how the suction goes from "
      "Suction s0 to Final suction s1 over the stage's load factor lambda: linear, "
      "s = (1 - lambda) s0 + lambda s1; geometric, s = s0^(1 - lambda) s1^lambda "
      "(equal load steps are equal ratios of suction: fine steps at low suction, "
      "where a wetting slope fails; needs Suction distribution = uniform and both "
      "suctions > 0).");
  prm.declare_entry("Final water table depth",
                    "0",
                    Double(0.0),
                    "[m] below y = 0, Type = suction change, water table: where the "
                    "table ends. >= 0.");
  prm.declare_entry("Final front depth",
                    "1",
                    Double(0.0),
                    "[m] below y = 0, Type = suction change, wetting front: where the "
                    "front ends. > 0.");
  prm.declare_entry("Initial step",
                    "0.02",
                    Double(0.0, 1.0),
                    "First load-factor increment (share of the ramp).");
  prm.declare_entry("Minimum step",
                    "1e-4",
                    Double(0.0, 1.0),
                    "Below this increment the stage stops (limit).");
  prm.declare_entry("Maximum step", "0.1", Double(0.0, 1.0), "Largest increment.");
  prm.declare_entry(
      "Growth factor", "1.5", Double(1.0, 10.0), "Step growth after a fast step.");
  prm.declare_entry("Fast Newton iterations",
                    "6",
                    Integer(1, 100),
                    "A step with at most this many iterations lets the next one grow.");
  prm.declare_entry(
      "Max new failure share",
      "0.05",
      Double(0.0, 1.0),
      "When more quadrature points than this share reach the envelope in one "
      "step, the next step is cut.");
  prm.declare_entry(
      "Plateau ratio",
      "0.005",
      Double(0.0, 1.0),
      "Peak load: stop when the load rate falls below this share of the initial "
      "rate in two consecutive steps (footing, with Stop at peak).");
  prm.declare_entry(
      "Peak window",
      "0",
      Double(0.0, 100.0),
      "Peak load over a settlement window [m] (with Stop at peak): stop once the "
      "settlement has grown by this much since the largest pressure so far "
      "without a larger one; 0: the Plateau ratio test of consecutive steps.");
  prm.declare_entry("Stop at peak",
                    "true",
                    Bool(),
                    "Footing: stop at the peak load (Plateau ratio); false: go on "
                    "to the Maximum settlement or to the first step without "
                    "equilibrium at the Minimum step.");
  prm.declare_entry(
      "Maximum steps", "400", Integer(1, 100000), "Steps per stage at most.");
  prm.declare_entry("Limit drop",
                    "0.02",
                    Double(0.0, 1.0),
                    "Failure read from the curve (docs/fe2.md, \"Failure detection\"): "
                    "a footing's capacity is a peak when the pressure falls more than "
                    "this share below its largest value after it [-].");
  prm.declare_entry("Plateau tolerance",
                    "0.01",
                    Double(0.0, 1.0),
                    "... or a plateau when the pressure stays within +- this share of "
                    "its mean over the last Plateau window of settlement [-].");
  prm.declare_entry("Plateau window",
                    "0.02",
                    Double(0.0, 100.0),
                    "[m] settlement over which a plateau must hold (0: no plateau "
                    "test); neither found: \"no limit reached\" and no limit "
                    "pressure is written.");
  prm.declare_entry("Collapse rate ratio",
                    "50",
                    Double(1.0, 1e12),
                    "Gravity increase: the slope collapses at the first step whose "
                    "displacement rate d max|u| / d lambda exceeds this many times "
                    "the first step's [-].");
  prm.leave_subsection();
}

void LoadingParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Loading");
  type           = parse_choice(prm.get("Type"), loading_type_choices, "Loading/Type");
  self_weight    = prm.get_bool("Self weight");
  gravity        = prm.get_double("Gravitational acceleration");
  surcharge      = prm.get_double("Surcharge");
  max_settlement = prm.get_double("Maximum settlement");
  max_gravity_factor   = prm.get_double("Maximum gravity factor");
  fs_low               = prm.get_double("FS lower bound");
  fs_high              = prm.get_double("FS upper bound");
  fs_tolerance         = prm.get_double("FS tolerance");
  suction_distribution = parse_choice(prm.get("Suction distribution"),
                                      suction_distribution_choices,
                                      "Loading/Suction distribution");
  suction              = prm.get_double("Suction");
  water_table_depth    = prm.get_double("Water table depth");
  suction_cap          = prm.get_double("Suction cap");
  suction_change       = parse_choice(
      prm.get("Suction change"), suction_change_choices, "Loading/Suction change");
  final_suction = prm.get_double("Final suction");
  suction_path =
      parse_choice(prm.get("Suction path"), suction_path_choices, "Loading/Suction path");
  final_water_table_depth = prm.get_double("Final water table depth");
  final_front_depth       = prm.get_double("Final front depth");
  initial_step            = prm.get_double("Initial step");
  min_step                = prm.get_double("Minimum step");
  max_step                = prm.get_double("Maximum step");
  growth                  = prm.get_double("Growth factor");
  fast_iterations         = prm.get_integer("Fast Newton iterations");
  max_new_failure_share   = prm.get_double("Max new failure share");
  plateau_ratio           = prm.get_double("Plateau ratio");
  peak_window             = prm.get_double("Peak window");
  stop_at_peak            = prm.get_bool("Stop at peak");
  max_steps               = prm.get_integer("Maximum steps");
  limit_drop              = prm.get_double("Limit drop");
  plateau_tolerance       = prm.get_double("Plateau tolerance");
  plateau_window          = prm.get_double("Plateau window");
  collapse_ratio          = prm.get_double("Collapse rate ratio");
  prm.leave_subsection();
  if (!(fs_low < fs_high))
    throw std::invalid_argument(
        "Loading/FS lower bound must be below Loading/FS upper bound");
  if (!(min_step <= initial_step && initial_step <= max_step))
    throw std::invalid_argument(
        "Loading: need Minimum step <= Initial step <= Maximum step");
  if (type == LoadingType::suction_change)
  {
    if (suction_change == SuctionChange::water_table &&
        suction_distribution != SuctionDistribution::hydrostatic)
      throw std::invalid_argument(
          "Loading/Suction change = water table needs Loading/Suction distribution = "
          "hydrostatic (allowed with uniform: Suction change = uniform or wetting "
          "front)");
    if (suction_path == SuctionPath::geometric &&
        (suction_change != SuctionChange::uniform ||
         suction_distribution != SuctionDistribution::uniform))
      throw std::invalid_argument(
          "Loading/Suction path = geometric needs Loading/Suction change = uniform and "
          "Loading/Suction distribution = uniform (allowed otherwise: linear)");
    if (suction_path == SuctionPath::geometric && !(suction > 0.0 && final_suction > 0.0))
      throw std::invalid_argument(
          "Loading/Suction path = geometric needs Loading/Suction and Loading/Final "
          "suction > 0 Pa (given " +
          std::to_string(suction) + " and " + std::to_string(final_suction) + " Pa)");
    if (suction_change == SuctionChange::wetting_front && !(final_front_depth > 0.0))
      throw std::invalid_argument(
          "Loading/Final front depth = " + std::to_string(final_front_depth) +
          " m is not allowed (> 0 m)");
  }
}

double LoadingParameters::suction_change_at(const double y,
                                            const double lambda,
                                            const double water_density) const
{
  if (suction_change == SuctionChange::water_table)
  {
    const double d =
        (1.0 - lambda) * water_table_depth + lambda * final_water_table_depth;
    return std::clamp(water_density * gravity * (y + d), 0.0, suction_cap);
  }
  if (suction_change == SuctionChange::wetting_front)
    return -y < lambda * final_front_depth ? final_suction : suction_at(y, water_density);
  // geometric: a uniform field, both suctions > 0 (checked on reading)
  if (suction_path == SuctionPath::geometric)
    return lambda >= 1.0
               ? final_suction
               : std::pow(suction, 1.0 - lambda) * std::pow(final_suction, lambda);
  return (1.0 - lambda) * suction_at(y, water_density) + lambda * final_suction;
}

double LoadingParameters::suction_at(const double y, const double water_density) const
{
  if (suction_distribution == SuctionDistribution::uniform)
    return suction;
  const double s = water_density * gravity * (y + water_table_depth);
  return std::clamp(s, 0.0, suction_cap);
}

void OutputParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Output");
  prm.declare_entry("Directory",
                    "out/fe2",
                    dealii::Patterns::FileName(dealii::Patterns::FileName::output),
                    "Directory that receives curve.csv, summary.json, used.prm and the "
                    "fields (fields.pvd, fields_NNNN.pvtu/.vtu).");
  prm.declare_entry(
      "Output every",
      "5",
      Integer(0, 100000),
      "Write fields every n converged steps and at the end; 0: at the end only.");
  prm.declare_entry("Write fields", "true", Bool(), "Write .vtu/.pvtu/.pvd fields.");
  prm.leave_subsection();
}

void OutputParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Output");
  directory    = prm.get("Directory");
  every        = prm.get_integer("Output every");
  write_fields = prm.get_bool("Write fields");
  prm.leave_subsection();
}
} // namespace macro
