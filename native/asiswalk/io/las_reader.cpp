// LAS 1.0-1.4, uncompressed, point data formats 0-10: scale/offset, RGB
// (16-bit to 8-bit), intensity, classification; 1.4's 64-bit point count.
// Units: the CRS in the VLRs (GeoTIFF ProjLinearUnitsGeoKey 3076, or the
// OGC WKT's linear UNIT) says feet or US survey feet; otherwise metres.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "asiswalk/io/decode.hpp"
#include "asiswalk/io/scan_detail.hpp"

namespace asiswalk::io::detail {

namespace {

template <class T>
T le(const char* p) {
  return load<T, !kHostLittleEndian>(p);
}

// Minimum record length of point formats 0-10.
constexpr std::size_t kMinRecord[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
// Byte offset of RGB in formats 2, 3, 5, 7, 8, 10 (0 = none).
constexpr std::size_t kRgbOffset[11] = {0, 0, 20, 28, 0, 28, 0, 30, 30, 0, 30};

Units units_from_epsg(unsigned code) {
  if (code == 9001) return Units::Metres;
  if (code == 9002) return Units::Feet;
  if (code == 9003) return Units::USFeet;
  return Units::Auto;
}

// GeoKeyDirectoryTag: 4 shorts of header, then (id, location, count, value) per key.
Units units_from_geokeys(const char* p, std::size_t len) {
  if (len < 8) return Units::Auto;
  std::size_t nkeys = le<std::uint16_t>(p + 6);
  for (std::size_t k = 0; k < nkeys && 8 + 8 * (k + 1) <= len; ++k) {
    const char* e = p + 8 + 8 * k;
    unsigned id = le<std::uint16_t>(e), loc = le<std::uint16_t>(e + 2),
             value = le<std::uint16_t>(e + 6);
    if (id == 3076 && loc == 0) return units_from_epsg(value);  // ProjLinearUnitsGeoKey
  }
  return Units::Auto;
}

// OGC WKT (1 or 2): the last UNIT / LENGTHUNIT is the projected CRS's linear unit.
Units units_from_wkt(std::string wkt) {
  for (auto& c : wkt) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::size_t at = wkt.rfind("unit[");
  if (at == std::string::npos) return Units::Auto;
  std::size_t q1 = wkt.find('"', at), q2 = q1 == std::string::npos ? q1 : wkt.find('"', q1 + 1);
  if (q2 == std::string::npos) return Units::Auto;
  std::string name = wkt.substr(q1 + 1, q2 - q1 - 1);
  double factor = 0;
  std::size_t comma = wkt.find(',', q2);
  if (comma != std::string::npos) {
    std::size_t end = wkt.find_first_of(",]", comma + 1);
    parse_double(std::string_view(wkt).substr(comma + 1, end - comma - 1), factor);
  }
  if (name.find("us survey") != std::string::npos || name.find("foot_us") != std::string::npos ||
      name.find("us_survey") != std::string::npos || std::fabs(factor - 1200.0 / 3937.0) < 1e-9)
    return Units::USFeet;
  if (name.find("foot") != std::string::npos || name.find("feet") != std::string::npos ||
      std::fabs(factor - 0.3048) < 1e-9)
    return Units::Feet;
  if (name.find("met") != std::string::npos || factor == 1.0) return Units::Metres;
  return Units::Auto;
}

}  // namespace

void read_las(ByteSource& src, PointSink& sink, const ReadScanOptions& options) {
  const std::size_t kHeader12 = 227;
  std::size_t got = src.fill(375);
  const char* h = src.data();
  if (got < 4 || std::memcmp(h, "LASF", 4) != 0)
    format_error(src.name(), 0, -1, "wrong magic: a LAS file starts with \"LASF\"");
  if (got < kHeader12) src.fail("truncated: the LAS header needs 227 bytes, file has " + std::to_string(got));
  const unsigned major = static_cast<unsigned char>(h[24]), minor = static_cast<unsigned char>(h[25]);
  if (major != 1 || minor > 4)
    format_error(src.name(), 24, -1, "unsupported LAS version " + std::to_string(major) + "." + std::to_string(minor));
  const std::size_t header_size = le<std::uint16_t>(h + 94);
  const std::uint64_t point_offset = le<std::uint32_t>(h + 96);
  const std::uint32_t nvlr = le<std::uint32_t>(h + 100);
  const unsigned format_byte = static_cast<unsigned char>(h[104]);
  const std::size_t record = le<std::uint16_t>(h + 105);
  std::uint64_t count = le<std::uint32_t>(h + 107);
  double scale[3], offset[3];
  for (int k = 0; k < 3; ++k) {
    scale[k] = le<double>(h + 131 + 8 * k);
    offset[k] = le<double>(h + 155 + 8 * k);
  }
  if (format_byte & 0xC0)
    format_error(src.name(), 104, -1,
                 "LAZ (compressed LAS) is read by asiswalk's Python layer with laspy and lazrs; "
                 "without them convert it to LAS (e.g. `pdal translate in.laz out.las`)");
  const unsigned fmt = format_byte & 0x3F;
  if (fmt > 10) format_error(src.name(), 104, -1, "unknown point data format " + std::to_string(fmt));
  if (header_size < kHeader12 || header_size > point_offset)
    format_error(src.name(), 94, -1, "bad header size " + std::to_string(header_size));
  if (record < kMinRecord[fmt])
    format_error(src.name(), 105, -1,
                 "point record length " + std::to_string(record) + " is shorter than format " +
                     std::to_string(fmt) + " needs (" + std::to_string(kMinRecord[fmt]) + ")");
  std::uint64_t evlr_start = 0;
  std::uint32_t nevlr = 0;
  if (minor >= 4 && header_size >= 375 && got >= 375) {
    std::uint64_t count64 = le<std::uint64_t>(h + 247);
    if (count64 != 0 || count == 0) count = count64;
    evlr_start = le<std::uint64_t>(h + 235);
    nevlr = le<std::uint32_t>(h + 243);
  }
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(scale[k]) || scale[k] == 0 || !std::isfinite(offset[k]))
      format_error(src.name(), 131, -1, "scale factors must be finite and non-zero, offsets finite");

  // Units from the VLRs (and the 1.4 EVLRs).
  Units geokey = Units::Auto, wkt = Units::Auto;
  auto look = [&](const char* user, unsigned rid, const char* data, std::size_t len) {
    if (std::strncmp(user, "LASF_Projection", 16) != 0) return;
    if (rid == 34735) geokey = units_from_geokeys(data, len);
    else if (rid == 2112) wkt = units_from_wkt(std::string(data, strnlen(data, len)));
  };
  if (point_offset > src.size())
    format_error(src.name(), 96, -1,
                 "truncated: point data offset " + std::to_string(point_offset) +
                     " is beyond the end of the file (" + std::to_string(src.size()) + " bytes)");
  src.seek(header_size);
  for (std::uint32_t v = 0; v < nvlr; ++v) {
    if (src.offset() + 54 > point_offset || src.fill(54) < 54)
      src.fail("VLR " + std::to_string(v) + " runs into the point data");
    char user[17] = {};
    std::memcpy(user, src.data() + 2, 16);
    unsigned rid = le<std::uint16_t>(src.data() + 18);
    std::size_t len = le<std::uint16_t>(src.data() + 20);
    src.consume(54);
    if (src.offset() + len > point_offset || src.fill(len) < len)
      src.fail("VLR " + std::to_string(v) + " runs into the point data");
    look(user, rid, src.data(), len);
    src.consume(len);
  }
  const std::uint64_t need = count * record;
  if (need / record != count || point_offset > src.size() || need > src.size() - point_offset)
    format_error(src.name(), static_cast<std::int64_t>(point_offset), -1,
                 "truncated or header/count mismatch: header says " + std::to_string(count) +
                     " points of " + std::to_string(record) + " bytes from byte " +
                     std::to_string(point_offset) + ", the file has " + std::to_string(src.size()) +
                     " bytes");
  if (nevlr > 0 && evlr_start >= point_offset + need && evlr_start < src.size()) {
    src.seek(evlr_start);
    for (std::uint32_t v = 0; v < nevlr && v < 1024; ++v) {
      if (src.fill(60) < 60) break;
      char user[17] = {};
      std::memcpy(user, src.data() + 2, 16);
      unsigned rid = le<std::uint16_t>(src.data() + 18);
      std::uint64_t len = le<std::uint64_t>(src.data() + 20);
      src.consume(60);
      if (len > src.remaining()) break;
      if (len <= (16u << 20) && src.fill(static_cast<std::size_t>(len)) == len)
        look(user, rid, src.data(), static_cast<std::size_t>(len));
      src.seek(src.offset() + len);
    }
  }
  Units file_units = geokey != Units::Auto ? geokey : wkt;

  FileFields ff;
  ff.intensity = true;
  ff.classification = true;
  ff.colors = kRgbOffset[fmt] != 0;
  std::vector<Column> cols = {{0, PType::I32, Target::X}, {4, PType::I32, Target::Y},
                              {8, PType::I32, Target::Z}, {12, PType::U16, Target::Intensity},
                              {fmt >= 6 ? 16u : 15u, PType::U8, Target::Classification}};
  if (ff.colors) {
    cols.push_back({kRgbOffset[fmt], PType::U16, Target::Rgb16R});
    cols.push_back({kRgbOffset[fmt] + 2, PType::U16, Target::Rgb16G});
    cols.push_back({kRgbOffset[fmt] + 4, PType::U16, Target::Rgb16B});
  }
  sink.begin_file(src.name(), ff, file_units, count);
  src.seek(point_offset);
  const std::size_t per_chunk = kBlockPoints;
  int rgb_shift = 8;
  if (ff.colors && count > 0) {
    // Files should store 16-bit colour; some store 0-255. Decide from the
    // records in the first read buffer (chunk_bytes; the Python LAZ path mirrors this).
    std::size_t first = static_cast<std::size_t>(
        std::min<std::uint64_t>(count, std::max<std::size_t>(1, src.buffer_bytes() / record)));
    if (src.fill(first * record) < first * record) src.fail("truncated inside the point data");
    unsigned mx = 0;
    for (std::size_t i = 0; i < first; ++i)
      for (int k = 0; k < 3; ++k)
        mx = std::max<unsigned>(mx, le<std::uint16_t>(src.data() + i * record + kRgbOffset[fmt] + 2 * k));
    rgb_shift = mx > 255 ? 8 : 0;
  }
  std::uint64_t done = 0;
  while (done < count) {
    std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(per_chunk, count - done));
    if (src.fill(n * record) < n * record) src.fail("truncated inside the point data");
    const char* base = src.data();
    Chunk& c = sink.chunk(n);
    decode_columns(base, record, n, cols, !kHostLittleEndian, c, rgb_shift);
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) c.xyz[3 * i + k] = c.xyz[3 * i + k] * scale[k] + offset[k];
    if (fmt < 6)
      for (std::size_t i = 0; i < n; ++i) c.classification[i] &= 0x1F;  // flags in bits 5-7
    src.consume(n * record);
    done += n;
    sink.commit(n, src.offset());
  }
}

}  // namespace asiswalk::io::detail
