// LZF decompression (the format of Marc Lehmann's liblzf, which PCL uses for
// PCD binary_compressed). A control byte < 32 starts a literal run of
// ctrl+1 bytes; otherwise it is a back reference: length (ctrl >> 5) + 2
// (7 means "add the next byte"), distance ((ctrl & 31) << 8 | next byte) + 1.
#include "asiswalk/io/scan_detail.hpp"

namespace asiswalk::io::detail {

bool lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                    std::size_t out_size) {
  const std::uint8_t* ip = in;
  const std::uint8_t* const in_end = in + in_size;
  std::size_t op = 0;
  while (ip < in_end) {
    std::size_t ctrl = *ip++;
    if (ctrl < 32) {
      std::size_t len = ctrl + 1;
      if (len > out_size - op || len > static_cast<std::size_t>(in_end - ip)) return false;
      std::memcpy(out + op, ip, len);
      op += len;
      ip += len;
    } else {
      std::size_t len = ctrl >> 5;
      std::size_t back = (ctrl & 0x1f) << 8;
      if (ip >= in_end) return false;
      if (len == 7) {
        len += *ip++;
        if (ip >= in_end) return false;
      }
      back += *ip++;
      len += 2;
      if (back + 1 > op || len > out_size - op) return false;
      std::size_t ref = op - back - 1;
      if (back + 1 >= len) {
        std::memcpy(out + op, out + ref, len);
        op += len;
      } else {
        for (std::size_t k = 0; k < len; ++k) out[op++] = out[ref++];  // overlapping run
      }
    }
  }
  return op == out_size;
}

}  // namespace asiswalk::io::detail
