// PLY: ascii, binary_little_endian, binary_big_endian; any numeric property
// type; elements other than "vertex" (faces, PCL's camera) skipped.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "asiswalk/io/decode.hpp"
#include "asiswalk/io/scan_detail.hpp"

namespace asiswalk::io::detail {

namespace {

struct PlyProperty {
  std::string name;
  PType type = PType::F32;
  bool is_list = false;
  PType count_type = PType::U8;  // list length type
  std::optional<Target> target;  // vertex properties we keep
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
  bool fixed() const {
    return std::none_of(props.begin(), props.end(), [](const PlyProperty& p) { return p.is_list; });
  }
  std::size_t stride() const {
    std::size_t s = 0;
    for (const auto& p : props) s += type_size(p.type);
    return s;
  }
};

std::optional<PType> ply_type(std::string_view t) {
  if (t == "char" || t == "int8") return PType::I8;
  if (t == "uchar" || t == "uint8") return PType::U8;
  if (t == "short" || t == "int16") return PType::I16;
  if (t == "ushort" || t == "uint16") return PType::U16;
  if (t == "int" || t == "int32") return PType::I32;
  if (t == "uint" || t == "uint32") return PType::U32;
  if (t == "float" || t == "float32") return PType::F32;
  if (t == "double" || t == "float64") return PType::F64;
  return std::nullopt;
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (auto& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

std::optional<Target> vertex_target(const std::string& name) {
  std::string n = lower(name);
  if (n == "x") return Target::X;
  if (n == "y") return Target::Y;
  if (n == "z") return Target::Z;
  if (n == "nx" || n == "normal_x") return Target::NX;
  if (n == "ny" || n == "normal_y") return Target::NY;
  if (n == "nz" || n == "normal_z") return Target::NZ;
  if (n == "red" || n == "r" || n == "diffuse_red") return Target::R;
  if (n == "green" || n == "g" || n == "diffuse_green") return Target::G;
  if (n == "blue" || n == "b" || n == "diffuse_blue") return Target::B;
  if (n == "intensity" || n == "scalar_intensity" || n == "reflectance" ||
      n == "scalar_reflectance")
    return Target::Intensity;
  if (n == "classification" || n == "scalar_classification") return Target::Classification;
  return std::nullopt;
}

bool parse_count(std::string_view t, std::uint64_t& v) {
  if (t.empty() || t.size() > 19) return false;
  v = 0;
  for (char c : t) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return true;
}

enum class Encoding { Ascii, BinaryLE, BinaryBE };

// Skips one row of an element with list properties in binary; false at end of data.
bool skip_binary_row(ByteSource& src, const PlyElement& el, bool swap) {
  for (const auto& p : el.props) {
    if (!p.is_list) {
      std::size_t s = type_size(p.type);
      if (src.fill(s) < s) return false;
      src.consume(s);
      continue;
    }
    std::size_t cs = type_size(p.count_type);
    if (src.fill(cs) < cs) return false;
    double count = load_value(src.data(), p.count_type, swap);
    src.consume(cs);
    if (count < 0) src.fail("negative list length in element \"" + el.name + "\"");
    std::uint64_t bytes = static_cast<std::uint64_t>(count) * type_size(p.type);
    if (bytes > src.remaining()) return false;
    src.seek(src.offset() + bytes);
  }
  return true;
}

}  // namespace

void read_ply(ByteSource& src, PointSink& sink, const ReadScanOptions& options) {
  std::string_view line;
  if (!src.read_line(line) || line != "ply")
    format_error(src.name(), 0, -1, "wrong magic: a PLY file starts with the line \"ply\"");
  std::optional<Encoding> enc;
  std::vector<PlyElement> elements;
  bool ended = false;
  std::string_view tok[8];
  while (src.read_line(line)) {
    bool more = false;
    std::size_t n = split_tokens(line, tok, 8, more);
    if (n == 0) continue;
    if (tok[0] == "end_header") {
      ended = true;
      break;
    }
    if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (n < 2) src.fail_line("format line without an encoding");
      if (tok[1] == "ascii") enc = Encoding::Ascii;
      else if (tok[1] == "binary_little_endian") enc = Encoding::BinaryLE;
      else if (tok[1] == "binary_big_endian") enc = Encoding::BinaryBE;
      else src.fail_line("unknown PLY format \"" + std::string(tok[1]) + "\"");
    } else if (tok[0] == "element") {
      std::uint64_t count = 0;
      if (n < 3 || !parse_count(tok[2], count))
        src.fail_line("bad element line (expected: element NAME COUNT)");
      elements.push_back({std::string(tok[1]), count, {}});
    } else if (tok[0] == "property") {
      if (elements.empty()) src.fail_line("property before any element");
      PlyProperty p;
      if (n >= 2 && tok[1] == "list") {
        if (n < 5) src.fail_line("bad list property (expected: property list COUNT_TYPE TYPE NAME)");
        auto ct = ply_type(tok[2]);
        auto it = ply_type(tok[3]);
        if (!ct || !it) src.fail_line("unknown property type in list property");
        if (*ct == PType::F32 || *ct == PType::F64)
          src.fail_line("list length type must be an integer type");
        p.is_list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = std::string(tok[4]);
      } else {
        if (n < 3) src.fail_line("bad property line (expected: property TYPE NAME)");
        auto t = ply_type(tok[1]);
        if (!t) src.fail_line("unknown property type \"" + std::string(tok[1]) + "\"");
        p.type = *t;
        p.name = std::string(tok[2]);
      }
      elements.back().props.push_back(p);
    } else {
      src.fail_line("unexpected header line \"" + std::string(line.substr(0, 60)) + "\"");
    }
  }
  if (!ended) src.fail("truncated header: no end_header line");
  if (!enc) format_error(src.name(), -1, -1, "header has no format line");
  auto vit = std::find_if(elements.begin(), elements.end(),
                          [](const PlyElement& e) { return e.name == "vertex"; });
  if (vit == elements.end()) format_error(src.name(), -1, -1, "header has no vertex element");
  PlyElement& vertex = *vit;

  // The vertex properties we keep, and which attributes the file provides.
  bool has[16] = {};
  for (auto& p : vertex.props) {
    auto t = vertex_target(p.name);
    if (t && !p.is_list && !has[static_cast<int>(*t)]) {
      p.target = t;
      has[static_cast<int>(*t)] = true;
    }
  }
  auto H = [&](Target t) { return has[static_cast<int>(t)]; };
  if (!H(Target::X) || !H(Target::Y) || !H(Target::Z))
    format_error(src.name(), -1, -1,
                 "vertex element lacks a property: needs x, y and z (has " +
                     std::to_string(vertex.props.size()) + " properties)");
  FileFields fields;
  fields.normals = H(Target::NX) && H(Target::NY) && H(Target::NZ);
  fields.colors = H(Target::R) && H(Target::G) && H(Target::B);
  fields.intensity = H(Target::Intensity);
  fields.classification = H(Target::Classification);
  // Partial attribute sets (nx without ny...) are ignored.
  for (auto& p : vertex.props) {
    if (!p.target) continue;
    Target t = *p.target;
    if ((t == Target::NX || t == Target::NY || t == Target::NZ) && !fields.normals) p.target.reset();
    if ((t == Target::R || t == Target::G || t == Target::B) && !fields.colors) p.target.reset();
  }

  const bool swap = enc == Encoding::BinaryBE ? kHostLittleEndian
                    : enc == Encoding::BinaryLE ? !kHostLittleEndian
                                                : false;
  const std::uint64_t data_bytes = src.remaining();

  if (*enc != Encoding::Ascii) {
    // Elements before the vertices.
    for (auto it = elements.begin(); it != vit; ++it) {
      if (it->fixed()) {
        std::uint64_t bytes = it->count * it->stride();
        if (it->stride() && (bytes / it->stride() != it->count || bytes > src.remaining()))
          src.fail("truncated: element \"" + it->name + "\" needs " + std::to_string(bytes) +
                   " bytes, " + std::to_string(src.remaining()) + " left");
        src.seek(src.offset() + bytes);
      } else {
        for (std::uint64_t r = 0; r < it->count; ++r)
          if (!skip_binary_row(src, *it, swap))
            src.fail("truncated in element \"" + it->name + "\" row " + std::to_string(r));
      }
    }
    if (vertex.fixed()) {
      const std::size_t stride = vertex.stride();
      std::vector<Column> cols;
      std::size_t off = 0;
      for (const auto& p : vertex.props) {
        if (p.target) cols.push_back({off, p.type, *p.target});
        off += type_size(p.type);
      }
      const std::uint64_t need = vertex.count * stride;
      if (need / stride != vertex.count || need > src.remaining())
        src.fail("truncated or header/count mismatch: header says " +
                 std::to_string(vertex.count) + " vertices (" + std::to_string(need) +
                 " bytes) but only " + std::to_string(src.remaining()) + " bytes follow");
      sink.begin_file(src.name(), fields, Units::Auto, vertex.count);
      const std::size_t per_chunk = kBlockPoints;
      std::uint64_t done = 0;
      while (done < vertex.count) {
        std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(per_chunk, vertex.count - done));
        std::size_t got = src.fill(n * stride);
        if (got < n * stride) src.fail("truncated: file ends inside the vertex data");
        Chunk& c = sink.chunk(n);
        decode_columns(src.data(), stride, n, cols, swap, c);
        src.consume(n * stride);
        done += n;
        sink.commit(n, src.offset());
      }
    } else {
      // Vertex rows with list properties: row by row.
      sink.begin_file(src.name(), fields, Units::Auto, std::min<std::uint64_t>(vertex.count, data_bytes / 3));
      const std::size_t per_chunk = 65536;
      std::uint64_t done = 0;
      while (done < vertex.count) {
        std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(per_chunk, vertex.count - done));
        Chunk& c = sink.chunk(n);
        for (std::size_t i = 0; i < n; ++i) {
          for (const auto& p : vertex.props) {
            if (p.is_list) {
              std::size_t cs = type_size(p.count_type);
              if (src.fill(cs) < cs) src.fail("truncated inside the vertex data");
              double count = load_value(src.data(), p.count_type, swap);
              src.consume(cs);
              if (count < 0) src.fail("negative list length in vertex");
              std::uint64_t bytes = static_cast<std::uint64_t>(count) * type_size(p.type);
              if (bytes > src.remaining()) src.fail("truncated inside the vertex data");
              src.seek(src.offset() + bytes);
              continue;
            }
            std::size_t s = type_size(p.type);
            if (src.fill(s) < s) src.fail("truncated inside the vertex data");
            if (p.target) store_value(c, i, *p.target, load_value(src.data(), p.type, swap), p.type);
            src.consume(s);
          }
        }
        done += n;
        sink.commit(n, src.offset());
      }
    }
    return;
  }

  // ascii: one row per line.
  for (auto it = elements.begin(); it != vit; ++it)
    for (std::uint64_t r = 0; r < it->count; ++r)
      if (!src.read_line(line))
        src.fail_line("truncated: file ends in element \"" + it->name + "\" (row " +
                      std::to_string(r + 1) + " of " + std::to_string(it->count) + ")");
  sink.begin_file(src.name(), fields, Units::Auto, std::min<std::uint64_t>(vertex.count, data_bytes / 4));
  std::vector<std::string_view> tokens(4096);
  const std::size_t per_chunk = 16384;
  std::uint64_t done = 0;
  while (done < vertex.count) {
    std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(per_chunk, vertex.count - done));
    Chunk& c = sink.chunk(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!src.read_line(line))
        src.fail_line("truncated or header/count mismatch: header says " +
                      std::to_string(vertex.count) + " vertices, file ends after " +
                      std::to_string(done + i));
      bool more = false;
      std::size_t nt = split_tokens(line, tokens.data(), tokens.size(), more);
      std::size_t t = 0;
      for (const auto& p : vertex.props) {
        if (t >= nt)
          src.fail_line("short property list: " + std::to_string(nt) +
                        " values on the line, vertex has " + std::to_string(vertex.props.size()) +
                        " properties");
        double v;
        if (!parse_double(tokens[t], v))
          src.fail_line("not a number: \"" + std::string(tokens[t].substr(0, 40)) +
                        "\" (property " + p.name + ")");
        ++t;
        if (p.is_list) {
          if (v < 0 || v > 1e6) src.fail_line("bad list length in vertex");
          t += static_cast<std::size_t>(v);
          continue;
        }
        if (p.target) store_value(c, i, *p.target, v, p.type);
      }
    }
    done += n;
    sink.commit(n, src.offset());
  }
}

}  // namespace asiswalk::io::detail
