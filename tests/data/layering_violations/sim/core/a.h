#pragma once
// Reaches up: the core must not include a stage above it.
#include "sim/run/b.h"
