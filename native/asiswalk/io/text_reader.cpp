// XYZ / PTS / TXT / CSV: one point per line, 3+ numeric columns separated by
// whitespace, commas or semicolons; an optional header line of column names;
// PTS count lines (Leica: "N" then N lines of x y z intensity r g b).
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "asiswalk/io/decode.hpp"
#include "asiswalk/io/scan_detail.hpp"

namespace asiswalk::io::detail {

namespace {

constexpr int kTargets = 11;  // Target::X .. Target::Classification
constexpr std::size_t kMaxColumns = 256;

struct Layout {
  std::array<int, kTargets> col;
  Layout() { col.fill(-1); }
  int& operator[](Target t) { return col[static_cast<int>(t)]; }
  int operator[](Target t) const { return col[static_cast<int>(t)]; }
  int max_col() const { return *std::max_element(col.begin(), col.end()); }
};

std::string clean_name(std::string_view s) {
  std::string r;
  for (char c : s)
    if (c != '"' && c != '\'' && c != '/' && c != '(' && c != ')')
      r.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  return r;
}

int name_target(const std::string& n) {
  if (n == "x" || n == "easting") return static_cast<int>(Target::X);
  if (n == "y" || n == "northing") return static_cast<int>(Target::Y);
  if (n == "z" || n == "elevation" || n == "height") return static_cast<int>(Target::Z);
  if (n == "nx" || n == "normal_x" || n == "normalx") return static_cast<int>(Target::NX);
  if (n == "ny" || n == "normal_y" || n == "normaly") return static_cast<int>(Target::NY);
  if (n == "nz" || n == "normal_z" || n == "normalz") return static_cast<int>(Target::NZ);
  if (n == "r" || n == "red") return static_cast<int>(Target::R);
  if (n == "g" || n == "green") return static_cast<int>(Target::G);
  if (n == "b" || n == "blue") return static_cast<int>(Target::B);
  if (n == "i" || n == "intensity" || n == "scalar_intensity" || n == "reflectance")
    return static_cast<int>(Target::Intensity);
  if (n == "classification" || n == "class" || n == "scalar_classification")
    return static_cast<int>(Target::Classification);
  return -1;
}

bool colour_like(const double* v, std::size_t n, int first) {
  if (static_cast<std::size_t>(first + 3) > n) return false;
  for (int k = first; k < first + 3; ++k)
    if (!(v[k] >= 0 && v[k] <= 255 && v[k] == std::floor(v[k]))) return false;
  return true;
}

bool unit_like(const double* v, std::size_t n, int first) {
  if (static_cast<std::size_t>(first + 3) > n) return false;
  for (int k = first; k < first + 3; ++k)
    if (!(std::fabs(v[k]) <= 1.0001)) return false;
  return true;
}

void set3(Layout& l, Target t0, int c0) {
  for (int k = 0; k < 3; ++k) l.col[static_cast<int>(t0) + k] = c0 + k;
}

// Column meanings by count, for files without a header (see the module comment
// in read_scan.hpp): 3 xyz; 4-5 xyz i; 6 xyz rgb|normals; 7+ PTS-like xyz i rgb,
// else xyz rgb [normals], else xyz normals [rgb].
Layout positional_layout(const double* v, std::size_t n) {
  Layout l;
  set3(l, Target::X, 0);
  if (n == 4 || n == 5) {
    l[Target::Intensity] = 3;
  } else if (n == 6) {
    if (colour_like(v, n, 3)) set3(l, Target::R, 3);
    else if (unit_like(v, n, 3)) set3(l, Target::NX, 3);
  } else if (n >= 7) {
    if (colour_like(v, n, 4)) {
      l[Target::Intensity] = 3;
      set3(l, Target::R, 4);
      if (unit_like(v, n, 7)) set3(l, Target::NX, 7);
    } else if (colour_like(v, n, 3)) {
      set3(l, Target::R, 3);
      if (unit_like(v, n, 6)) set3(l, Target::NX, 6);
    } else if (unit_like(v, n, 3)) {
      set3(l, Target::NX, 3);
      if (colour_like(v, n, 6)) set3(l, Target::R, 6);
    }
  }
  return l;
}

bool is_comment(std::string_view line) {
  std::size_t i = line.find_first_not_of(" \t");
  if (i == std::string_view::npos) return true;  // blank
  return line[i] == '#' || line.substr(i, 2) == "//" || line[i] == '%';
}

}  // namespace

void read_text(ByteSource& src, PointSink& sink, const ReadScanOptions& options) {
  std::vector<std::string_view> tok(kMaxColumns);
  std::vector<double> vals(kMaxColumns);
  std::string_view line;
  bool more = false;

  auto parse_line = [&](std::size_t& n, bool& numeric) {
    n = split_tokens(line, tok.data(), kMaxColumns, more);
    numeric = true;
    for (std::size_t k = 0; k < n; ++k)
      if (!parse_double(tok[k], vals[k])) {
        numeric = false;
        break;
      }
  };

  // First meaningful line: a PTS count, a header, or data.
  std::size_t n = 0;
  bool numeric = false;
  bool have_line = false;
  while (src.read_line(line)) {
    if (is_comment(line)) continue;
    have_line = true;
    break;
  }
  if (!have_line) format_error(src.name(), -1, src.line(), "empty cloud: no data lines");
  parse_line(n, numeric);

  bool pts = false;
  std::uint64_t block_left = 0;
  Layout layout;
  bool have_layout = false;
  std::uint64_t count_hint = src.remaining() / 24;
  if (numeric && n == 1) {
    double c = vals[0];
    if (!(c >= 0 && c == std::floor(c) && c < 1e15))
      src.fail_line("a PTS count line must hold a whole number of points");
    pts = true;
    block_left = static_cast<std::uint64_t>(c);
    count_hint = std::min<std::uint64_t>(block_left, count_hint);
    have_line = false;
  } else if (!numeric) {
    // Header of column names.
    Layout named;
    for (std::size_t k = 0; k < n; ++k) {
      int t = name_target(clean_name(tok[k]));
      if (t >= 0 && named.col[t] < 0) named.col[t] = static_cast<int>(k);
    }
    if (named[Target::X] >= 0 && named[Target::Y] >= 0 && named[Target::Z] >= 0) {
      layout = named;
      have_layout = true;
    }
    have_line = false;
  }

  // Read the first data line (if not already in hand) to fix the layout.
  auto next_data_line = [&]() -> bool {
    while (src.read_line(line)) {
      if (is_comment(line)) continue;
      return true;
    }
    return false;
  };
  if (!have_line) {
    if (!next_data_line()) {
      if (pts && block_left > 0)
        src.fail_line("truncated or header/count mismatch: PTS count says " +
                      std::to_string(block_left) + " points, file has none");
      format_error(src.name(), -1, src.line(), "empty cloud: no data lines");
    }
    parse_line(n, numeric);
  }
  auto check_numeric = [&]() {
    if (numeric) return;
    for (std::size_t k = 0; k < n; ++k) {
      double v;
      if (!parse_double(tok[k], v))
        src.fail_line("not a number: \"" + std::string(tok[k].substr(0, 40)) + "\" (column " +
                      std::to_string(k + 1) + ")");
    }
  };
  check_numeric();
  if (n < 3 && !(pts && n == 1))
    src.fail_line("short line: " + std::to_string(n) + " values, need at least x y z");
  if (!have_layout) layout = positional_layout(vals.data(), n);
  const int need = layout.max_col() + 1;

  FileFields fields;
  fields.normals = layout[Target::NX] >= 0 && layout[Target::NY] >= 0 && layout[Target::NZ] >= 0;
  fields.colors = layout[Target::R] >= 0 && layout[Target::G] >= 0 && layout[Target::B] >= 0;
  fields.intensity = layout[Target::Intensity] >= 0;
  fields.classification = layout[Target::Classification] >= 0;
  std::vector<std::pair<int, Target>> used;
  for (int t = 0; t < kTargets; ++t) {
    Target tt = static_cast<Target>(t);
    if (layout.col[t] < 0) continue;
    if ((tt == Target::NX || tt == Target::NY || tt == Target::NZ) && !fields.normals) continue;
    if ((tt == Target::R || tt == Target::G || tt == Target::B) && !fields.colors) continue;
    used.emplace_back(layout.col[t], tt);
  }
  sink.begin_file(src.name(), fields, Units::Auto, count_hint);

  const std::size_t per_chunk = 16384;
  std::size_t i = 0;
  Chunk* c = &sink.chunk(per_chunk);
  bool line_ready = true;  // `line` holds an unparsed-but-split data line
  for (;;) {
    if (!line_ready) {
      if (!next_data_line()) break;
      parse_line(n, numeric);
      check_numeric();
    }
    line_ready = false;
    if (pts && n == 1) {
      if (block_left != 0)
        src.fail_line("header/count mismatch: a new PTS count line while " +
                      std::to_string(block_left) + " points of the previous block are missing");
      double cnt = vals[0];
      if (!(cnt >= 0 && cnt == std::floor(cnt) && cnt < 1e15))
        src.fail_line("a PTS count line must hold a whole number of points");
      block_left = static_cast<std::uint64_t>(cnt);
      continue;
    }
    if (pts) {
      if (block_left == 0)
        src.fail_line("header/count mismatch: more points than the PTS count line says");
      --block_left;
    }
    if (static_cast<int>(n) < need)
      src.fail_line("short line: " + std::to_string(n) + " values, expected " +
                    std::to_string(need));
    for (const auto& [col, t] : used) {
      bool colour = t == Target::R || t == Target::G || t == Target::B;
      store_value(*c, i, t, vals[col], colour ? PType::U8 : PType::F64);  // colours 0-255
    }
    if (++i == per_chunk) {
      sink.commit(i, src.offset());
      i = 0;
      c = &sink.chunk(per_chunk);
    }
  }
  if (pts && block_left != 0)
    src.fail_line("truncated or header/count mismatch: PTS count line promised " +
                  std::to_string(block_left) + " more points");
  sink.commit(i, src.offset());
}

}  // namespace asiswalk::io::detail
