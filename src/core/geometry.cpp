// coincident() is inline in bfsim/core/geometry.hpp (it runs for every edge at every tick); this
// file keeps one translation unit that includes the header on its own, so it stays self-contained.
#include "bfsim/core/geometry.hpp"
