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
} // namespace

TEST(Scenes, TraitsFollowFromTheEffects)
{
  SUCCEED(); // the static_asserts above are the test
}
