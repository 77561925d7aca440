// coincident() is inline in bfsim/spec/geometry.hpp (it runs for every edge at every tick); this
// file keeps one translation unit that includes the header on its own, so it stays self-contained.
#include "bfsim/spec/geometry.hpp"
