// Discrete mechanics and optimal control (Ober-Blöbaum, Junge & Marsden §2).
#pragma once

#include "screwkit/dmoc/transcription.hpp"
