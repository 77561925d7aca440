#include "bfsim/spec/validate.hpp"

namespace bfsim {

// The YAML reader still checks as it reads; the checks move here (issue: validation separate
// from parsing).
void validate(const Scenario&) {}

}  // namespace bfsim
