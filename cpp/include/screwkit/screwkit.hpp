// screwkit: everything public.
#pragma once

#include "screwkit/kinematics.hpp"
#include "screwkit/lie.hpp"
#include "screwkit/motion.hpp"
