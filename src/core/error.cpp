#include "bfsim/core/error.hpp"

#include <sstream>

namespace bfsim {

std::string format_input_error(const Location& where, const std::string& field,
                               const std::string& problem) {
  std::ostringstream out;
  out << where.file;
  if (where.line > 0) out << ':' << where.line << ':' << where.column;
  out << ": ";
  if (!field.empty()) out << field << ": ";
  out << problem;
  return out.str();
}

InputError::InputError(Location where, std::string field, std::string problem)
    : std::runtime_error(format_input_error(where, field, problem)),
      where_(std::move(where)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

}  // namespace bfsim
