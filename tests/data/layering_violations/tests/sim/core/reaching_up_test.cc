// A test of a low stage that reaches up: the layering check must name it.
#include "sim/run/b.h"
