// Errors a user can act on: bad scenario files, bad command-line values.
#pragma once

#include <stdexcept>
#include <string>

namespace bfsim {

// Where a bad value came from. line/column are 1-based; 0 means "not known".
struct Location {
  std::string file;  // a path, or "--set 'k=v'" for a command-line override
  int line = 0;
  int column = 0;
};

// Bad input. Printed as one line "FILE:LINE:COL: FIELD: what is wrong"; the CLI exits 2.
class InputError : public std::runtime_error {
 public:
  InputError(Location where, std::string field, std::string problem);

  const Location& where() const { return where_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  Location where_;
  std::string field_;
  std::string problem_;
};

// Formats as InputError does, for places that report without throwing.
std::string format_input_error(const Location& where, const std::string& field,
                               const std::string& problem);

}  // namespace bfsim
