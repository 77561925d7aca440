// Shared by the sweep sources: CSV fields and lines.
#pragma once

#include <string>
#include <vector>

namespace bfsim {

std::string csv_field(const std::string& s);              // quoted when it holds , or "
std::string csv_line(const std::vector<std::string>& f);  // fields joined, with a newline

}  // namespace bfsim
