#include "asiswalk/error.hpp"

namespace asiswalk {

std::string FormatError::compose(const std::string& path, std::int64_t offset, std::int64_t line,
                                 const std::string& problem) {
  std::string where = path;
  if (line >= 0) where += ", line " + std::to_string(line);
  if (offset >= 0) where += ", byte " + std::to_string(offset);
  return where + ": " + problem;
}

}  // namespace asiswalk
