// PCD v0.7 (PCL): ascii, binary (point-major records) and binary_compressed
// (LZF of the field-major layout: all x, then all y, ...). Fields x y z,
// normal_x/y/z, rgb/rgba (packed 0x00RRGGBB), intensity, label; VIEWPOINT.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "asiswalk/io/decode.hpp"
#include "asiswalk/io/scan_detail.hpp"

namespace asiswalk::io::detail {

namespace {

struct PcdField {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::uint64_t count = 1;
  std::size_t offset = 0;  // in the point record
  std::optional<Target> target;
  PType ptype = PType::F32;
};

std::optional<Target> pcd_target(const std::string& n) {
  if (n == "x") return Target::X;
  if (n == "y") return Target::Y;
  if (n == "z") return Target::Z;
  if (n == "normal_x") return Target::NX;
  if (n == "normal_y") return Target::NY;
  if (n == "normal_z") return Target::NZ;
  if (n == "rgb" || n == "rgba") return Target::PackedRgb;
  if (n == "intensity") return Target::Intensity;
  if (n == "label" || n == "classification") return Target::Classification;
  return std::nullopt;
}

std::optional<PType> pcd_type(char t, std::size_t s) {
  if (t == 'F') return s == 4 ? std::optional(PType::F32) : s == 8 ? std::optional(PType::F64) : std::nullopt;
  if (t == 'I') {
    switch (s) {
      case 1: return PType::I8;
      case 2: return PType::I16;
      case 4: return PType::I32;
      case 8: return PType::I64;
    }
  }
  if (t == 'U') {
    switch (s) {
      case 1: return PType::U8;
      case 2: return PType::U16;
      case 4: return PType::U32;
      case 8: return PType::U64;
    }
  }
  return std::nullopt;
}

bool parse_uint(std::string_view t, std::uint64_t& v) {
  double d;
  if (!parse_double(t, d) || !(d >= 0) || d != std::floor(d) || d > 9e15) return false;
  v = static_cast<std::uint64_t>(d);
  return true;
}

}  // namespace

void read_pcd(ByteSource& src, PointSink& sink, const ReadScanOptions& options) {
  std::vector<PcdField> fields;
  std::optional<std::uint64_t> width, height, points;
  std::vector<double> viewpoint;
  std::string data;
  std::string_view line;
  std::vector<std::string_view> tok(1024);
  bool more = false;
  std::vector<std::size_t> sizes;
  std::vector<char> types;
  std::vector<std::uint64_t> counts;
  std::vector<std::string> names;
  while (src.read_line(line)) {
    std::size_t n = split_tokens(line, tok.data(), tok.size(), more);
    if (n == 0 || tok[0].front() == '#') continue;
    if (more) src.fail_line("too many fields (more than 1023)");
    std::string key(tok[0]);
    if (key == "VERSION") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      for (std::size_t k = 1; k < n; ++k) names.emplace_back(tok[k]);
    } else if (key == "SIZE") {
      for (std::size_t k = 1; k < n; ++k) {
        std::uint64_t s;
        if (!parse_uint(tok[k], s) || !(s == 1 || s == 2 || s == 4 || s == 8))
          src.fail_line("SIZE must be 1, 2, 4 or 8, got \"" + std::string(tok[k].substr(0, 20)) + "\"");
        sizes.push_back(static_cast<std::size_t>(s));
      }
    } else if (key == "TYPE") {
      for (std::size_t k = 1; k < n; ++k) {
        if (tok[k].size() != 1 || (tok[k][0] != 'F' && tok[k][0] != 'I' && tok[k][0] != 'U'))
          src.fail_line("TYPE must be F, I or U, got \"" + std::string(tok[k].substr(0, 20)) + "\"");
        types.push_back(tok[k][0]);
      }
    } else if (key == "COUNT") {
      for (std::size_t k = 1; k < n; ++k) {
        std::uint64_t c;
        if (!parse_uint(tok[k], c) || c == 0 || c > 1000000)
          src.fail_line("bad COUNT \"" + std::string(tok[k].substr(0, 20)) + "\"");
        counts.push_back(c);
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      std::uint64_t v;
      if (n < 2 || !parse_uint(tok[1], v)) src.fail_line(key + " must be a whole number");
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = v;
    } else if (key == "VIEWPOINT") {
      if (n != 8) src.fail_line("VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
      viewpoint.resize(7);
      for (std::size_t k = 0; k < 7; ++k)
        if (!parse_double(tok[k + 1], viewpoint[k]) || !std::isfinite(viewpoint[k]))
          src.fail_line("VIEWPOINT value is not a finite number");
    } else if (key == "DATA") {
      if (n < 2) src.fail_line("DATA needs ascii, binary or binary_compressed");
      data = std::string(tok[1]);
      break;
    } else {
      src.fail_line("unexpected header line \"" + std::string(line.substr(0, 60)) + "\"");
    }
  }
  if (data.empty()) src.fail("truncated header: no DATA line");
  if (data != "ascii" && data != "binary" && data != "binary_compressed")
    src.fail_line("unknown DATA \"" + data + "\" (expected ascii, binary or binary_compressed)");
  if (names.empty()) src.fail_line("header has no FIELDS");
  if (sizes.size() != names.size() || types.size() != names.size())
    src.fail_line("header mismatch: " + std::to_string(names.size()) + " FIELDS, " +
                  std::to_string(sizes.size()) + " SIZE, " + std::to_string(types.size()) + " TYPE");
  if (counts.empty()) counts.assign(names.size(), 1);
  if (counts.size() != names.size())
    src.fail_line("header mismatch: " + std::to_string(names.size()) + " FIELDS but " +
                  std::to_string(counts.size()) + " COUNT");
  if (!width) src.fail_line("header has no WIDTH");
  std::uint64_t h = height.value_or(1);
  std::uint64_t wh = *width * h;
  if (h != 0 && wh / h != *width) src.fail_line("WIDTH*HEIGHT overflows");
  std::uint64_t npts = points.value_or(wh);
  if (npts != wh)
    src.fail_line("header/count mismatch: POINTS " + std::to_string(npts) + " but WIDTH*HEIGHT " +
                  std::to_string(wh));

  std::size_t stride = 0;
  bool has[16] = {};
  for (std::size_t k = 0; k < names.size(); ++k) {
    PcdField f;
    f.name = names[k];
    f.size = sizes[k];
    f.type = types[k];
    f.count = counts[k];
    auto pt = pcd_type(f.type, f.size);
    if (!pt) src.fail_line("field \"" + f.name + "\": TYPE " + f.type + " with SIZE " + std::to_string(f.size) + " is not allowed");
    f.ptype = *pt;
    f.offset = stride;
    stride += f.size * f.count;
    auto t = pcd_target(f.name);
    if (t == Target::PackedRgb && f.size != 4) t.reset();
    if (t && !has[static_cast<int>(*t)]) {
      f.target = t;
      has[static_cast<int>(*t)] = true;
    }
    fields.push_back(f);
  }
  auto H = [&](Target t) { return has[static_cast<int>(t)]; };
  if (!H(Target::X) || !H(Target::Y) || !H(Target::Z))
    format_error(src.name(), -1, -1, "FIELDS lack x, y or z");
  FileFields ff;
  ff.normals = H(Target::NX) && H(Target::NY) && H(Target::NZ);
  ff.colors = H(Target::PackedRgb);
  ff.intensity = H(Target::Intensity);
  ff.classification = H(Target::Classification);
  for (auto& f : fields)
    if (f.target && (*f.target == Target::NX || *f.target == Target::NY || *f.target == Target::NZ) &&
        !ff.normals)
      f.target.reset();

  std::vector<Column> cols;
  for (const auto& f : fields)
    if (f.target) cols.push_back({f.offset, f.ptype, *f.target});

  const bool swap = !kHostLittleEndian;  // PCD binary is little endian
  auto begin = [&](std::uint64_t hint) {
    sink.begin_file(src.name(), ff, Units::Auto, hint);
    if (viewpoint.size() == 7) {
      bool is_default = viewpoint[0] == 0 && viewpoint[1] == 0 && viewpoint[2] == 0 &&
                        viewpoint[3] == 1 && viewpoint[4] == 0 && viewpoint[5] == 0 &&
                        viewpoint[6] == 0;
      if (!is_default) sink.add_viewpoint(viewpoint[0], viewpoint[1], viewpoint[2]);
    }
  };

  if (data == "binary") {
    const std::uint64_t need = npts * stride;
    if (need / stride != npts || need > src.remaining())
      src.fail("truncated or header/count mismatch: header says " + std::to_string(npts) +
               " points (" + std::to_string(need) + " bytes) but only " +
               std::to_string(src.remaining()) + " bytes follow");
    begin(npts);
    const std::size_t per_chunk = kBlockPoints;
    std::uint64_t done = 0;
    while (done < npts) {
      std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(per_chunk, npts - done));
      if (src.fill(n * stride) < n * stride) src.fail("truncated inside the point data");
      Chunk& c = sink.chunk(n);
      decode_columns(src.data(), stride, n, cols, swap, c);
      src.consume(n * stride);
      done += n;
      sink.commit(n, src.offset());
    }
    return;
  }

  if (data == "binary_compressed") {
    if (src.fill(8) < 8) src.fail("truncated: binary_compressed data needs an 8-byte size header");
    std::uint32_t csize, usize;
    std::memcpy(&csize, src.data(), 4);
    std::memcpy(&usize, src.data() + 4, 4);
    const std::uint64_t header_at = src.offset();
    src.consume(8);
    const std::uint64_t need = npts * stride;
    if (need / stride != npts || usize != need)
      format_error(src.name(), static_cast<std::int64_t>(header_at), -1,
                   "header/count mismatch: " + std::to_string(npts) + " points of " +
                       std::to_string(stride) + " bytes need " + std::to_string(need) +
                       " bytes, the compressed block says " + std::to_string(usize));
    if (csize > src.remaining())
      src.fail("truncated: compressed block of " + std::to_string(csize) + " bytes, only " +
               std::to_string(src.remaining()) + " follow");
    // LZF expands at most ~90x (a 3-byte reference copies 264 bytes).
    if (static_cast<std::uint64_t>(usize) > static_cast<std::uint64_t>(csize) * 100 + 64)
      format_error(src.name(), static_cast<std::int64_t>(header_at), -1,
                   "corrupt compressed block: " + std::to_string(csize) +
                       " bytes cannot expand to " + std::to_string(usize));
    if (src.fill(csize) < csize) src.fail("truncated inside the compressed block");
    std::vector<std::uint8_t> raw(usize);
    if (!lzf_decompress(reinterpret_cast<const std::uint8_t*>(src.data()), csize, raw.data(), usize))
      format_error(src.name(), static_cast<std::int64_t>(header_at + 8), -1,
                   "corrupt LZF data in the binary_compressed block");
    src.consume(csize);
    begin(npts);
    // Field-major: field f's values for all points start at npts * offset_f,
    // one every size*count bytes.
    const std::size_t per_chunk = kBlockPoints;
    std::uint64_t done = 0;
    while (done < npts) {
      std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(per_chunk, npts - done));
      Chunk& c = sink.chunk(n);
      for (const auto& f : fields) {
        if (!f.target) continue;
        std::size_t fstride = f.size * f.count;
        const char* base = reinterpret_cast<const char*>(raw.data()) + npts * f.offset + done * fstride;
        std::vector<Column> one{{0, f.ptype, *f.target}};
        decode_columns(base, fstride, n, one, swap, c);
      }
      done += n;
      sink.commit(n, header_at + 8 + (csize * done) / std::max<std::uint64_t>(1, npts));
    }
    return;
  }

  // ascii: one point per line, each field's COUNT values in order.
  std::uint64_t values_per_point = 0;
  for (const auto& f : fields) values_per_point += f.count;
  if (values_per_point > tok.size()) tok.resize(values_per_point);
  begin(std::min<std::uint64_t>(npts, src.remaining() / 6 + 1));
  const std::size_t per_chunk = 16384;
  std::uint64_t done = 0;
  while (done < npts) {
    std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(per_chunk, npts - done));
    Chunk& c = sink.chunk(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!src.read_line(line))
        src.fail_line("truncated or header/count mismatch: header says " + std::to_string(npts) +
                      " points, the file ends after " + std::to_string(done + i));
      std::size_t nt = split_tokens(line, tok.data(), tok.size(), more);
      if (nt < values_per_point)
        src.fail_line("short line: " + std::to_string(nt) + " values, FIELDS need " +
                      std::to_string(values_per_point));
      std::size_t t = 0;
      for (const auto& f : fields) {
        for (std::uint64_t k = 0; k < f.count; ++k, ++t) {
          double v;
          if (!parse_double(tok[t], v))
            src.fail_line("not a number: \"" + std::string(tok[t].substr(0, 40)) + "\" (field " +
                          f.name + ")");
          if (k == 0 && f.target) store_value(c, i, *f.target, v, f.ptype);
        }
      }
    }
    done += n;
    sink.commit(n, src.offset());
  }
}

}  // namespace asiswalk::io::detail
