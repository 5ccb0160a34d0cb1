// Inverse kinematics: closed forms (Aydın & Kucuk), the general 6R (Raghavan–Roth), subproblems, batches.
#pragma once

#include "screwkit/ik/batch.hpp"
#include "screwkit/ik/closed_form.hpp"
#include "screwkit/ik/general_6r.hpp"
#include "screwkit/ik/subproblems.hpp"
