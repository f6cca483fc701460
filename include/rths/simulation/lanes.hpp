// Moved to rths/numerics/lanes.hpp (the lane math sits below the plant, control and simulation
// rooms); this header keeps plug-ins that include the old path building.
#pragma once

#include "rths/numerics/lanes.hpp"
