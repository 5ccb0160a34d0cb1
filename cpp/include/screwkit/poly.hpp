// Polynomial tools: trigonometric roots, resultants and dialytic elimination, homotopy continuation.
#pragma once

#include "screwkit/poly/elimination.hpp"
#include "screwkit/poly/homotopy.hpp"
#include "screwkit/poly/roots.hpp"
