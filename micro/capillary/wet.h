// The wet scene: elastic-frictional contacts, pendular liquid bridges at a
// controlled suction (pendular_bridge.h) and local damping.
#pragma once

#include "micro/capillary/bridge_kernel.h"
#include "micro/capillary/pendular_bridge.h"
#include "micro/cell.h"
#include "micro/contact.h"
#include "micro/damping.h"

namespace micro
{
using WetPair  = PairModel<LinearContact, PendularBridge>;
using WetBody  = BodyModel<LocalDamping>;
using WetScene = Scene<WetPair, WetBody>;
using WetCell  = Cell<WetScene>;

extern template class Cell<WetScene>;

} // namespace micro
