// The scenes of rve and fe2, as data: one list, and what follows from it.
//
// Every scene coupling instantiates is on one of the lines below, which
// together are COUPLING_SCENES (the type list Scenes; rve runs no other,
// listed_scene):
//   - COUPLING_CONTACT_SCENES: the contact scenes, periodic cells of
//     frictional contacts with local damping (micro::DryScene) plus any
//     extra pair effects,
//       Scene<PairModel<LinearContact, E...>, BodyModel<LocalDamping>>;
//   - COUPLING_POINT_SCENES: the scenes of the DEM point, the contact scenes
//     and the wet one (micro::WetScene);
//   - COUPLING_WALL_SCENES: the wall-box scenes of rve (micro/walls.h).
// From the contact scenes:
//   - the extra effects E (OptionalEffects) and their input entries
//     (E::entries, micro/effects.h): declared in the DEM-cell subsection of
//     both programs (rve `Material`, fe2 `Micro`) with the same names,
//     defaults and ranges, read and checked (declare_effect_entries,
//     parse_effect_entries);
//   - the scene of a run: the one whose extra effects are exactly those
//     switched on (first entry != 0); none on: micro::DryScene
//     (with_contact_scene);
//   - the dry calibration (coupling/calibration/dry_calibration.cc).
// From the point scenes: the instantiations of the DEM point, PreparedCells,
// the DEM runs and tangents (coupling/point/dem_material_point.cc) and the
// adaptive point of the fe2 driver (coupling/fe2/dem_runs.cc).
// Adding an effect to the contact scenes: its header in micro/ (with
// `name` and `entries`) and its scene on one line below.
//
// What coupling asks of a scene follows from its effects, not from its name:
//   - carries_suction_stress<S>: some pair effect is a suction share of the
//     stress (micro/effects.h, stress_share): the scene has a suction stress
//     (DemPoint::wet) and its effective stress
//     (Cell::share_stress(StressShare::effective)) differs from the total;
//   - has_bridges<S>: the scene has pendular bridges (PendularBridge), for
//     what is the bridge's own: its tables, set_suction, the degree of
//     saturation, the decomposition s chi, B, M (coupling/point/wet_stress.h);
//   - has_walls<S>: the body carries the walls of a wall box (micro::Walls).
// (S: a scene or a micro::Cell of one; the traits read S::Pair and S::Body.)
// The wet (capillary) and wall-box scenes run without the extra effects,
// and a run that switches one on with bridges or walls is refused
// (require_no_extra_effects).
#pragma once

#include "coupling/app/errors.h"
#include "micro/capillary/wet_walls.h"
#include "micro/dry.h"
#include "micro/rolling.h"
#include "micro/walls.h"

#include <cstdio>
#include <deal.II/base/parameter_handler.h>
#include <string>
#include <tuple>
#include <type_traits>

// clang-format off
#define COUPLING_CONTACT_SCENES(X) \
  X(micro::DryScene)               \
  X(micro::RollingScene)
#define COUPLING_POINT_SCENES(X)   \
  COUPLING_CONTACT_SCENES(X)       \
  X(micro::WetScene)
#define COUPLING_WALL_SCENES(X)    \
  X(micro::DryWallScene)           \
  X(micro::WetWallScene)
#define COUPLING_SCENES(X)         \
  COUPLING_POINT_SCENES(X)         \
  COUPLING_WALL_SCENES(X)
// clang-format on

namespace coupling
{
template <typename... S>
struct SceneList
{
};

/// A scene passed as a value to a generic lambda (with_contact_scene).
template <typename S>
struct SceneTag
{
  using type = S;
};

namespace scenes_detail
{
template <typename T>
struct drop_void;
template <typename... S>
struct drop_void<SceneList<void, S...>>
{
  using type = SceneList<S...>;
};

/// The extra pair effects of a contact scene, as a tuple of types.
template <typename S>
struct extras
{
  static_assert(sizeof(S) == 0,
                "a contact scene is Scene<PairModel<LinearContact, E...>, DryBody>");
};
template <typename... E>
struct extras<micro::Scene<micro::PairModel<micro::LinearContact, E...>, micro::DryBody>>
{
  using type = std::tuple<E...>;
};
template <typename S>
using extras_t = typename extras<S>::type;

template <typename T, typename Tuple>
struct in_tuple;
template <typename T, typename... U>
struct in_tuple<T, std::tuple<U...>> : std::bool_constant<(std::is_same_v<T, U> || ...)>
{
};

template <typename Acc, typename... E>
struct unique
{
  using type = Acc;
};
template <typename... A, typename E, typename... R>
struct unique<std::tuple<A...>, E, R...>
{
  using type = typename unique<std::conditional_t<in_tuple<E, std::tuple<A...>>::value,
                                                  std::tuple<A...>,
                                                  std::tuple<A..., E>>,
                               R...>::type;
};
template <typename Tuple>
struct unique_of;
template <typename... E>
struct unique_of<std::tuple<E...>>
{
  using type = typename unique<std::tuple<>, E...>::type;
};

template <typename List>
struct all_extras;
template <typename... S>
struct all_extras<SceneList<S...>>
{
  using type =
      typename unique_of<decltype(std::tuple_cat(std::declval<extras_t<S>>()...))>::type;
};

template <typename... S>
std::tuple<S...> as_tuple(SceneList<S...>)
{
  return {};
}

template <typename Tuple>
struct params_of;
template <typename... E>
struct params_of<std::tuple<E...>>
{
  using type = std::tuple<typename E::Params...>;
};
} // namespace scenes_detail

#define COUPLING_SCENE_ARG(S) , S
/// The contact scenes (COUPLING_CONTACT_SCENES) as a type list.
using ContactScenes = typename scenes_detail::drop_void<
    SceneList<void COUPLING_CONTACT_SCENES(COUPLING_SCENE_ARG)>>::type;
/// Every scene coupling instantiates (COUPLING_SCENES) as a type list.
using Scenes = typename scenes_detail::drop_void<
    SceneList<void COUPLING_SCENES(COUPLING_SCENE_ARG)>>::type;
#undef COUPLING_SCENE_ARG

namespace scenes_detail
{
template <typename S, typename List>
struct listed;
template <typename S, typename... L>
struct listed<S, SceneList<L...>> : std::bool_constant<(std::is_same_v<S, L> || ...)>
{
};
} // namespace scenes_detail

/// Is S one of the scenes of COUPLING_SCENES (a program runs no other)?
template <typename S>
inline constexpr bool listed_scene = scenes_detail::listed<S, Scenes>::value;

/// Does scene S carry a suction (capillary) share of the stress: some pair
/// effect with stress_share = StressShare::suction (micro/effects.h)?
template <typename S>
inline constexpr bool carries_suction_stress = S::Pair::has_suction_share;

/// Does scene S have pendular liquid bridges?
template <typename S>
inline constexpr bool
    has_bridges = S::Pair::template contains<micro::capillary::PendularBridge>();

namespace scenes_detail
{
template <typename Body>
struct body_has_walls : std::false_type
{
};
template <typename... B>
struct body_has_walls<micro::BodyModel<B...>>
    : std::bool_constant<(std::is_same_v<B, micro::Walls> || ...)>
{
};
} // namespace scenes_detail

/// Is scene S a wall box: does its body carry micro::Walls (micro/walls.h)?
template <typename S>
inline constexpr bool has_walls = scenes_detail::body_has_walls<typename S::Body>::value;

// What the lists promise: the DEM point's scenes are periodic, the contact
// scenes dry, the wall scenes wall boxes.
#define COUPLING_CHECK_POINT_SCENE(S)                                                    \
  static_assert(!has_walls<S>, "a DEM point scene is periodic: " #S);
#define COUPLING_CHECK_CONTACT_SCENE(S)                                                  \
  static_assert(!carries_suction_stress<S>, "a contact scene is dry: " #S);
#define COUPLING_CHECK_WALL_SCENE(S)                                                     \
  static_assert(has_walls<S>, "a wall scene has walls: " #S);
COUPLING_POINT_SCENES(COUPLING_CHECK_POINT_SCENE)
COUPLING_CONTACT_SCENES(COUPLING_CHECK_CONTACT_SCENE)
COUPLING_WALL_SCENES(COUPLING_CHECK_WALL_SCENE)
#undef COUPLING_CHECK_POINT_SCENE
#undef COUPLING_CHECK_CONTACT_SCENE
#undef COUPLING_CHECK_WALL_SCENE

/// Every extra effect of the contact scenes, each once.
using OptionalEffects = typename scenes_detail::all_extras<ContactScenes>::type;

/// The parameters of the extra effects, read from the DEM-cell subsection.
struct ExtraEffects
{
  typename scenes_detail::params_of<OptionalEffects>::type params;

  /// Is effect E switched on (its first entry != 0)?
  template <typename E>
  bool on() const
  {
    const auto &p = std::get<typename E::Params>(params);
    return p.*(E::entries[0].member) != 0.0;
  }
  /// Names of the effects switched on, ", "-separated ("" if none).
  std::string names_on() const
  {
    std::string n;
    for_each(
        [&](auto tag)
        {
          using E = typename decltype(tag)::type;
          if (on<E>())
            n += (n.empty() ? "" : ", ") + std::string(E::name);
        });
    return n;
  }
  bool any_on() const { return !names_on().empty(); }

  template <typename F>
  static void for_each(F &&f)
  {
    std::apply([&](auto... e) { (f(SceneTag<decltype(e)>{}), ...); }, OptionalEffects{});
  }
};

/// Declare the extra effects' entries in the current subsection.
inline void declare_effect_entries(dealii::ParameterHandler &prm)
{
  ExtraEffects::for_each(
      [&](auto tag)
      {
        using E = typename decltype(tag)::type;
        for (const auto &e : E::entries)
        {
          char value[32], range[96];
          std::snprintf(value, sizeof value, "%.17g", typename E::Params{}.*(e.member));
          std::snprintf(
              range, sizeof range, "%s%g, %g]", e.lo_open ? "(" : "[", e.lo, e.hi);
          prm.declare_entry(e.name,
                            value,
                            dealii::Patterns::Double(e.lo, e.hi),
                            std::string(e.doc) + " [" + e.unit + "], range " + range +
                                ".");
        }
      });
}

/// Read and check the extra effects' entries of the current subsection
/// `section` (named in the errors); throws InputError naming the entry, the
/// value and the allowed range.
inline ExtraEffects parse_effect_entries(dealii::ParameterHandler &prm,
                                         const std::string &section)
{
  ExtraEffects x;
  ExtraEffects::for_each(
      [&](auto tag)
      {
        using E = typename decltype(tag)::type;
        auto &p = std::get<typename E::Params>(x.params);
        for (const auto &e : E::entries)
        {
          const double v = prm.get_double(e.name);
          if (!((e.lo_open ? v > e.lo : v >= e.lo) && v <= e.hi))
            throw InputError(section + "/" + e.name + " = " + std::to_string(v) +
                             " is out of range: " + (e.lo_open ? "(" : "[") +
                             std::to_string(e.lo) + ", " + std::to_string(e.hi) + "]");
          p.*(e.member) = v;
        }
        try
        {
          p.validate();
        }
        catch (const std::invalid_argument &err)
        {
          throw InputError(section + ": " + err.what());
        }
      });
  return x;
}

/// The pair parameters of contact scene S: the contact's, then the extra
/// effects' from x.
template <typename S>
typename S::Pair::Params pair_params(const micro::LinearContact::Params &contact,
                                     const ExtraEffects &x)
{
  return std::apply(
      [&](auto... e)
      {
        return typename S::Pair::Params{
            contact, std::get<typename decltype(e)::Params>(x.params)...};
      },
      scenes_detail::extras_t<S>{});
}

/// Call f(SceneTag<S>{}) with the contact scene whose extra effects are
/// exactly those switched on in x; throws InputError when the list holds no
/// such scene. `say`: print the choice once (a scene off the vectorised
/// pair kernel says so).
template <typename F>
void with_contact_scene(const ExtraEffects &x, const bool say, F &&f)
{
  bool found           = false;
  const auto try_scene = [&](auto scene)
  {
    using S      = decltype(scene);
    using Extras = scenes_detail::extras_t<S>;
    if (found)
      return;
    bool match = true;
    ExtraEffects::for_each(
        [&](auto tag)
        {
          using E = typename decltype(tag)::type;
          if (x.on<E>() != scenes_detail::in_tuple<E, Extras>::value)
            match = false;
        });
    if (!match)
      return;
    found = true;
    if (say && x.any_on())
      std::fprintf(stderr,
                   "scene: contacts with %s (%s)\n",
                   x.names_on().c_str(),
                   micro::Cell<S>::vectorised_pairs
                       ? "vectorised pair kernel"
                       : "scalar pair loop: this scene has no vectorised kernel");
    f(SceneTag<S>{});
  };
  std::apply([&](auto... s) { (try_scene(s), ...); },
             scenes_detail::as_tuple(ContactScenes{}));
  if (!found)
    throw InputError("no contact scene combines " + x.names_on() +
                     " (the list: COUPLING_CONTACT_SCENES, coupling/point/scenes.h)");
}

/// Refuse the extra effects in a run whose scene is not a contact scene
/// (`what`: "capillary bridges", "Cell/Boundary = walls", ...).
inline void require_no_extra_effects(const ExtraEffects &x, const std::string &what)
{
  if (x.any_on())
    throw InputError(x.names_on() + " is not available with " + what +
                     ": only the contact scenes of coupling/point/scenes.h carry it "
                     "(set its coefficient to 0)");
}

} // namespace coupling
