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
// From the listed scenes:
//   - the extra effects E (OptionalEffects: the pair effects other than the
//     contact and the bridges) and their input entries (E::entries,
//     micro/effects.h): declared in the DEM-cell subsection of both programs
//     (rve `Material`, fe2 `Micro`) with the same names, defaults and
//     ranges, read and checked (declare_effect_entries, parse_effect_entries);
//   - the scene of a run, a lookup by traits: the listed scene whose extra
//     effects are exactly those switched on (first entry != 0), with bridges
//     and walls as the run asks (SceneRequest, with_scene; rve over Scenes,
//     fe2 over PointScenes: with_contact_scene and its wet partner
//     scene_like_t). A combination the list lacks is refused before any work
//     (require_scene: the error names the entries on and lists the
//     combinations that exist). The cell's parameters come effect by effect
//     from the run's inputs (EffectInputs, pair_params, body_params).
// From the contact scenes: the dry calibration
// (coupling/calibration/dry_calibration.cc).
// From the point scenes: the instantiations of the DEM point, PreparedCells,
// the DEM runs and tangents (coupling/point/dem_material_point.cc) and the
// adaptive point of the fe2 driver (coupling/fe2/dem_runs.cc).
// Adding an effect to the contact scenes: its header in micro/ (with
// `name` and `entries`) and its scene on one line below. Combining it with
// bridges: that scene on one line of COUPLING_POINT_SCENES (walls:
// COUPLING_WALL_SCENES); no other coupling edit (docs/architecture.md).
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
// Today the wet (capillary) and wall-box scenes carry no extra effect: a run
// that switches one on with bridges or walls is refused (require_scene).
#pragma once

#include "coupling/app/errors.h"
#include "micro/capillary/wet_walls.h"
#include "micro/dry.h"
#include "micro/rolling.h"
#include "micro/walls.h"

#include <cstdio>
#include <deal.II/base/parameter_handler.h>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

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

/// The effects of a pair or body model, as a tuple of types.
template <typename Model>
struct effects_of;
template <typename... E>
struct effects_of<micro::PairModel<E...>>
{
  using type = std::tuple<E...>;
};
template <typename... E>
struct effects_of<micro::BodyModel<E...>>
{
  using type = std::tuple<E...>;
};

/// The effects a run switches by a program switch of its own, not by an
/// extra effect's entries: the contact (always), the bridges (Capillary
/// bridges/Enabled).
template <typename E>
inline constexpr bool base_effect = std::is_same_v<E, micro::LinearContact> ||
                                    std::is_same_v<E, micro::capillary::PendularBridge>;

template <typename Tuple>
struct drop_base;
template <typename... E>
struct drop_base<std::tuple<E...>>
{
  using type = decltype(std::tuple_cat(
      std::declval<
          std::conditional_t<base_effect<E>, std::tuple<>, std::tuple<E>>>()...));
};

/// The extra pair effects of a scene (or cell): its pair effects other than
/// the contact and the bridges, as a tuple of types.
template <typename S>
using extras_t = typename drop_base<typename effects_of<typename S::Pair>::type>::type;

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
/// The scenes of the DEM point (COUPLING_POINT_SCENES) as a type list.
using PointScenes = typename scenes_detail::drop_void<
    SceneList<void COUPLING_POINT_SCENES(COUPLING_SCENE_ARG)>>::type;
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

/// Every extra effect of the listed scenes, each once (in the order of the
/// list).
using OptionalEffects = typename scenes_detail::all_extras<Scenes>::type;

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

/// What a run asks of its scene: the extra effects switched on, bridges
/// (Capillary bridges/Enabled) and walls (Cell/Boundary = walls). The scene of
/// the run is the listed one whose traits are exactly these (with_scene).
struct SceneRequest
{
  const ExtraEffects *effects = nullptr; ///< nullptr: none switched on
  bool bridges                = false;
  bool walls                  = false;

  template <typename E>
  bool on() const
  {
    return effects != nullptr && effects->template on<E>();
  }
};

namespace scenes_detail
{
/// Is S the scene of request r: the same bridges, walls and extra effects?
template <typename S>
bool matches(const SceneRequest &r)
{
  bool match = has_bridges<S> == r.bridges && has_walls<S> == r.walls;
  ExtraEffects::for_each(
      [&](auto tag)
      {
        using E = typename decltype(tag)::type;
        if (r.on<E>() != in_tuple<E, extras_t<S>>::value)
          match = false;
      });
  return match;
}

/// "contacts + Rolling resistance + capillary bridges + walls": what a scene
/// combines, or what a request asks (on<E>(), bridges, walls).
template <typename On>
std::string combination(const On &on, const bool bridges, const bool walls)
{
  std::string n = "contacts";
  ExtraEffects::for_each(
      [&](auto tag)
      {
        using E = typename decltype(tag)::type;
        if (on(tag))
          n += std::string(" + ") + E::name;
      });
  return n + (bridges ? " + capillary bridges" : "") + (walls ? " + walls" : "");
}
template <typename S>
std::string combination_of()
{
  return combination(
      [](auto tag) { return in_tuple<typename decltype(tag)::type, extras_t<S>>::value; },
      has_bridges<S>,
      has_walls<S>);
}
inline std::string combination_of(const SceneRequest &r)
{
  return combination(
      [&](auto tag) { return r.on<typename decltype(tag)::type>(); }, r.bridges, r.walls);
}

/// The first scene of List like S (its extra effects) with the bridges and
/// walls given; void if the list has none.
template <typename S, bool bridges, bool walls, typename List>
struct like;
template <typename S, bool bridges, bool walls>
struct like<S, bridges, walls, SceneList<>>
{
  using type = void;
};
template <typename S, bool bridges, bool walls, typename L, typename... R>
struct like<S, bridges, walls, SceneList<L, R...>>
{
  template <typename E>
  static constexpr bool same =
      in_tuple<E, extras_t<S>>::value == in_tuple<E, extras_t<L>>::value;
  template <typename Tuple>
  struct all_same;
  template <typename... E>
  struct all_same<std::tuple<E...>> : std::bool_constant<(same<E> && ...)>
  {
  };
  static constexpr bool hit = has_bridges<L> == bridges && has_walls<L> == walls &&
                              all_same<OptionalEffects>::value;
  using type =
      std::conditional_t<hit, L, typename like<S, bridges, walls, SceneList<R...>>::type>;
};
} // namespace scenes_detail

/// The scene of List with the extra effects of scene S, and bridges and
/// walls as given; void if the list holds none (e.g. the wet partner of a
/// contact scene: scene_like_t<PointScenes, S, true, false>).
template <typename List, typename S, bool bridges, bool walls>
using scene_like_t = typename scenes_detail::like<S, bridges, walls, List>::type;

/// The combinations the scenes of List have, "; "-separated.
template <typename List>
std::string scene_combinations()
{
  std::string n;
  std::apply(
      [&](auto... s) {
        ((n += (n.empty() ? "" : "; ") + scenes_detail::combination_of<decltype(s)>()),
         ...);
      },
      scenes_detail::as_tuple(List{}));
  return n;
}

/// The entries by which a program switches the parts of its scene on (for
/// the errors of require_scene).
struct SceneEntries
{
  std::string effects_section; ///< subsection of the extra effects' entries
  std::string bridges;         ///< e.g. "Capillary bridges/Enabled = true"
  std::string walls;           ///< e.g. "Cell/Boundary = walls"
  std::string list;            ///< the list looked up, e.g. "COUPLING_SCENES"
};

/// Throws InputError unless List holds the scene of request r: the error
/// names the entries switched on and lists the combinations that exist.
template <typename List>
void require_scene(const SceneRequest &r, const SceneEntries &entries)
{
  bool found = false;
  std::apply([&](auto... s)
             { ((found = found || scenes_detail::matches<decltype(s)>(r)), ...); },
             scenes_detail::as_tuple(List{}));
  if (found)
    return;
  std::string with, on;
  if (r.bridges)
  {
    with = "capillary bridges";
    on   = entries.bridges;
  }
  if (r.walls)
  {
    with += (with.empty() ? "" : " and ") + std::string("walls");
    on += (on.empty() ? "" : "; ") + entries.walls;
  }
  ExtraEffects::for_each(
      [&](auto tag)
      {
        using E = typename decltype(tag)::type;
        if (r.on<E>())
        {
          const auto &p = std::get<typename E::Params>(r.effects->params);
          char v[32];
          std::snprintf(v, sizeof v, "%g", p.*(E::entries[0].member));
          on += (on.empty() ? "" : "; ") + entries.effects_section + "/" +
                E::entries[0].name + " = " + v;
        }
      });
  const std::string extras = r.effects != nullptr ? r.effects->names_on() : "";
  const std::string what   = extras.empty() ? "contacts" : extras;
  throw InputError(what + " is not available" + (with.empty() ? "" : " with " + with) +
                   " (on: " + on + "): no scene of " + entries.list +
                   " (coupling/point/scenes.h) combines " +
                   scenes_detail::combination_of(r) +
                   "; the listed combinations: " + scene_combinations<List>());
}

/// Call f(SceneTag<S>{}) with the scene of List whose traits are exactly
/// those of request r (the extra effects switched on, bridges, walls);
/// throws InputError when the list holds no such scene (require_scene
/// first gives the error that names the entries). `say`: print the choice
/// once when extra effects are on (a scene off the vectorised pair kernel
/// says so).
template <typename List, typename F>
void with_scene(const SceneRequest &r, const bool say, F &&f)
{
  bool found           = false;
  const auto try_scene = [&](auto scene)
  {
    using S = decltype(scene);
    if (found || !scenes_detail::matches<S>(r))
      return;
    found = true;
    if (say && r.effects != nullptr && r.effects->any_on())
      std::fprintf(stderr,
                   "scene: contacts with %s (%s)\n",
                   r.effects->names_on().c_str(),
                   micro::Cell<S>::vectorised_pairs
                       ? "vectorised pair kernel"
                       : "scalar pair loop: this scene has no vectorised kernel");
    f(SceneTag<S>{});
  };
  std::apply([&](auto... s) { (try_scene(s), ...); }, scenes_detail::as_tuple(List{}));
  if (!found)
    throw InputError("no listed scene combines " + scenes_detail::combination_of(r) +
                     " (coupling/point/scenes.h); the listed combinations: " +
                     scene_combinations<List>());
}

/// with_scene over the contact scenes: the one whose extra effects are
/// exactly those switched on in x.
template <typename F>
void with_contact_scene(const ExtraEffects &x, const bool say, F &&f)
{
  with_scene<ContactScenes>(SceneRequest{&x, false, false}, say, std::forward<F>(f));
}

/// The parameters a run gives the effects of its scene; each scene takes
/// those of its own effects (pair_params, body_params).
struct EffectInputs
{
  const micro::LinearContact::Params *contact            = nullptr;
  const ExtraEffects *effects                            = nullptr;
  const micro::capillary::PendularBridge::Params *bridge = nullptr;
  const micro::LocalDamping::Params *damping             = nullptr;
  const micro::Walls::Params *walls                      = nullptr;
};

namespace scenes_detail
{
template <typename P>
const P &given(const P *p, const char *what)
{
  if (p == nullptr)
    throw std::logic_error(std::string("scene parameters: no ") + what +
                           " given for a scene that has it");
  return *p;
}
/// The parameters of effect E from the inputs.
template <typename E>
const typename E::Params &effect_params(const EffectInputs &in)
{
  if constexpr (std::is_same_v<E, micro::LinearContact>)
    return given(in.contact, "contact");
  else if constexpr (std::is_same_v<E, micro::capillary::PendularBridge>)
    return given(in.bridge, "bridge");
  else if constexpr (std::is_same_v<E, micro::LocalDamping>)
    return given(in.damping, "damping");
  else if constexpr (std::is_same_v<E, micro::Walls>)
    return given(in.walls, "walls");
  else
    return std::get<typename E::Params>(given(in.effects, "extra effects").params);
}
} // namespace scenes_detail

namespace scenes_detail
{
/// The parameters of a pair or body model from the inputs, effect by effect.
template <typename Model>
typename Model::Params model_params(const EffectInputs &in)
{
  return std::apply([&](auto... e)
                    { return typename Model::Params{effect_params<decltype(e)>(in)...}; },
                    typename effects_of<Model>::type{});
}
} // namespace scenes_detail

/// The pair parameters of scene S from the inputs, effect by effect.
template <typename S>
typename S::Pair::Params pair_params(const EffectInputs &in)
{
  return scenes_detail::model_params<typename S::Pair>(in);
}
/// The body parameters of scene S from the inputs, effect by effect.
template <typename S>
typename S::Body::Params body_params(const EffectInputs &in)
{
  return scenes_detail::model_params<typename S::Body>(in);
}

/// The pair parameters of contact scene S: the contact's, then the extra
/// effects' from x.
template <typename S>
typename S::Pair::Params pair_params(const micro::LinearContact::Params &contact,
                                     const ExtraEffects &x)
{
  EffectInputs in;
  in.contact = &contact;
  in.effects = &x;
  return pair_params<S>(in);
}

/// The pair parameters of scene W from those of a cell of another scene (a
/// dry template) and the bridge: each effect's as the cell has them (the
/// bridge's from `bridge`).
template <typename W, typename PairParams>
typename W::Pair::Params
pair_params_from(const PairParams &from,
                 const micro::capillary::PendularBridge::Params &bridge)
{
  return std::apply(
      [&](auto... e)
      {
        const auto get = [&](auto tag) -> decltype(auto)
        {
          using E = typename decltype(tag)::type;
          if constexpr (std::is_same_v<E, micro::capillary::PendularBridge>)
            return (bridge);
          else
            return std::get<typename E::Params>(from);
        };
        return typename W::Pair::Params{get(SceneTag<decltype(e)>{})...};
      },
      typename scenes_detail::effects_of<typename W::Pair>::type{});
}

} // namespace coupling
