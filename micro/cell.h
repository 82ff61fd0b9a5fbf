// The periodic DEM cell: spheres in a deforming periodic cell, a compile-time
// scene of effects (micro/effects.h), neighbour search with bins and a Verlet
// skin, leapfrog integration of translations and spins, mixed strain/stress
// control and the measured state (Love-Weber stress per effect, invariants,
// porosity, coordination, unbalanced force, kinetic energy, inertial number).
//
// A Cell is a plain copyable value: copy it to keep a committed state (FE²
// trial/commit), assign it back to revert.
//
// Motion: positions x are Cartesian; velocities v are fluctuations about the
// affine field L x. One step (dt): forces at x(t); body effects with the
// mid-step velocity estimate; v += dt f/m, w += dt t/I; x += dt (v + L x);
// h <- (I + dt L) h. The term -L v of the exact (SLLOD) fluctuation equation
// is neglected, as in Yade's homogeneous deformation (negligible when L dt
// is small, i.e. always in quasi-static runs).
#pragma once

#include "micro/contact.h"
#include "micro/control.h"
#include "micro/damping.h"
#include "micro/effects.h"
#include "micro/periodic_cell.h"
#include "micro/relaxation.h"
#include "micro/sphere.h"

#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace micro
{
/// A run that produced a non-finite value: the message names the step and
/// the sphere (its index in the caller's order).
class DivergenceError : public std::runtime_error
{
 public:
  using std::runtime_error::runtime_error;
};

/// Numerical parameters of a cell.
struct CellParameters
{
  double density       = 2650.0; ///< solid density, including any scaling [kg/m^3]
  double skin          = 0.0;    ///< Verlet skin [m]; <= 0: 0.3 x mean radius
  double time_step     = 0.0;    ///< [s]; <= 0: safety x critical time step
  double safety        = 0.2;    ///< fraction of the critical time step [-]
  double max_skew      = 0.75;   ///< re-map when PeriodicCell::skew() exceeds it [-]
  bool print_time_step = false;  ///< print the time step choice on stderr
  /// A cell too thin for its search range after the re-map is replicated
  /// along its thinnest direction (Cell::replicate) instead of failing; off:
  /// the build throws, as before.
  bool replicate_thin = false;
  /// Largest sphere count of a replicated cell, as a multiple of the count
  /// it was built with [-] (>= 1); beyond it the thin cell throws.
  double max_replication = 8.0;

  void validate() const;
};

/// Quantities measured on a measured step (forces at the step's start).
struct CellMeasure
{
  Mat3 stress = Mat3::Zero();       ///< Love-Weber stress, all effects [Pa] (compr. +)
  Mat3 strain = Mat3::Zero();       ///< -integral of sym(L) dt [-] (compr. +);
                                    ///< trace = -ln(V/V0)
  Invariants inv       = {0, 0, 0}; ///< p, q, Lode angle of stress
  double porosity      = 0.0;       ///< 1 - solid volume / V [-]
  double coordination  = 0.0;       ///< 2 x contacts / N [-]
  std::size_t contacts = 0;         ///< pairs in mechanical contact (overlap, gap < 0);
                                    ///< distant capillary bridges are not contacts
  std::size_t interactions = 0;     ///< pairs with a non-zero force (contacts and
                                    ///< distant bridges)
  double unbalanced = 0.0;      ///< mean |resultant force| / mean |pair force| over the
                                ///< interactions [-]
  double kinetic_energy  = 0.0; ///< of the fluctuating motion and spins [J]
  double inertial_number = 0.0; ///< |D| d_mean sqrt(rho / p) [-] (0 if p <= 0)
  double time            = 0.0; ///< [s]
  std::uint64_t step     = 0;
};

/// The complete mutable state of a Cell as plain arrays (docs/design.md: "copy,
/// export/import its state as arrays"; no file format here). A cell built
/// from the same parameters (any packing of the same sphere count is
/// replaced) that imports it continues bit for bit like the exporting one.
/// Spheres and pairs are in the cell's storage order; pair indices are
/// storage indices; tensors are Eigen matrices (column-major data()).
struct CellState
{
  // ---- spheres, storage order ----
  std::vector<std::uint32_t> id;    ///< caller's index of each record [-]
  std::vector<double> radius;       ///< [m]
  std::vector<Vec3> position;       ///< [m]
  std::vector<Vec3> velocity;       ///< fluctuating velocity [m/s]
  std::vector<Vec3> spin;           ///< [rad/s]
  std::vector<Vec3> build_position; ///< Verlet reference positions [m]
  // ---- pairs, list order ----
  std::vector<std::uint32_t> pair_i, pair_j; ///< storage indices, id(i) < id(j)
  std::vector<std::uint32_t> pair_image;     ///< periodic image of j, < 27
  std::size_t pair_state_size = 0;           ///< doubles per pair (PairModel::state_size)
  std::vector<double> pair_state;            ///< pair_state_size per pair, effect order
  // ---- cell, boundary and clock ----
  Mat3 h                    = Mat3::Identity(); ///< cell matrix [m]
  Mat3 deformation_gradient = Mat3::Identity(); ///< PeriodicCell F [-]
  Mat3 build_h_inv          = Mat3::Identity(); ///< h^-1 at the last rebuild [1/m]
  Mat3 velocity_gradient    = Mat3::Zero();     ///< L [1/s]
  Mat3 strain               = Mat3::Zero();     ///< [-] (compr. +)
  Mat3 servo_stiffness      = Mat3::Zero();     ///< K of the last measure [Pa]
  BoundaryControl control;
  double density     = 0; ///< of the exporting cell (checked on import) [kg/m^3]
  double time_step   = 0; ///< of the exporting cell (checked on import) [s]
  double time        = 0; ///< [s]
  std::uint64_t step = 0, rebuilds = 0, remaps = 0;
  /// Cell::replicate calls (not in coupling's record, cell_state_io.h) [-]
  std::uint64_t replications = 0;
  bool need_rebuild          = true;
  // ---- the last measured step ----
  CellMeasure measure;
  std::vector<Mat3> effect_stress;  ///< per effect [Pa]
  std::vector<double> accumulators; ///< PairModel::accumulator_size numbers
};

namespace simd
{
struct PairSums; // micro/simd_kernels.h
} // namespace simd

namespace detail
{
// Scenes whose pair model is LinearContact and one more effect X: the
// vectorised contact kernel evaluates X lane by lane (simd::pair_forces).
template <typename P>
struct ContactPlusOne : std::false_type
{
  static constexpr bool no_stiffness = false;
};
template <typename X>
struct ContactPlusOne<PairModel<LinearContact, X>>
    // the kernel adds no couples and passes no partner parameters
    : std::bool_constant<!carries_torque<X>() && !has_partner<X>::value>
{
  using Extra = X;
  // the kernel's servo stiffness is the contact's alone
  static constexpr bool no_stiffness = !has_stiffness<X>::value;
};
} // namespace detail

template <typename SceneT>
class Cell
{
 public:
  using Scene      = SceneT;
  using Pair       = typename Scene::Pair;
  using Body       = typename Scene::Body;
  using PairParams = typename Pair::Params;
  using BodyParams = typename Body::Params;
  using PairState  = typename Pair::State;

  /// Whether the unmeasured steps of this scene run the vectorised pair
  /// kernel (simd::pair_forces, on CPUs with AVX2): the dry scene and
  /// LinearContact + one effect without a couple. Every other scene runs the
  /// scalar pair loop everywhere (same results, slower); coupling says so
  /// once at start-up.
  static constexpr bool vectorised_pairs =
      std::is_same_v<Pair, PairModel<LinearContact>> ||
      detail::ContactPlusOne<Pair>::value;
  /// Whether the unmeasured steps run the vectorised integration kernel
  /// (simd::integrate): scenes whose only body effect is LocalDamping.
  static constexpr bool vectorised_integration =
      std::is_same_v<Body, BodyModel<LocalDamping>>;

  /// One entry of the neighbour list: storage indices (id of i < id of j),
  /// the periodic image of j (index into the 27 images), the effects' state.
  struct PairEntry
  {
    std::uint32_t i;
    std::uint32_t j;
    std::uint32_t image; ///< (nx+1) + 3 (ny+1) + 9 (nz+1), n the image of j
    PairState state;
  };

  /// Build a cell from a packing. Validates everything (radii, positions,
  /// overlaps deeper than 10 % of the smaller radius, cell too small for the
  /// search range, a time step above the stability limit) and throws
  /// std::invalid_argument naming the sphere or entry.
  Cell(const Packing &packing,
       const PairParams &pair_params,
       const BodyParams &body_params,
       const CellParameters &parameters);

  // ---- running ----
  /// Set the boundary control (validated; ServoStress::contact needs an
  /// effect of the effective share in the scene, micro/effects.h).
  void set_control(const BoundaryControl &control);
  const BoundaryControl &control() const { return control_; }
  /// Advance n steps; the last one is fully measured (stresses, measures and
  /// the effects' accumulators); the servo steps under stress control (every
  /// servo_interval-th) are measured at the stress level only (per-effect
  /// Love-Weber stresses, counts, unbalanced force: what the servo needs).
  /// In a scene without accumulators (Pair::has_accumulators false: dry,
  /// rolling) the two measures are the same numbers, so the last step is
  /// measured at the stress level (the vectorised kernels, bit for bit the
  /// scalar loop's sums). Throws DivergenceError on a non-finite state.
  void step(std::uint64_t n = 1);
  /// Advance until `stop(measure)` returns true, measuring every `every`
  /// steps, at most max_steps; returns the steps done. The steps and every
  /// result are those of step(every) repeated with the stop test after each,
  /// bit for bit; only the cost differs: a check step is measured at the
  /// stress level (all that `stop` may read: the measure and the per-effect
  /// stresses, not the accumulators) and, when `stop` holds or the budget is
  /// spent, taken again fully measured from a copy of the state before it
  /// (the effects' accumulators then are those of the last step, as after
  /// step(n)). Scenes with positional body effects (walls) measure every
  /// check step fully (their parameters move with the step, not copied).
  std::uint64_t run_until(const std::function<bool(const CellMeasure &)> &stop,
                          std::uint64_t every,
                          std::uint64_t max_steps);
  /// step(n) followed by stop(measure()), returned; the last step is a check
  /// step as in run_until: fully measured (the accumulators) when `stop` holds
  /// or `full` is true, otherwise at the stress level (the accumulators stay
  /// those of an earlier fully measured step until the next one: for a
  /// caller that goes on stepping, e.g. a relaxation after an imposition).
  bool step_and_check(std::uint64_t n,
                      const std::function<bool(const CellMeasure &)> &stop,
                      bool full);
  /// Force a measured step now (a normal step whose forces are measured).
  const CellMeasure &measure_step();
  /// run_until with FIRE (micro/relaxation.h) after every step: the same
  /// steps, measures and stop test, plus the velocity mixing and freezes.
  /// For a relaxation under a fixed boundary: throws std::invalid_argument
  /// if a component is stress controlled, L != 0, the scene has positional
  /// body effects (walls: their forces are not in the power), or
  /// max_time_step_factor x the time step exceeds the critical time step.
  /// The cell's time step is restored at the end.
  std::uint64_t relax_fire(const std::function<bool(const CellMeasure &)> &stop,
                           std::uint64_t every,
                           std::uint64_t max_steps,
                           const FireParameters &fire);

  // ---- results ----
  const CellMeasure &measure() const { return measure_; }
  /// Love-Weber stress of effect E alone at the last measured step [Pa].
  template <typename E>
  Mat3 effect_stress() const
  {
    return effect_stress_[Pair::template index<E>()];
  }
  /// Love-Weber stress of the effects of share `which` at the last measured
  /// step [Pa] (micro/effects.h, stress_share): StressShare::effective is the
  /// effective (skeleton, contact) stress sigma_c, the stress of
  /// LinearContact in the dry, rolling and wet scenes; StressShare::suction
  /// the capillary forces' (zero in a dry scene).
  Mat3 share_stress(const StressShare which) const
  {
    return Pair::share_stress(effect_stress_, which);
  }
  /// The accumulator of effect E at the last fully measured step (the last
  /// step of step(n), measure_step()).
  template <typename E>
  const auto &accumulator() const
  {
    return std::get<Pair::template index<E>()>(acc_);
  }
  /// Stored elastic energy of all pairs at the current positions [J].
  double pair_energy() const;
  /// Kinetic energy of the current (leapfrog half-step) velocities, total
  /// velocity including the affine field [J].
  double kinetic_energy() const;
  /// Total momentum of the fluctuating velocities [kg m/s].
  Vec3 momentum() const;

  // ---- parameters and state ----
  template <typename E>
  typename E::Params &params()
  {
    return std::get<Pair::template index<E>()>(pair_params_);
  }
  const PairParams &pair_params() const { return pair_params_; }
  PairParams &pair_params() { return pair_params_; }
  BodyParams &body_params() { return body_params_; }
  const BodyParams &body_params() const { return body_params_; }
  const CellParameters &parameters() const { return parameters_; }

  double time_step() const { return dt_; }               ///< [s]
  double critical_time_step() const { return dt_crit_; } ///< min sqrt(m/k) [s]
  double skin() const { return skin_; }                  ///< [m]
  const PeriodicCell &cell() const { return cell_; }
  const Mat3 &velocity_gradient() const { return L_; } ///< current L [1/s]
  double time() const { return time_; }                ///< [s]
  std::uint64_t steps() const { return step_; }
  std::uint64_t rebuilds() const { return rebuilds_; }
  std::uint64_t remaps() const { return remaps_; }
  std::uint64_t replications() const { return replications_; }
  std::size_t size() const { return spheres_.size(); }
  double solid_volume() const { return solid_volume_; }   ///< [m^3]
  double mean_diameter() const { return mean_diameter_; } ///< [m]

  /// Spheres in storage (bin) order; id(k) is the caller's index of record k.
  const std::vector<Sphere> &spheres() const { return spheres_; }
  std::uint32_t id(std::size_t k) const { return id_[k]; }
  const std::vector<PairEntry> &pairs() const { return pairs_; }
  /// Geometry of a listed pair at the current positions.
  PairGeometry geometry(const PairEntry &p) const;
  /// The packing as arrays in the caller's order (positions wrapped).
  Packing packing() const;
  /// Bytes held by the cell's arrays (capacity), for memory reports.
  std::size_t memory_bytes() const;
  /// Change the velocity of sphere `id` (caller's index) [m/s], spin [rad/s].
  void set_velocity(std::uint32_t id, const Vec3 &v, const Vec3 &w);

  // ---- state as arrays ----
  /// Everything that evolves (see CellState).
  CellState export_state() const;
  /// Replace the evolving state by `state` (exported by a cell of the same
  /// scene, parameters and density). Validates array sizes, ids (a
  /// permutation), pair indices, images and order, finite values, radii,
  /// the cell, the control, the time step and density against this cell's,
  /// and the effects' states; throws std::invalid_argument naming what is
  /// wrong and leaves the cell unchanged then.
  void import_state(const CellState &state);
  /// Rigidly rotate the whole cell by the rotation R (orthonormal, det 1 to
  /// 1e-12, else std::invalid_argument): positions, velocities, spins,
  /// Verlet references, h, the deformation gradient (R F R^T), L and strain
  /// (R A R^T), the effects' vector states (rotate_state: tangential
  /// springs), the measured stresses; the accumulators of the last measure
  /// are cleared and the next step rebuilds the neighbour list.
  void rotate(const Mat3 &R);
  /// Double the cell along its edge k (column k of h, k in 0..2): every
  /// sphere gets a copy shifted by a_k and every pair is listed twice with
  /// its state, so the system is the same periodic system with a cell twice
  /// as wide in direction k (width k doubles, the others stay). Unchanged:
  /// stresses, the servo stiffness, coordination, forces on each sphere,
  /// the deformation gradient, the strain, the time step, the Verlet
  /// reference (h and the build h doubled alike); doubled: the counts and
  /// sums of the last measure (contacts, kinetic energy, the effects'
  /// accumulators), the solid volume. Sphere ids become 2 id + copy (copy 0
  /// the original, 1 the shifted one; pairs stay ordered by id). Exact in
  /// exact arithmetic, also for the future evolution under the same L (a
  /// state periodic over the smaller cell stays so); round-off differences
  /// then grow with the chaos of the packing. Throws std::invalid_argument
  /// for k outside 0..2, and for scenes with positional body effects (walls
  /// are not periodic). Called by the neighbour build when
  /// CellParameters::replicate_thin is set and the cell is too thin.
  void replicate(int k);

 private:
  // import_state's steps: the checks of the state (nothing changes), then
  // the loads into the copy that replaces the cell.
  static void check_state_spheres(const CellState &state);
  static void check_state_pairs(const CellState &state);
  void check_state_cell(const CellState &state) const;
  void load_state_geometry(const CellState &state);
  void load_state_clock(const CellState &state);
  void load_state_pairs(const CellState &state);
  /// Throws when the cell's smallest width is at most 2 x (cutoff_max_ -
  /// `slack`): 0 where a neighbour list is built; skin_ for a state between
  /// builds (import_state), whose widths shrink by up to the skin before the
  /// next build.
  void validate_geometry_limits(double slack = 0.0) const;
  /// Masses and everything derived from the radii (in the caller's order):
  /// r_max, solid volume, mean diameter, skin, range, time step.
  void derive_from_radii();
  /// The part of derive_from_radii that depends on the set of radii only
  /// through sums (r_max, solid volume, mean diameter, skin, range,
  /// cutoff), without the masses and the time step.
  void derive_sums();
  /// The neighbour list built anew (pairs within the search cutoff, in
  /// spatial order), by its steps: reshape_for_build, take_old_pairs,
  /// sort_into_bins, find_pairs, carry_pair_states, record_build.
  void rebuild();
  /// The cell re-mapped when skewed or thin, a thin cell replicated.
  void reshape_for_build();
  /// The list before a build: its pairs and their (id1, id2) keys, sorted.
  struct OldPairs
  {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keys; ///< key, index
    std::vector<PairEntry> pairs;
  };
  /// The key (id of i, id of j) of the pair of storage indices i, j.
  std::uint64_t pair_key(std::uint32_t i, std::uint32_t j) const;
  /// Moves the list out of pairs_ (empty after it) with its keys.
  OldPairs take_old_pairs();
  /// The search bins (in reduced coordinates, at least the cutoff wide) and
  /// each sphere's bin, after the spheres are sorted by bin.
  struct NeighbourBins
  {
    std::array<int, 3> n{};             ///< bins per direction
    std::vector<std::uint32_t> start;   ///< first sphere of each bin, and n
    std::vector<std::array<int, 3>> of; ///< each sphere's bin
  };
  /// One of the 27 bins around a sphere's: its index, the periodic image.
  struct NeighbourBin
  {
    std::size_t bin;
    std::uint32_t image;
  };
  /// Wraps the positions into the cell and sorts the spheres (and id_) by
  /// bin (a counting sort: spatial order for the pair loop).
  NeighbourBins sort_into_bins();
  /// Every pair within the search cutoff into pairs_, per sphere i sorted
  /// by j, with a fresh state.
  void find_pairs(const NeighbourBins &bins);
  /// The bin at offset d (each -1, 0 or 1) from sphere i's.
  NeighbourBin neighbour_bin(const NeighbourBins &bins,
                             std::uint32_t i,
                             const std::array<int, 3> &d) const;
  /// The pairs of sphere i with the later spheres of one bin.
  void add_pairs_in_bin(std::uint32_t i,
                        const NeighbourBin &nbin,
                        const NeighbourBins &bins,
                        const std::array<Vec3, 27> &shift);
  /// The effects' states of the pairs that persist, from the old list.
  void carry_pair_states(const OldPairs &old);
  /// The build's reference positions and cell, the counters.
  void record_build();
  /// One step; Measure: stresses, stiffness and measures (what the servo
  /// needs); Full: also the effects' accumulators.
  template <bool Measure, bool Full>
  void step_impl();
  /// What the pair loop of a measured step sums: the Love-Weber stress per
  /// effect (times the volume), the counts and the force sum.
  struct PairTotals
  {
    typename Pair::Stresses stress{};
    std::size_t contacts = 0; ///< pairs in mechanical contact (gap < 0)
    std::size_t loaded   = 0; ///< pairs with a non-zero force
    double force_sum     = 0; ///< sum of |pair force| [N]
  };
  /// What the integration of a step sums and finds.
  struct IntegrationTotals
  {
    Mat3 A;                   ///< I + dt L
    Mat3 F_rel;               ///< deformation since the last neighbour build
    double disp2_max     = 0; ///< largest squared non-affine displacement [m^2]
    double resultant_sum = 0; ///< sum of |resultant force| [N] (measured steps)
    double kinetic       = 0; ///< at mid-step [J] (measured steps)
    std::size_t bad      = 0; ///< a sphere with a non-finite state (n: none)
  };
  /// step_impl's parts, in order: forces and torques of every pair (the
  /// vectorised kernel first where the scene has one, the scalar loop for
  /// the rest), the leapfrog update of the spheres, the cell's own update
  /// with the divergence checks, and the measures of a measured step.
  template <bool Measure, bool Full>
  void pair_forces(const std::array<Vec3, 27> &shift, PairTotals &tot);
  /// pair_forces' steps: the vectorised kernel (unmeasured and servo steps,
  /// not the effects' accumulators of a full measure, of the dry scene and
  /// of contact + X where X adds no stiffness: K's k is the contact's kn)
  /// with its sums, then the scalar loop, pair by pair: its geometry, the
  /// effects, the wrenches, the measures.
  template <bool Measure, bool Full>
  static constexpr bool simd_pair_step =
      !Full && vectorised_pairs &&
      (std::is_same_v<Pair, PairModel<LinearContact>> || !Measure ||
       detail::ContactPlusOne<Pair>::no_stiffness);
  template <bool Measure>
  std::size_t simd_pair_forces(const std::array<Vec3, 27> &shift, PairTotals &tot);
  void take_simd_sums(const simd::PairSums &sums, PairTotals &tot);
  template <bool Measure, bool Full>
  void scalar_pair_forces(std::size_t first,
                          const std::array<Vec3, 27> &shift,
                          PairTotals &tot);
  /// What the scalar pair loop reads of the cell, copied once.
  struct ScalarPairInput
  {
    const Sphere *spheres;
    Wrench *wrench;
    double range; ///< search range beyond contact [m]
    double dt;    ///< [s]
    double L[9];  ///< velocity gradient, row-major [1/s]
  };
  static bool pair_geometry(const ScalarPairInput &in,
                            const PairEntry &p,
                            const Vec3 &sh,
                            PairGeometry &g);
  static void add_pair_wrench(Wrench *wr,
                              const PairEntry &p,
                              const PairGeometry &g,
                              const Vec3 &f,
                              const Vec3 &couple);
  void measure_pair(const PairGeometry &g, const Vec3 &f, PairTotals &tot);
  template <bool Measure, bool Full>
  IntegrationTotals integrate();
  void advance_cell(const IntegrationTotals &it);
  void store_measure(const PairTotals &tot, const IntegrationTotals &it);
  /// One step of step(n): `last` fully measured, servo steps measured.
  void advance(bool last, bool servoed);
  /// A fully measured step: step_impl<true, true>, or <true, false> where
  /// the scene has no accumulators (the same numbers, see step).
  void full_step();
  /// What a check step changes, copied before it (check_step).
  struct CheckCopy
  {
    std::vector<Sphere> spheres;
    std::vector<PairEntry> pairs;
    PeriodicCell cell;
    Mat3 L      = Mat3::Zero();
    Mat3 strain = Mat3::Zero();
    double dt = 0, time = 0;
    std::uint64_t step = 0;
  };
  /// The last step before a stop test (run_until, relax_fire,
  /// step_and_check), then `after()` (relax_fire: the FIRE update; it must
  /// be repeatable: called again after a retake), then the test; returns its
  /// result. Measured at the stress level; when the test holds, the state
  /// is put back from `copy` and the step (and after()) taken again fully
  /// measured. `full`: fully measured at once (the last step of a budget).
  template <typename After>
  bool check_step(const std::function<bool(const CellMeasure &)> &stop,
                  bool servoed,
                  bool full,
                  CheckCopy &copy,
                  After &&after);
  void servo();
  /// FIRE after a step (micro/relaxation.h): power, mixing or freeze.
  struct FireState
  {
    double alpha      = 0.0;
    unsigned positive = 0; ///< P > 0 steps in a row
  };
  void fire_update(const FireParameters &fire, double dt0, FireState &state);

  PeriodicCell cell_;
  PairParams pair_params_;
  BodyParams body_params_;
  CellParameters parameters_;
  BoundaryControl control_;

  std::vector<Sphere> spheres_;
  std::vector<Wrench> wrench_;
  std::vector<std::uint32_t> id_;
  std::vector<Vec3> x_build_; ///< positions at the last rebuild [m]
  std::vector<PairEntry> pairs_;
  Mat3 h_build_inv_ = Mat3::Identity();

  Mat3 L_      = Mat3::Zero();
  Mat3 strain_ = Mat3::Zero();
  Mat3 K_      = Mat3::Zero(); ///< servo stiffness per component [Pa]
  double dt_ = 0, dt_crit_ = 0, skin_ = 0, range_ = 0, r_max_ = 0, cutoff_max_ = 0;
  double solid_volume_ = 0, mean_diameter_ = 0, density_ = 0;
  double time_        = 0;
  std::uint64_t step_ = 0, rebuilds_ = 0, remaps_ = 0, replications_ = 0;
  std::size_t built_size_ = 0; ///< spheres at construction (replication cap)
  bool need_rebuild_      = true;

  CellMeasure measure_;
  typename Pair::Stresses effect_stress_{};
  typename Pair::Accumulators acc_{};
};

} // namespace micro

#include "micro/cell_impl.h"
