#pragma once
// Small in-memory scan files with known content, for the reader tests.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace asiswalk::test {

struct Bytes {
  std::string s;
  template <class T>
  Bytes& put(T v, bool big_endian = false) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_endian)
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    s.append(b, sizeof(T));
    return *this;
  }
  Bytes& text(const std::string& t) {
    s += t;
    return *this;
  }
  Bytes& zeros(std::size_t n) {
    s.append(n, '\0');
    return *this;
  }
};

// LZF "compression" using only literal runs (valid LZF that any decoder reads).
inline std::string lzf_literals(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    std::size_t n = std::min<std::size_t>(32, raw.size() - i);
    out.push_back(static_cast<char>(n - 1));
    out.append(raw, i, n);
  }
  return out;
}

// A LAS file: version 1.minor, point format fmt, points (x,y,z in file units),
// optional GeoTIFF linear-units key (0 = none).
struct LasPoint {
  double x, y, z;
  std::uint16_t intensity;
  std::uint8_t classification;
  std::uint16_t r, g, b;
};

inline std::string make_las(int minor, int fmt, const std::vector<LasPoint>& pts,
                            unsigned linear_units_epsg = 0, const std::string& wkt = "") {
  static const std::size_t kRecord[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  static const std::size_t kRgb[11] = {0, 0, 20, 28, 0, 28, 0, 30, 30, 0, 30};
  const std::size_t header = minor >= 4 ? 375 : minor == 3 ? 235 : 227;
  const std::size_t record = kRecord[fmt];
  Bytes vlrs;
  std::uint32_t nvlr = 0;
  if (linear_units_epsg) {
    Bytes body;
    body.put<std::uint16_t>(1).put<std::uint16_t>(1).put<std::uint16_t>(0).put<std::uint16_t>(1);
    body.put<std::uint16_t>(3076).put<std::uint16_t>(0).put<std::uint16_t>(1)
        .put<std::uint16_t>(static_cast<std::uint16_t>(linear_units_epsg));
    vlrs.put<std::uint16_t>(0).text(std::string("LASF_Projection\0", 16)).put<std::uint16_t>(34735)
        .put<std::uint16_t>(static_cast<std::uint16_t>(body.s.size())).zeros(32).text(body.s);
    ++nvlr;
  }
  if (!wkt.empty()) {
    vlrs.put<std::uint16_t>(0).text(std::string("LASF_Projection\0", 16)).put<std::uint16_t>(2112)
        .put<std::uint16_t>(static_cast<std::uint16_t>(wkt.size() + 1)).zeros(32).text(wkt).zeros(1);
    ++nvlr;
  }
  const double scale = 0.01, offset[3] = {1000.0, 2000.0, 0.0};
  double mn[3] = {1e300, 1e300, 1e300}, mx[3] = {-1e300, -1e300, -1e300};
  for (const auto& p : pts) {
    const double v[3] = {p.x, p.y, p.z};
    for (int k = 0; k < 3; ++k) mn[k] = std::min(mn[k], v[k]), mx[k] = std::max(mx[k], v[k]);
  }
  Bytes h;
  h.text("LASF").put<std::uint16_t>(0).put<std::uint16_t>(0).zeros(16);
  h.put<std::uint8_t>(1).put<std::uint8_t>(static_cast<std::uint8_t>(minor));
  h.zeros(32).zeros(32);                                  // system id, software
  h.put<std::uint16_t>(1).put<std::uint16_t>(2024);       // day, year
  h.put<std::uint16_t>(static_cast<std::uint16_t>(header));
  h.put<std::uint32_t>(static_cast<std::uint32_t>(header + vlrs.s.size()));
  h.put<std::uint32_t>(nvlr);
  h.put<std::uint8_t>(static_cast<std::uint8_t>(fmt)).put<std::uint16_t>(static_cast<std::uint16_t>(record));
  h.put<std::uint32_t>(minor >= 4 && fmt >= 6 ? 0u : static_cast<std::uint32_t>(pts.size()));
  for (int k = 0; k < 5; ++k) h.put<std::uint32_t>(0);
  for (int k = 0; k < 3; ++k) h.put<double>(scale);
  for (int k = 0; k < 3; ++k) h.put<double>(offset[k]);
  for (int k = 0; k < 3; ++k) h.put<double>(pts.empty() ? 0 : mx[k]).put<double>(pts.empty() ? 0 : mn[k]);
  if (minor >= 3) h.put<std::uint64_t>(0);
  if (minor >= 4) {
    h.put<std::uint64_t>(0).put<std::uint32_t>(0).put<std::uint64_t>(pts.size());
    for (int k = 0; k < 15; ++k) h.put<std::uint64_t>(0);
  }
  h.text(vlrs.s);
  for (const auto& p : pts) {
    Bytes r;
    r.put<std::int32_t>(static_cast<std::int32_t>(std::lround((p.x - offset[0]) / scale)));
    r.put<std::int32_t>(static_cast<std::int32_t>(std::lround((p.y - offset[1]) / scale)));
    r.put<std::int32_t>(static_cast<std::int32_t>(std::lround((p.z - offset[2]) / scale)));
    r.put<std::uint16_t>(p.intensity);
    if (fmt >= 6) r.put<std::uint8_t>(0x11).put<std::uint8_t>(0).put<std::uint8_t>(p.classification);
    else r.put<std::uint8_t>(0x09).put<std::uint8_t>(static_cast<std::uint8_t>(p.classification | 0x80));
    r.zeros(record - r.s.size());
    if (kRgb[fmt]) {
      std::uint16_t c[3] = {p.r, p.g, p.b};
      std::memcpy(&r.s[kRgb[fmt]], c, 6);
    }
    h.text(r.s);
  }
  return h.s;
}

}  // namespace asiswalk::test
