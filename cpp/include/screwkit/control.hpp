// Joint-torque controllers: path following (Selig & Wu eq. 35), computed torque; closed-loop simulation.
#pragma once

#include "screwkit/control/controllers.hpp"
#include "screwkit/control/trajectory.hpp"
