// The effect interface of the DEM cell: how interactions are written and
// composed at compile time (STYLE.md "Shape of the code"; exaDEM-like).
//
// ============================ PAIR EFFECTS ==================================
// A pair effect is a type E with only static members:
//
//   struct E
//   {
//     struct Params { ...; void validate() const; };   // user parameters
//     struct State  { ... };    // per-pair history; State{} = "nothing here"
//
//     // Largest surface gap [m] at which the effect may act on any pair of the
//     // scene (0 for contact, the rupture gap for a liquid bridge). r_max is
//     // the largest sphere radius [m]. The neighbour search range is
//     // r1 + r2 + max over effects of range() + skin.
//     static double range(const Params &p, double r_max);
//
//     // Called every step for every pair whose gap < PairModel::range (the
//     // max over the scene's effects), in a fixed order. Reads the geometry,
//     // updates its own State, ADDS its force on sphere 2 [N] to `force`
//     // (sphere 1 gets -force). The force acts at the contact point
//     // c = x1 + a1 n (a1 = r1 + gap/2), so a component normal to n makes
//     // torques -a1 n x f on sphere 1 and -a2 n x f on sphere 2 (computed by
//     // the cell; angular momentum is conserved). A central force (liquid
//     // bridge) is `force += F_attr * (-g.normal)` for an attraction F_attr.
//     static void apply(const Params &p, const PairGeometry &g, State &s,
//                       Vec3 &force);
//
//     // ---- optional members (detected at compile time) ----
//     // A couple: an effect that also carries a torque (rolling resistance,
//     // micro/rolling.h) defines apply with one more argument instead,
//     //   static void apply(const Params &p, const PairGeometry &g, State &s,
//     //                     Vec3 &force, Vec3 &torque);
//     // ADDING a pure couple on sphere 2 [N m] to `torque` (sphere 1 gets
//     // -torque; no lever arm, so angular momentum is conserved). A couple
//     // does not enter the Love-Weber stress. Scenes whose effects carry no
//     // couple compile exactly as before (PairModel::has_torque is false and
//     // the cell's couple code is discarded by `if constexpr`); a scene with
//     // one runs the scalar pair loop (Cell::vectorised_pairs is false).
//     // A partner: an effect that needs another effect's parameters (the
//     // contact's stiffness for a rolling stiffness and a limit moment)
//     // names it, `using Partner = LinearContact;`, and receives them as the
//     // second argument of apply:
//     //   static void apply(const Params &p, const Partner::Params &pp,
//     //                     const PairGeometry &g, State &s, Vec3 &force
//     //                     [, Vec3 &torque]);
//     struct Accumulator { ... };   // per-effect sums, default = zero;
//                                   // if present, accumulate() is required
//     // Called on fully measured steps only (the last of Cell::step(n),
//     // measure_step(); not on the stress-only steps of the servo), after
//     // apply, for the same pairs, with this effect's own force on sphere 2:
//     // add per-pair tensors/volumes.
//     static void accumulate(const Params &p, const PairGeometry &g,
//                            const State &s, const Vec3 &force, Accumulator &a);
//     // Normal stiffness of a pair of radii r1, r2 [N/m]: time step and
//     // stress-servo gain (omit for effects that add no stiffness).
//     static double stiffness(const Params &p, double r1, double r2);
//     // Stored (elastic) energy of the pair [J] (for energy balance checks).
//     static double energy(const Params &p, const PairGeometry &g,
//                          const State &s);
//     // Is the pair "bonded" by this effect (counted as a contact / bridge)?
//     static bool active(const PairGeometry &g, const State &s);
//
//     // ---- state as numbers (required unless State is an empty type; a
//     // compile-time check in PairModel) ----
//     static constexpr std::size_t state_size = N;  // doubles per pair
//     // Write the state as exactly state_size doubles (bit-exact values).
//     static void save_state(const State &s, double *out);
//     // Restore a state written by save_state for the pair of geometry g:
//     // the numbers are taken as saved, process-local handles (caches) are
//     // re-attached; throws std::invalid_argument on an impossible value.
//     static void load_state(const Params &p, const PairGeometry &g,
//                            const double *in, State &s);
//     // optional: rotate the vectors in a state by the rotation R (a rigid
//     // rotation of the whole cell, Cell::rotate); required when the State
//     // holds vectors or tensors, omitted for scalar states:
//     static void rotate_state(State &s, const Mat3 &R);
//     // and, when the effect has an Accumulator (required then):
//     static constexpr std::size_t accumulator_size = M;
//     static void save_accumulator(const Accumulator &a, double *out);
//     static void load_accumulator(const double *in, Accumulator &a);
//
//     // ---- optional: the effect's input entries, as data ----
//     // An effect that a scene adds to the dry contacts (rolling resistance)
//     // names the entries that set its Params in an input file; micro reads
//     // no input file, coupling declares and reads them (coupling/point/
//     // scenes.h). The first entry is the switch: 0 = the effect is off.
//     static constexpr const char *name = "...";
//     static constexpr std::array<ParameterEntry<Params>, K> entries = {...};
//
//     // ---- optional: the effect's share of the stress ----
//     // Which part of the stress split (docs/physics.md §3: total = effective
//     // + capillary) the effect's Love-Weber sum is. Omitted: effective, a
//     // part of the skeleton stress sigma_c (contacts; a couple adds nothing
//     // to it). A capillary effect (the liquid bridge, micro/capillary/
//     // pendular_bridge.h) says
//     static constexpr StressShare stress_share = StressShare::suction;
//     // and the effective stress excludes it. From it: PairModel::share_stress
//     // and Cell::share_stress (the sum of one share's effects; the effective
//     // one is what ServoStress::contact holds), PairModel::has_suction_share
//     // (coupling: a scene that carries a suction stress).
//   };
//
// Per-pair state lifetime: the state of a pair (i, j) is kept, keyed by the
// spheres' identities, across neighbour-list rebuilds, re-sorts and cell
// re-maps, as long as the pair stays within the search range. When a pair's
// gap reaches PairModel::range it is reset to State{} (no effect can act
// there), and a pair dropped from the list by a rebuild is far beyond range.
// So a liquid bridge that forms at contact and survives until its rupture gap
// (<= its range()) needs nothing more than a `bool exists` in its State.
//
// Stress: on measured steps the cell adds, for every effect separately, the
// Love-Weber sum sigma_E = (1/V) sum_pairs f_E (x) l (f_E the effect's force
// on sphere 2, l = x2 - x1 the minimum-image branch vector), so a repulsive
// force gives a positive (compressive) normal stress: the geomechanics
// convention. Cell::effect_stress<E>() returns it, Cell::accumulator<E>() the
// effect's own sums (e.g. chi, B, M and bridge volumes of a capillary effect).
//
// Cost: PairModel<LinearContact> stores only LinearContact::State per pair and
// contains no code of any other effect; an effect absent from the scene costs
// no memory and no time.
//
// ============================ BODY EFFECTS ==================================
// A body effect B acts on one sphere after the pair loop (damping, gravity):
//
//   struct B
//   {
//     struct Params { ...; void validate() const; };
//     // f, t: resultant force [N] and torque [N m] of the pair loop, modified
//     // in place; v, w: the sphere's fluctuating velocity and spin estimated
//     // at the force time; m the mass [kg].
//     static void apply(const Params &p, const Vec3 &v, const Vec3 &w,
//                       double m, Vec3 &f, Vec3 &t);
//   };
//
// Optional members of a body effect (detected at compile time; micro/walls.h
// is the example): apply() itself may be omitted;
//     // Positional force [N] added to sphere at x [m] of radius r [m] before
//     // the unbalanced-force measure and before the velocity effects (walls,
//     // gravity): p is mutable so the effect can sum its own reactions.
//     static void add_forces(Params &p, const Vec3 &x, double r, Vec3 &f,
//                            Vec3 &t);
//     // Called once per step before the body loop with the step dt [s]
//     // (move boundaries, reset the reaction sums of the step).
//     static void begin_step(Params &p, double dt);
//
// Composition: using DryPair = PairModel<LinearContact>;
//              using DryBody = BodyModel<LocalDamping>;
//              using DryScene = Scene<DryPair, DryBody>;   (micro/dry.h)
//              a wet scene: Scene<PairModel<LinearContact, PendularBridge>,
//                                 BodyModel<LocalDamping>>
#pragma once

#include "micro/tensor.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

namespace micro
{
/// Geometry and kinematics of one pair, computed by the cell for apply().
/// Sphere 1 has the lower index; all vectors are Cartesian.
struct PairGeometry
{
  Vec3 branch;     ///< l = x2 - x1, minimum image [m]
  Vec3 normal;     ///< n = l/|l| (from 1 to 2) [-]
  double distance; ///< |l| [m]
  double gap;      ///< |l| - r1 - r2 [m]; negative = overlap
  double r1;       ///< radius of sphere 1 [m]
  double r2;       ///< radius of sphere 2 [m]
  double a1;       ///< lever arm of sphere 1 to the contact point, r1 + gap/2 [m]
  double a2;       ///< lever arm of sphere 2, r2 + gap/2 [m] (a1 + a2 = |l|)
  Vec3 v_rel;      ///< velocity of the contact point of 2 relative to 1,
                   ///< including spins and the affine field L l [m/s]
  Vec3 w1;         ///< spin of sphere 1 [rad/s]
  Vec3 w2;         ///< spin of sphere 2 [rad/s]
  double dt;       ///< time step [s]
};

/// One input entry of an effect's Params (see "the effect's input entries"
/// above): the value of `member` must lie in [lo, hi] ((lo, hi] when
/// lo_open); its default is the member's in Params{}.
template <typename Params>
struct ParameterEntry
{
  const char *name; ///< entry name in the input file
  double Params::*member;
  double lo, hi;    ///< allowed range
  bool lo_open;     ///< lo itself excluded
  const char *unit; ///< e.g. "-", "Pa"
  const char *doc;  ///< documentation of the entry
};

/// Which share of the stress a pair effect's forces are (the optional member
/// `stress_share`, above): the effective (skeleton, contact) stress, or a
/// capillary (suction) share that the effective stress excludes.
enum class StressShare
{
  effective,
  suction
};

/// Scene of effects: a pair model and a body model.
template <typename PairModelT, typename BodyModelT>
struct Scene
{
  using Pair = PairModelT;
  using Body = BodyModelT;
};

namespace detail
{
struct NoAccumulator
{
};
template <typename E, typename = void>
struct accumulator_of
{
  using type = NoAccumulator;
};
template <typename E>
struct accumulator_of<E, std::void_t<typename E::Accumulator>>
{
  using type = typename E::Accumulator;
};
template <typename E, typename = void>
struct has_accumulate : std::false_type
{
};
template <typename E>
struct has_accumulate<E, std::void_t<typename E::Accumulator>> : std::true_type
{
};
template <typename E, typename = void>
struct has_stiffness : std::false_type
{
};
template <typename E>
struct has_stiffness<
    E,
    std::void_t<decltype(E::stiffness(std::declval<typename E::Params>(), 1.0, 1.0))>>
    : std::true_type
{
};
template <typename E, typename = void>
struct has_energy : std::false_type
{
};
template <typename E>
struct has_energy<E,
                  std::void_t<decltype(E::energy(std::declval<typename E::Params>(),
                                                 std::declval<PairGeometry>(),
                                                 std::declval<typename E::State>()))>>
    : std::true_type
{
};
template <typename E, typename = void>
struct has_active : std::false_type
{
};
template <typename E>
struct has_active<E,
                  std::void_t<decltype(E::active(std::declval<PairGeometry>(),
                                                 std::declval<typename E::State>()))>>
    : std::true_type
{
};
// State as numbers: an empty State needs nothing, any other the three members.
template <typename E, typename = void>
struct has_state_io : std::false_type
{
};
template <typename E>
struct has_state_io<
    E,
    std::void_t<decltype(E::state_size),
                decltype(E::save_state(std::declval<const typename E::State &>(),
                                       std::declval<double *>())),
                decltype(E::load_state(std::declval<const typename E::Params &>(),
                                       std::declval<const PairGeometry &>(),
                                       std::declval<const double *>(),
                                       std::declval<typename E::State &>()))>>
    : std::true_type
{
};
template <typename E, typename = void>
struct has_accumulator_io : std::false_type
{
};
template <typename E>
struct has_accumulator_io<
    E,
    std::void_t<decltype(E::accumulator_size),
                decltype(E::save_accumulator(
                    std::declval<const typename E::Accumulator &>(),
                    std::declval<double *>())),
                decltype(E::load_accumulator(std::declval<const double *>(),
                                             std::declval<typename E::Accumulator &>()))>>
    : std::true_type
{
};
template <typename E, typename = void>
struct has_rotate_state : std::false_type
{
};
template <typename E>
struct has_rotate_state<
    E,
    std::void_t<decltype(E::rotate_state(std::declval<typename E::State &>(),
                                         std::declval<const Mat3 &>()))>> : std::true_type
{
};
template <typename E>
constexpr bool state_serialisable()
{
  return std::is_empty_v<typename E::State> || has_state_io<E>::value;
}
template <typename E>
constexpr bool accumulator_serialisable()
{
  return !has_accumulate<E>::value || has_accumulator_io<E>::value;
}
template <typename E>
constexpr std::size_t state_size_of()
{
  if constexpr (has_state_io<E>::value)
    return E::state_size;
  else
    return 0;
}
template <typename E>
constexpr std::size_t accumulator_size_of()
{
  if constexpr (has_accumulator_io<E>::value)
    return E::accumulator_size;
  else
    return 0;
}

// An effect that names the effect whose parameters its apply() reads.
template <typename E, typename = void>
struct has_partner : std::false_type
{
};
template <typename E>
struct has_partner<E, std::void_t<typename E::Partner>> : std::true_type
{
};
template <typename E, bool = has_partner<E>::value>
struct partner_params
{
  struct type
  {
  };
};
template <typename E>
struct partner_params<E, true>
{
  using type = typename E::Partner::Params;
};
// An effect whose apply() also adds a couple (the torque argument).
template <typename E, typename = void>
struct carries_torque_plain : std::false_type
{
};
template <typename E>
struct carries_torque_plain<
    E,
    std::void_t<decltype(E::apply(std::declval<const typename E::Params &>(),
                                  std::declval<const PairGeometry &>(),
                                  std::declval<typename E::State &>(),
                                  std::declval<Vec3 &>(),
                                  std::declval<Vec3 &>()))>> : std::true_type
{
};
template <typename E, typename = void>
struct carries_torque_partner : std::false_type
{
};
template <typename E>
struct carries_torque_partner<
    E,
    std::void_t<decltype(E::apply(
        std::declval<const typename E::Params &>(),
        std::declval<const typename partner_params<E>::type &>(),
        std::declval<const PairGeometry &>(),
        std::declval<typename E::State &>(),
        std::declval<Vec3 &>(),
        std::declval<Vec3 &>()))>> : std::true_type
{
};
template <typename E>
constexpr bool carries_torque()
{
  if constexpr (has_partner<E>::value)
    return carries_torque_partner<E>::value;
  else
    return carries_torque_plain<E>::value;
}

// The share of the stress of an effect (default: effective).
template <typename E, typename = void>
struct stress_share_of : std::integral_constant<StressShare, StressShare::effective>
{
};
template <typename E>
struct stress_share_of<E, std::void_t<decltype(E::stress_share)>>
    : std::integral_constant<StressShare, E::stress_share>
{
};

template <typename T, typename... Ts>
constexpr std::size_t index_of()
{
  constexpr bool matches[] = {std::is_same_v<T, Ts>...};
  for (std::size_t k = 0; k < sizeof...(Ts); ++k)
    if (matches[k])
      return k;
  return sizeof...(Ts);
}
} // namespace detail

/// Compile-time composition of pair effects (see the top of this file).
template <typename... Effects>
struct PairModel
{
  static_assert(sizeof...(Effects) > 0, "a pair model needs at least one effect");
  static constexpr std::size_t size = sizeof...(Effects);
  using Params                      = std::tuple<typename Effects::Params...>;
  using State                       = std::tuple<typename Effects::State...>;
  using Accumulators = std::tuple<typename detail::accumulator_of<Effects>::type...>;
  /// Per-effect Love-Weber stress of one evaluation.
  using Stresses = std::array<Mat3, size>;

  static_assert((detail::state_serialisable<Effects>() && ...),
                "every effect with a non-empty State must define state_size, "
                "save_state and load_state (micro/effects.h, state as numbers)");
  static_assert((detail::accumulator_serialisable<Effects>() && ...),
                "every effect with an Accumulator must define accumulator_size, "
                "save_accumulator and load_accumulator (micro/effects.h)");
  /// Whether some effect adds a couple (micro/effects.h, "A couple").
  static constexpr bool has_torque = (false || ... || detail::carries_torque<Effects>());
  /// Whether some effect has an Accumulator: only then does a fully measured
  /// step give more than a step measured at the stress level (Cell's check
  /// steps, micro/cell_impl.h).
  static constexpr bool has_accumulators =
      (false || ... || detail::has_accumulate<Effects>::value);

  /// The share of the stress of effect k (micro/effects.h, stress_share).
  static constexpr std::array<StressShare, size> shares = {
      detail::stress_share_of<Effects>::value...};
  /// Number of effects of share `which`.
  static constexpr std::size_t share_count(const StressShare which)
  {
    std::size_t n = 0;
    for (const StressShare s : shares)
      n += s == which ? 1 : 0;
    return n;
  }
  /// Position of the first effect of share `which` (size if none).
  static constexpr std::size_t first_of_share(const StressShare which)
  {
    for (std::size_t k = 0; k < size; ++k)
      if (shares[k] == which)
        return k;
    return size;
  }
  /// Whether some effect's forces are a suction (capillary) share.
  static constexpr bool has_suction_share = share_count(StressShare::suction) > 0;

  /// Sum of the per-effect stresses `s` of the effects of share `which`, in
  /// effect order (the first one's as it is: a share of one effect is that
  /// effect's stress, bit for bit); zero if the share has none.
  static Mat3 share_stress(const Stresses &s, const StressShare which)
  {
    Mat3 sum   = Mat3::Zero();
    bool first = true;
    for (std::size_t k = 0; k < size; ++k)
      if (shares[k] == which)
      {
        if (first)
          sum = s[k];
        else
          sum += s[k];
        first = false;
      }
    return sum;
  }

  /// Doubles per pair of all effects' states, in effect order.
  static constexpr std::size_t state_size = (0 + ... + detail::state_size_of<Effects>());
  /// Doubles of all effects' accumulators, in effect order.
  static constexpr std::size_t accumulator_size =
      (0 + ... + detail::accumulator_size_of<Effects>());

  /// Write a pair's states as state_size doubles.
  static void save_state(const State &s, double *out)
  {
    save_state_impl(s, out, std::index_sequence_for<Effects...>{});
  }
  /// Restore a pair's states from state_size doubles (see load_state above).
  static void
  load_state(const Params &p, const PairGeometry &g, const double *in, State &s)
  {
    load_state_impl(p, g, in, s, std::index_sequence_for<Effects...>{});
  }
  /// Rotate the vector parts of a pair's states (effects with rotate_state).
  static void rotate_state(State &s, const Mat3 &R)
  {
    rotate_impl(s, R, std::index_sequence_for<Effects...>{});
  }
  static void save_accumulators(const Accumulators &a, double *out)
  {
    save_acc_impl(a, out, std::index_sequence_for<Effects...>{});
  }
  static void load_accumulators(const double *in, Accumulators &a)
  {
    load_acc_impl(in, a, std::index_sequence_for<Effects...>{});
  }

  /// Position of effect E in the list (compile error if absent).
  template <typename E>
  static constexpr std::size_t index()
  {
    constexpr std::size_t k = detail::index_of<E, Effects...>();
    static_assert(k < size, "effect not in this pair model");
    return k;
  }
  template <typename E>
  static constexpr bool contains()
  {
    return detail::index_of<E, Effects...>() < size;
  }

  static void validate(const Params &p)
  {
    std::apply([](const auto &...e) { (e.validate(), ...); }, p);
  }

  /// Largest interaction gap of all effects [m].
  static double range(const Params &p, double r_max)
  {
    double r = 0.0;
    apply_each(p,
               [&](auto tag, const auto &pe)
               {
                 using E = typename decltype(tag)::type;
                 r       = std::max(r, E::range(pe, r_max));
               });
    return r;
  }

  /// Sum of the normal stiffnesses of the effects that define one [N/m].
  static double stiffness(const Params &p, double r1, double r2)
  {
    double k = 0.0;
    apply_each(p,
               [&](auto tag, const auto &pe)
               {
                 using E = typename decltype(tag)::type;
                 if constexpr (detail::has_stiffness<E>::value)
                   k += E::stiffness(pe, r1, r2);
               });
    return k;
  }

  /// Stored energy of a pair [J] (effects without energy() count 0).
  static double energy(const Params &p, const PairGeometry &g, const State &s)
  {
    double e = 0.0;
    apply_each_state(p,
                     s,
                     [&](auto tag, const auto &pe, const auto &se)
                     {
                       using E = typename decltype(tag)::type;
                       if constexpr (detail::has_energy<E>::value)
                         e += E::energy(pe, g, se);
                     });
    return e;
  }

  /// Whether effect E reports the pair active (false if E has no active()).
  template <typename E>
  static bool active(const PairGeometry &g, const State &s)
  {
    if constexpr (detail::has_active<E>::value)
      return E::active(g, std::get<index<E>()>(s));
    else
      return false;
  }

  /// Evaluate all effects on one pair: total force on sphere 2 [N]. With
  /// Measure, also per-effect f (x) l into `stress` (not yet divided by V);
  /// with Full as well, the effects' accumulators (the costly part of a
  /// capillary effect: only on recorded steps, not on servo steps).
  template <bool Measure, bool Full = Measure>
  static Vec3 evaluate(const Params &p,
                       const PairGeometry &g,
                       State &s,
                       Stresses *stress,
                       Accumulators *acc)
  {
    static_assert(!has_torque, "a scene with couples evaluates with a torque");
    Vec3 total = Vec3::Zero();
    Vec3 couple; // unused: no effect adds one
    evaluate_impl<Measure, Full>(
        p, g, s, stress, acc, total, couple, std::index_sequence_for<Effects...>{});
    return total;
  }

  /// The same for a scene with couples (has_torque): also ADDS the couples
  /// on sphere 2 [N m] to `couple` (sphere 1 gets -couple).
  template <bool Measure, bool Full = Measure>
  static Vec3 evaluate(const Params &p,
                       const PairGeometry &g,
                       State &s,
                       Stresses *stress,
                       Accumulators *acc,
                       Vec3 &couple)
  {
    Vec3 total = Vec3::Zero();
    evaluate_impl<Measure, Full>(
        p, g, s, stress, acc, total, couple, std::index_sequence_for<Effects...>{});
    return total;
  }

 private:
  template <typename E>
  struct Tag
  {
    using type = E;
  };
  template <typename F>
  static void apply_each(const Params &p, F &&f)
  {
    apply_each_impl(p, f, std::index_sequence_for<Effects...>{});
  }
  template <typename F, std::size_t... I>
  static void apply_each_impl(const Params &p, F &f, std::index_sequence<I...>)
  {
    (f(Tag<Effects>{}, std::get<I>(p)), ...);
  }
  template <typename F>
  static void apply_each_state(const Params &p, const State &s, F &&f)
  {
    apply_each_state_impl(p, s, f, std::index_sequence_for<Effects...>{});
  }
  template <typename F, std::size_t... I>
  static void
  apply_each_state_impl(const Params &p, const State &s, F &f, std::index_sequence<I...>)
  {
    (f(Tag<Effects>{}, std::get<I>(p), std::get<I>(s)), ...);
  }
  template <std::size_t... I>
  static void rotate_impl(State &s, const Mat3 &R, std::index_sequence<I...>)
  {
    (
        [&]
        {
          using E = std::tuple_element_t<I, std::tuple<Effects...>>;
          if constexpr (detail::has_rotate_state<E>::value)
            E::rotate_state(std::get<I>(s), R);
        }(),
        ...);
    (void)s;
    (void)R;
  }
  template <std::size_t... I>
  static void save_state_impl(const State &s, double *out, std::index_sequence<I...>)
  {
    (
        [&]
        {
          using E = std::tuple_element_t<I, std::tuple<Effects...>>;
          if constexpr (detail::has_state_io<E>::value)
          {
            E::save_state(std::get<I>(s), out);
            out += E::state_size;
          }
        }(),
        ...);
    (void)out;
  }
  template <std::size_t... I>
  static void load_state_impl(const Params &p,
                              const PairGeometry &g,
                              const double *in,
                              State &s,
                              std::index_sequence<I...>)
  {
    (
        [&]
        {
          using E = std::tuple_element_t<I, std::tuple<Effects...>>;
          if constexpr (detail::has_state_io<E>::value)
          {
            E::load_state(std::get<I>(p), g, in, std::get<I>(s));
            in += E::state_size;
          }
        }(),
        ...);
    (void)p;
    (void)g;
    (void)in;
  }
  template <std::size_t... I>
  static void save_acc_impl(const Accumulators &a, double *out, std::index_sequence<I...>)
  {
    (
        [&]
        {
          using E = std::tuple_element_t<I, std::tuple<Effects...>>;
          if constexpr (detail::has_accumulator_io<E>::value)
          {
            E::save_accumulator(std::get<I>(a), out);
            out += E::accumulator_size;
          }
        }(),
        ...);
    (void)out;
  }
  template <std::size_t... I>
  static void load_acc_impl(const double *in, Accumulators &a, std::index_sequence<I...>)
  {
    (
        [&]
        {
          using E = std::tuple_element_t<I, std::tuple<Effects...>>;
          if constexpr (detail::has_accumulator_io<E>::value)
          {
            E::load_accumulator(in, std::get<I>(a));
            in += E::accumulator_size;
          }
        }(),
        ...);
    (void)in;
  }
  template <bool Measure, bool Full, std::size_t... I>
  static void evaluate_impl(const Params &p,
                            const PairGeometry &g,
                            State &s,
                            Stresses *stress,
                            Accumulators *acc,
                            Vec3 &total,
                            Vec3 &couple,
                            std::index_sequence<I...>)
  {
    (evaluate_one<Measure, Full, Effects, I>(p, g, s, stress, acc, total, couple), ...);
  }
  // E::apply with the partner's parameters and the couple where E takes them.
  template <typename E, std::size_t I>
  static void
  apply_one(const Params &p, const PairGeometry &g, State &s, Vec3 &f, Vec3 &c)
  {
    if constexpr (detail::has_partner<E>::value)
    {
      const auto &pp = std::get<index<typename E::Partner>()>(p);
      if constexpr (detail::carries_torque<E>())
        E::apply(std::get<I>(p), pp, g, std::get<I>(s), f, c);
      else
        E::apply(std::get<I>(p), pp, g, std::get<I>(s), f);
    }
    else if constexpr (detail::carries_torque<E>())
      E::apply(std::get<I>(p), g, std::get<I>(s), f, c);
    else
      E::apply(std::get<I>(p), g, std::get<I>(s), f);
    (void)c;
  }
  // Mirror: simd::LaneEffect (micro/simd_kernels.h) repeats this per lane;
  // change both together (tests/unit/micro_dem_simd_kernels.cc checks both).
  template <bool Measure, bool Full, typename E, std::size_t I>
  static void evaluate_one(const Params &p,
                           const PairGeometry &g,
                           State &s,
                           Stresses *stress,
                           Accumulators *acc,
                           Vec3 &total,
                           Vec3 &couple)
  {
    if constexpr (size == 1 && !Measure)
    {
      apply_one<E, I>(p, g, s, total, couple);
    }
    else
    {
      Vec3 f = Vec3::Zero();
      apply_one<E, I>(p, g, s, f, couple);
      if constexpr (Measure)
      {
        (*stress)[I].noalias() += f * g.branch.transpose();
        if constexpr (Full && detail::has_accumulate<E>::value)
          E::accumulate(std::get<I>(p), g, std::get<I>(s), f, std::get<I>(*acc));
      }
      total += f;
    }
  }
};

namespace detail
{
template <typename E, typename = void>
struct has_body_apply : std::false_type
{
};
template <typename E>
struct has_body_apply<E,
                      std::void_t<decltype(E::apply(std::declval<typename E::Params>(),
                                                    std::declval<Vec3>(),
                                                    std::declval<Vec3>(),
                                                    1.0,
                                                    std::declval<Vec3 &>(),
                                                    std::declval<Vec3 &>()))>>
    : std::true_type
{
};
template <typename E, typename = void>
struct has_add_forces : std::false_type
{
};
template <typename E>
struct has_add_forces<
    E,
    std::void_t<decltype(E::add_forces(std::declval<typename E::Params &>(),
                                       std::declval<Vec3>(),
                                       1.0,
                                       std::declval<Vec3 &>(),
                                       std::declval<Vec3 &>()))>> : std::true_type
{
};
template <typename E, typename = void>
struct has_begin_step : std::false_type
{
};
template <typename E>
struct has_begin_step<
    E,
    std::void_t<decltype(E::begin_step(std::declval<typename E::Params &>(), 1.0))>>
    : std::true_type
{
};
} // namespace detail

/// Compile-time composition of body effects (may be empty).
template <typename... Effects>
struct BodyModel
{
  using Params = std::tuple<typename Effects::Params...>;
  /// Whether some effect adds positional forces (add_forces / begin_step).
  static constexpr bool positional = (false || ... ||
                                      (detail::has_add_forces<Effects>::value ||
                                       detail::has_begin_step<Effects>::value));

  static void validate(const Params &p)
  {
    std::apply([](const auto &...e) { (e.validate(), ...); }, p);
  }

  /// Once per step, before the body loop (effects with begin_step only).
  static void begin_step(Params &p, double dt)
  {
    begin_step_impl(p, dt, std::index_sequence_for<Effects...>{});
  }

  /// Positional forces on one sphere (effects with add_forces only).
  static void add_forces(Params &p, const Vec3 &x, double r, Vec3 &f, Vec3 &t)
  {
    add_forces_impl(p, x, r, f, t, std::index_sequence_for<Effects...>{});
  }

  /// Apply every body effect to one sphere, in order.
  static void
  apply(const Params &p, const Vec3 &v, const Vec3 &w, double m, Vec3 &f, Vec3 &t)
  {
    apply_impl(p, v, w, m, f, t, std::index_sequence_for<Effects...>{});
  }

 private:
  template <std::size_t... I>
  static void begin_step_impl(Params &p, double dt, std::index_sequence<I...>)
  {
    (
        [&]
        {
          if constexpr (detail::has_begin_step<Effects>::value)
            Effects::begin_step(std::get<I>(p), dt);
        }(),
        ...);
    (void)p;
    (void)dt;
  }
  template <std::size_t... I>
  static void add_forces_impl(
      Params &p, const Vec3 &x, double r, Vec3 &f, Vec3 &t, std::index_sequence<I...>)
  {
    (
        [&]
        {
          if constexpr (detail::has_add_forces<Effects>::value)
            Effects::add_forces(std::get<I>(p), x, r, f, t);
        }(),
        ...);
    (void)p;
    (void)x;
    (void)r;
    (void)f;
    (void)t;
  }
  template <std::size_t... I>
  static void apply_impl(const Params &p,
                         const Vec3 &v,
                         const Vec3 &w,
                         double m,
                         Vec3 &f,
                         Vec3 &t,
                         std::index_sequence<I...>)
  {
    (
        [&]
        {
          if constexpr (detail::has_body_apply<Effects>::value)
            Effects::apply(std::get<I>(p), v, w, m, f, t);
        }(),
        ...);
    (void)p;
    (void)v;
    (void)w;
    (void)m;
    (void)f;
    (void)t;
  }
};

} // namespace micro
