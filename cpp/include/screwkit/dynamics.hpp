// Rigid-body dynamics in screw form (Selig & Wu §V, eq. 29).
#pragma once

#include "screwkit/dynamics/dynamics.hpp"
