#pragma once
// Helpers shared by the C++ tests: paths to the source tree and to ../shared/data.
#include <filesystem>
#include <string>

namespace asiswalk::test {

inline std::filesystem::path source_dir() { return ASISWALK_SOURCE_DIR; }

// ../shared/data beside the clone; empty when it is absent (tests that need it skip).
inline std::filesystem::path shared_data_dir() {
  auto p = source_dir().parent_path() / "shared" / "data";
  return std::filesystem::is_directory(p) ? p : std::filesystem::path{};
}

}  // namespace asiswalk::test
