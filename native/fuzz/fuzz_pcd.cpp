// fuzz-links: asiswalk_io
// libFuzzer target for the pcd reader (see fuzz_scan_reader.hpp).
#include "fuzz_scan_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return asiswalk::fuzz::fuzz_scan_reader(data, size, "fuzz.pcd", asiswalk::io::ScanFormat::Pcd);
}
