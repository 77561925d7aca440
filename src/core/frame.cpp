#include "bfsim/core/frame.hpp"

namespace bfsim {

const char* to_string(Frame fr) { return fr == Frame::body ? "body" : "world"; }

}  // namespace bfsim
