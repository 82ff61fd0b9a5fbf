// What coupling asks of a scene follows from its effects, not its name
// (coupling/point/scenes.h, micro/effects.h stress_share): the traits of the
// listed scenes, exact (compile-time facts, checked at compile time and
// reported by one test).
#include "coupling/point/scenes.h"

#include <gtest/gtest.h>

namespace
{
using namespace coupling;

// the stress share: the bridges are the suction share, the rest effective
static_assert(carries_suction_stress<micro::WetScene>);
static_assert(carries_suction_stress<micro::WetWallScene>);
static_assert(!carries_suction_stress<micro::DryScene>);
static_assert(!carries_suction_stress<micro::RollingScene>);
static_assert(!carries_suction_stress<micro::DryWallScene>);
static_assert(micro::WetPair::share_count(micro::StressShare::effective) == 1);
static_assert(micro::WetPair::first_of_share(micro::StressShare::suction) ==
              micro::WetPair::index<micro::PendularBridge>());
static_assert(micro::RollingScene::Pair::share_count(micro::StressShare::effective) == 2);
// bridges and walls, from the effects of the pair and of the body
static_assert(has_bridges<micro::WetScene> && has_bridges<micro::WetWallScene>);
static_assert(!has_bridges<micro::DryScene> && !has_bridges<micro::DryWallScene>);
static_assert(has_walls<micro::DryWallScene> && has_walls<micro::WetWallScene>);
static_assert(!has_walls<micro::DryScene> && !has_walls<micro::WetScene>);
// the traits read a cell as its scene
static_assert(has_walls<micro::WetWallCell> && has_bridges<micro::WetCell>);
// the one list
static_assert(listed_scene<micro::DryScene> && listed_scene<micro::RollingScene> &&
              listed_scene<micro::WetScene> && listed_scene<micro::DryWallScene> &&
              listed_scene<micro::WetWallScene>);
static_assert(!listed_scene<micro::Scene<micro::PairModel<micro::PendularBridge>,
                                         micro::BodyModel<micro::LocalDamping>>>);
// the lookups by traits: the wet partner of a contact scene, the wall box
static_assert(std::is_same_v<scene_like_t<PointScenes, micro::DryScene, true, false>,
                             micro::WetScene>);
static_assert(
    std::is_void_v<scene_like_t<PointScenes, micro::RollingScene, true, false>>);
static_assert(std::is_same_v<scene_like_t<Scenes, micro::DryScene, false, true>,
                             micro::DryWallScene>);
static_assert(std::is_same_v<scene_like_t<Scenes, micro::DryScene, true, true>,
                             micro::WetWallScene>);
// the extra effects: the pair effects other than the contact and the bridges
static_assert(std::is_same_v<OptionalEffects, std::tuple<micro::RollingResistance>>);
static_assert(std::tuple_size_v<scenes_detail::extras_t<micro::WetWallScene>> == 0);

/// The scene with_scene<Scenes> picks for a request, by name ("" if refused).
std::string picked(const SceneRequest &r)
{
  std::string n;
  try
  {
    with_scene<Scenes>(r,
                       false,
                       [&](auto tag)
                       {
                         using S = typename decltype(tag)::type;
                         n       = std::is_same_v<S, micro::DryScene>       ? "dry"
                                   : std::is_same_v<S, micro::RollingScene> ? "rolling"
                                   : std::is_same_v<S, micro::WetScene>     ? "wet"
                                   : std::is_same_v<S, micro::DryWallScene> ? "dry walls"
                                   : std::is_same_v<S, micro::WetWallScene> ? "wet walls"
                                                                            : "other";
                       });
  }
  catch (const InputError &)
  {
  }
  return n;
}
} // namespace

TEST(Scenes, TraitsFollowFromTheEffects)
{
  SUCCEED(); // the static_asserts above are the test
}

// Every request maps to the listed scene of its traits: the 8 combinations of
// rolling on/off, bridges, walls; the 3 with rolling and bridges or walls are
// not in the list, refused.
TEST(Scenes, TheRunsSceneIsALookupByTraits)
{
  ExtraEffects none, rolling;
  std::get<micro::RollingResistance::Params>(rolling.params).coefficient = 0.1;
  EXPECT_EQ(picked({&none, false, false}), "dry");
  EXPECT_EQ(picked({nullptr, false, false}), "dry");
  EXPECT_EQ(picked({&rolling, false, false}), "rolling");
  EXPECT_EQ(picked({&none, true, false}), "wet");
  EXPECT_EQ(picked({&none, false, true}), "dry walls");
  EXPECT_EQ(picked({&none, true, true}), "wet walls");
  EXPECT_EQ(picked({&rolling, true, false}), "");
  EXPECT_EQ(picked({&rolling, false, true}), "");
  EXPECT_EQ(picked({&rolling, true, true}), "");
}

// The refusal names the entries switched on and lists what exists.
TEST(Scenes, AMissingCombinationIsRefusedWithTheList)
{
  ExtraEffects rolling;
  std::get<micro::RollingResistance::Params>(rolling.params).coefficient = 0.1;
  const SceneEntries entries{
      "Material", "Capillary bridges/Enabled = true", "Cell/Boundary = walls", "LIST"};
  EXPECT_NO_THROW(require_scene<Scenes>({&rolling, false, false}, entries));
  EXPECT_NO_THROW(require_scene<Scenes>({nullptr, true, true}, entries));
  try
  {
    require_scene<Scenes>({&rolling, true, false}, entries);
    FAIL() << "rolling + bridges accepted";
  }
  catch (const InputError &e)
  {
    EXPECT_EQ(std::string(e.what()),
              "Rolling resistance is not available with capillary bridges (on: "
              "Capillary bridges/Enabled = true; Material/Rolling resistance "
              "coefficient = 0.1): no scene of LIST (coupling/point/scenes.h) combines "
              "contacts + Rolling resistance + capillary bridges; the listed "
              "combinations: contacts; contacts + Rolling resistance; contacts + "
              "capillary bridges; contacts + walls; contacts + capillary bridges + "
              "walls");
  }
  // fe2 looks up the point scenes: no wall box among them
  EXPECT_THROW(require_scene<PointScenes>({nullptr, false, true}, entries), InputError);
}

// Each effect takes its own parameters from the run's inputs.
TEST(Scenes, ParametersComeEffectByEffect)
{
  micro::LinearContact::Params contact;
  contact.friction = 0.3;
  micro::capillary::PendularBridge::Params bridge;
  bridge.suction = 5e3;
  micro::LocalDamping::Params damping;
  damping.coefficient = 0.1;
  micro::Walls::Params walls;
  walls.modulus = 7e7;
  EffectInputs in;
  in.contact     = &contact;
  in.bridge      = &bridge;
  in.damping     = &damping;
  in.walls       = &walls;
  const auto wet = pair_params<micro::WetWallScene>(in);
  EXPECT_EQ(std::get<0>(wet).friction, 0.3);
  EXPECT_EQ(std::get<1>(wet).suction, 5e3);
  const auto body = body_params<micro::WetWallScene>(in);
  EXPECT_EQ(std::get<micro::Walls::Params>(body).modulus, 7e7);
  EXPECT_EQ(std::get<micro::LocalDamping::Params>(body).coefficient, 0.1);
  // a scene with an effect the inputs lack is a logic error, not a silent default
  EXPECT_THROW(pair_params<micro::RollingScene>(in), std::logic_error);
  // the wet partner from a dry cell's parameters and the bridge
  const auto from =
      pair_params_from<micro::WetScene>(pair_params<micro::DryScene>(in), bridge);
  EXPECT_EQ(std::get<0>(from).friction, 0.3);
  EXPECT_EQ(std::get<1>(from).suction, 5e3);
}
