#pragma once
// The body of every scan-reader fuzz target: any bytes either read or raise one of
// asiswalk's errors; a crash, a sanitizer report or another exception is a bug.
#include <cstddef>
#include <cstdint>

#include "asiswalk/io/read_scan.hpp"

namespace asiswalk::fuzz {

inline int fuzz_scan_reader(const std::uint8_t* data, std::size_t size, const char* name,
                            io::ScanFormat format) {
  try {
    io::ReadScanOptions options;
    options.chunk_bytes = 64 << 10;  // small chunks: more chunk boundaries per input
    auto cloud = io::read_scan_memory(data, size, name, format, options);
    // Touch the result so the sanitizer sees every element.
    volatile float sink = 0;
    for (float v : cloud.positions) sink = sink + v;
    if (cloud.normals.size() && cloud.normals.size() != cloud.positions.size()) __builtin_trap();
    if (cloud.colors.size() && cloud.colors.size() != cloud.positions.size()) __builtin_trap();
    if (cloud.intensity.size() && cloud.intensity.size() * 3 != cloud.positions.size())
      __builtin_trap();
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace asiswalk::fuzz
