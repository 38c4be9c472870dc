// fuzz-links: asiswalk_io
// libFuzzer target for the ply reader: any bytes either read or raise one of
// asiswalk's errors; a crash, a sanitizer report or another exception is a bug.
#include <cstddef>
#include <cstdint>

#include "asiswalk/io/read_scan.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    asiswalk::io::ReadScanOptions options;
    options.chunk_bytes = 64 << 10;  // small chunks: more chunk boundaries per input
    auto cloud = asiswalk::io::read_scan_memory(data, size, "fuzz.ply",
                                                asiswalk::io::ScanFormat::Ply, options);
    // Touch the result so the sanitizer sees every element.
    volatile float sink = 0;
    for (float v : cloud.positions) sink = sink + v;
    if (cloud.normals.size() && cloud.normals.size() != cloud.positions.size()) __builtin_trap();
    if (cloud.colors.size() && cloud.colors.size() != cloud.positions.size()) __builtin_trap();
    if (cloud.intensity.size() && cloud.intensity.size() * 3 != cloud.positions.size())
      __builtin_trap();
  } catch (const asiswalk::Error&) {
  }
  return 0;
}
