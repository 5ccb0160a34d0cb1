// Forced discrete variational integrators (Ober-Blöbaum, Junge & Marsden §1).
#pragma once

#include "screwkit/variational/integrator.hpp"
#include "screwkit/variational/lagrangian.hpp"
