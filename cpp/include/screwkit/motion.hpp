// Space curves and interpolated rigid-body motions (Selig & Wu §III–VI).
#pragma once

#include "screwkit/motion/curve.hpp"
#include "screwkit/motion/frames.hpp"
#include "screwkit/motion/path_ik.hpp"
#include "screwkit/motion/projection.hpp"
