#include "common/error.h"

namespace phrisim {

std::string SourceLoc::str() const {
  if (line > 0) return file + ":" + std::to_string(line) + ":" + std::to_string(col);
  return file;
}

InputError::InputError(const SourceLoc& loc, const std::string& what)
    : std::runtime_error(loc.str() + ": error: " + what) {}

}  // namespace phrisim
