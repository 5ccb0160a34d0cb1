// screwkit: everything public.
#pragma once

#include "screwkit/control.hpp"
#include "screwkit/dmoc.hpp"
#include "screwkit/dynamics.hpp"
#include "screwkit/ik.hpp"
#include "screwkit/kinematics.hpp"
#include "screwkit/lie.hpp"
#include "screwkit/motion.hpp"
#include "screwkit/poly.hpp"
#include "screwkit/variational.hpp"
