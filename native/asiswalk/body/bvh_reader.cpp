#include "asiswalk/body/bvh_reader.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

#include "asiswalk/error.hpp"

namespace asiswalk::body {

namespace {

constexpr std::size_t kMaxJoints = 100000;
constexpr int kMaxDepth = 512;
constexpr double kCmuUnit = 0.056444;  // metres per CMU unit (cgspeed BVH)

struct Token {
  std::string_view text;
  std::int64_t offset = -1, line = -1;
};

// Whitespace tokenizer over the buffer that tracks lines; braces are tokens of their own.
class Lexer {
 public:
  Lexer(const char* data, std::size_t size, const std::string& name)
      : data_(data), size_(size), name_(name) {}

  [[noreturn]] void fail(const Token& at, const std::string& problem) const {
    throw FormatError(FileKind::Motion, name_, at.offset, at.line, problem);
  }
  [[noreturn]] void fail_here(const std::string& problem) const {
    throw FormatError(FileKind::Motion, name_, static_cast<std::int64_t>(pos_), line_, problem);
  }

  bool next(Token& t) {
    skip_space();
    if (pos_ >= size_) return false;
    t.offset = static_cast<std::int64_t>(pos_);
    t.line = line_;
    std::size_t start = pos_;
    if (data_[pos_] == '{' || data_[pos_] == '}') {
      ++pos_;
    } else {
      while (pos_ < size_ && !is_space(data_[pos_]) && data_[pos_] != '{' && data_[pos_] != '}')
        ++pos_;
    }
    t.text = std::string_view(data_ + start, pos_ - start);
    return true;
  }

  Token expect(const char* what) {
    Token t;
    if (!next(t)) fail_here(std::string("unexpected end of file, expected ") + what);
    return t;
  }

  // The rest of the current line, trimmed (joint names may contain spaces).
  Token rest_of_line(const char* what) {
    while (pos_ < size_ && (data_[pos_] == ' ' || data_[pos_] == '\t')) ++pos_;
    Token t;
    t.offset = static_cast<std::int64_t>(pos_);
    t.line = line_;
    std::size_t start = pos_;
    while (pos_ < size_ && data_[pos_] != '\n' && data_[pos_] != '\r' && data_[pos_] != '{') ++pos_;
    std::size_t end = pos_;
    while (end > start && (data_[end - 1] == ' ' || data_[end - 1] == '\t')) --end;
    t.text = std::string_view(data_ + start, end - start);
    if (t.text.empty()) fail(t, std::string("missing ") + what);
    return t;
  }

  double number(const char* what) {
    Token t = expect(what);
    double v;
    if (!parse_double(t.text, v)) fail(t, std::string("expected a number for ") + what + ", got '" +
                                           std::string(t.text.substr(0, 40)) + "'");
    return v;
  }

  // Moves to the start of the next non-empty line; false at end of file.
  bool next_line(std::string_view& text, std::int64_t& line, std::int64_t& offset) {
    while (pos_ < size_) {
      std::size_t start = pos_;
      while (pos_ < size_ && data_[pos_] != '\n') ++pos_;
      std::size_t end = pos_;
      std::int64_t this_line = line_;
      if (pos_ < size_) {
        ++pos_;
        ++line_;
      }
      std::string_view s(data_ + start, end - start);
      std::size_t a = 0;
      while (a < s.size() && is_space(s[a])) ++a;
      if (a == s.size()) continue;
      text = s;
      line = this_line;
      offset = static_cast<std::int64_t>(start);
      return true;
    }
    return false;
  }

  // Skips to the end of the current line (after the Frame Time value).
  void finish_line() {
    while (pos_ < size_ && data_[pos_] != '\n') {
      if (!is_space(data_[pos_])) fail_here("unexpected text after the frame time");
      ++pos_;
    }
    if (pos_ < size_) {
      ++pos_;
      ++line_;
    }
  }

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

  static bool parse_double(std::string_view s, double& v) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty()) return false;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
  }

  std::size_t size() const { return size_; }
  const std::string& name() const { return name_; }

 private:
  void skip_space() {
    while (pos_ < size_ && is_space(data_[pos_])) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  const char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 1;
  const std::string& name_;
};

// Channel codes: 0..2 = X/Y/Z position, 3..5 = X/Y/Z rotation.
int channel_code(std::string_view s) {
  auto lower = [](std::string_view a, const char* b) {
    std::size_t n = std::char_traits<char>::length(b);
    if (a.size() != n) return false;
    for (std::size_t i = 0; i < n; ++i)
      if (std::tolower(static_cast<unsigned char>(a[i])) != b[i]) return false;
    return true;
  };
  const char* names[6] = {"xposition", "yposition", "zposition", "xrotation", "yrotation", "zrotation"};
  for (int i = 0; i < 6; ++i)
    if (lower(s, names[i])) return i;
  return -1;
}

struct RawJoint {
  std::string name;
  int parent = -1;
  bool end_site = false;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<int> channels;  // codes
  std::size_t first_channel = 0;
};

class HierarchyParser {
 public:
  explicit HierarchyParser(Lexer& lex) : lex_(lex) {}

  void parse_joint_body(int index, int depth) {
    if (depth > kMaxDepth) lex_.fail_here("hierarchy nested deeper than 512 levels");
    Token open = lex_.expect("'{'");
    if (open.text != "{") lex_.fail(open, "expected '{' after the joint name, got '" + str(open.text) + "'");
    bool have_offset = false, have_channels = false;
    while (true) {
      Token t = lex_.expect("'}'");
      if (t.text == "}") break;
      if (t.text == "OFFSET") {
        if (have_offset) lex_.fail(t, "second OFFSET in joint '" + joints[index].name + "'");
        for (int k = 0; k < 3; ++k) joints[index].offset[k] = lex_.number("OFFSET");
        have_offset = true;
      } else if (t.text == "CHANNELS") {
        if (joints[index].end_site) lex_.fail(t, "CHANNELS inside an End Site");
        if (have_channels) lex_.fail(t, "second CHANNELS in joint '" + joints[index].name + "'");
        Token nt = lex_.expect("channel count");
        int n = -1;
        auto r = std::from_chars(nt.text.data(), nt.text.data() + nt.text.size(), n);
        if (r.ec != std::errc() || r.ptr != nt.text.data() + nt.text.size() || n < 0 || n > 6)
          lex_.fail(nt, "channel count must be 0 to 6, got '" + str(nt.text) + "'");
        unsigned seen = 0;
        for (int k = 0; k < n; ++k) {
          Token ct = lex_.expect("channel name");
          int code = channel_code(ct.text);
          if (code < 0) lex_.fail(ct, "unknown channel '" + str(ct.text) + "'");
          if (seen & (1u << code)) lex_.fail(ct, "channel '" + str(ct.text) + "' given twice");
          seen |= 1u << code;
          joints[index].channels.push_back(code);
        }
        joints[index].first_channel = channel_count;
        channel_count += static_cast<std::size_t>(n);
        have_channels = true;
      } else if (t.text == "JOINT") {
        if (joints[index].end_site) lex_.fail(t, "JOINT inside an End Site");
        Token name = lex_.rest_of_line("joint name");
        int child = add(str(name.text), index, false, name);
        parse_joint_body(child, depth + 1);
      } else if (t.text == "End") {
        if (joints[index].end_site) lex_.fail(t, "End Site inside an End Site");
        Token site = lex_.expect("'Site'");
        if (site.text != "Site") lex_.fail(site, "expected 'End Site', got 'End " + str(site.text) + "'");
        int child = add(joints[index].name + "_end", index, true, site);
        parse_joint_body(child, depth + 1);
      } else if (t.text == "MOTION" || t.text == "ROOT") {
        lex_.fail(t, "missing '}' before " + str(t.text) + " (joint '" + joints[index].name + "')");
      } else {
        lex_.fail(t, "unexpected '" + str(t.text.substr(0, 40)) + "' in joint '" + joints[index].name + "'");
      }
    }
    if (!have_offset) lex_.fail_here("joint '" + joints[index].name + "' has no OFFSET");
  }

  int add(std::string name, int parent, bool end_site, const Token& at) {
    if (joints.size() >= kMaxJoints) lex_.fail(at, "more than 100000 joints");
    RawJoint j;
    j.name = std::move(name);
    j.parent = parent;
    j.end_site = end_site;
    joints.push_back(std::move(j));
    return static_cast<int>(joints.size()) - 1;
  }

  static std::string str(std::string_view s) { return std::string(s); }

  std::vector<RawJoint> joints;
  std::size_t channel_count = 0;

 private:
  Lexer& lex_;
};

Eigen::Quaterniond axis_rotation(int axis, double degrees) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * (M_PI / 180.0), Eigen::Vector3d::Unit(axis)));
}

}  // namespace

double unit_metres(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  if (unit == "inch" || unit == "in") return 0.0254;
  if (unit == "cmu") return kCmuUnit;
  throw ParameterError("units", "unknown unit '" + unit + "' (use auto, m, cm, mm, inch or cmu)");
}

Motion parse_bvh(const char* data, std::size_t size, const std::string& name,
                 const BvhReadOptions& options) {
  if (options.units != "auto") unit_metres(options.units);  // validates
  if (!(options.metres_per_unit >= 0.0 && options.metres_per_unit <= 1e3))
    throw ParameterError("metres_per_unit", "must be 0 (unused) or in (0, 1000]");
  if (options.up_axis != "auto" && options.up_axis != "y" && options.up_axis != "z" &&
      options.up_axis != "Y" && options.up_axis != "Z")
    throw ParameterError("up_axis", "must be auto, y or z, got '" + options.up_axis + "'");
  if (!(options.stature_hint_m > 0.5 && options.stature_hint_m <= 2.5))
    throw ParameterError("stature_hint_m", "must be in (0.5, 2.5] metres");
  if (!(options.min_frame_time > 0 && options.max_frame_time >= options.min_frame_time))
    throw ParameterError("min_frame_time", "need 0 < min_frame_time <= max_frame_time");

  Lexer lex(data, size, name);
  HierarchyParser hp(lex);
  Token t;
  if (!lex.next(t)) lex.fail_here("empty file (expected HIERARCHY)");
  if (t.text != "HIERARCHY") lex.fail(t, "expected HIERARCHY at the start, got '" + std::string(t.text.substr(0, 40)) + "'");
  while (true) {
    Token k = lex.expect("ROOT or MOTION");
    if (k.text == "ROOT") {
      Token jn = lex.rest_of_line("root name");
      int root = hp.add(std::string(jn.text), -1, false, jn);
      hp.parse_joint_body(root, 0);
    } else if (k.text == "MOTION") {
      if (hp.joints.empty()) lex.fail(k, "MOTION before any ROOT");
      break;
    } else {
      lex.fail(k, "expected ROOT or MOTION, got '" + std::string(k.text.substr(0, 40)) + "'");
    }
  }
  // Frames: N
  Token ft = lex.expect("'Frames:'");
  if (ft.text == "Frames") {
    Token c = lex.expect("':'");
    if (c.text != ":") lex.fail(c, "expected 'Frames:'");
  } else if (ft.text != "Frames:") {
    lex.fail(ft, "expected 'Frames:', got '" + std::string(ft.text.substr(0, 40)) + "'");
  }
  Token nt = lex.expect("frame count");
  long long frames = -1;
  {
    auto r = std::from_chars(nt.text.data(), nt.text.data() + nt.text.size(), frames);
    if (r.ec != std::errc() || r.ptr != nt.text.data() + nt.text.size())
      lex.fail(nt, "frame count is not an integer: '" + std::string(nt.text.substr(0, 40)) + "'");
  }
  if (frames <= 0) lex.fail(nt, "zero frames (Frames: " + std::to_string(frames) + ")");
  Token f1 = lex.expect("'Frame Time:'");
  Token f2 = lex.expect("'Frame Time:'");
  if (f1.text != "Frame" || (f2.text != "Time:" && f2.text != "Time"))
    lex.fail(f1, "expected 'Frame Time:'");
  if (f2.text == "Time") {
    Token c = lex.expect("':'");
    if (c.text != ":") lex.fail(c, "expected 'Frame Time:'");
  }
  Token tt = lex.expect("frame time");
  double frame_time = 0;
  if (!Lexer::parse_double(tt.text, frame_time))
    lex.fail(tt, "frame time is not a number: '" + std::string(tt.text.substr(0, 40)) + "'");
  if (!(frame_time >= options.min_frame_time && frame_time <= options.max_frame_time)) {
    std::ostringstream s;
    s << "absurd frame time " << frame_time << " s (accepted: " << options.min_frame_time << " to "
      << options.max_frame_time << " s)";
    lex.fail(tt, s.str());
  }
  lex.finish_line();

  const std::size_t C = hp.channel_count;
  const std::size_t J = hp.joints.size();
  // Each frame line needs at least ~2 bytes per value: refuse counts the file cannot hold.
  if (static_cast<double>(frames) * std::max<std::size_t>(C, 1) > static_cast<double>(size) + 1.0)
    lex.fail(nt, "Frames: " + std::to_string(frames) + " cannot fit in a file of " +
                     std::to_string(size) + " bytes");
  std::vector<double> values(static_cast<std::size_t>(frames) * C);
  for (long long f = 0; f < frames; ++f) {
    std::string_view line;
    std::int64_t ln = -1, off = -1;
    if (!lex.next_line(line, ln, off))
      lex.fail_here("file ends after " + std::to_string(f) + " of " + std::to_string(frames) + " frames");
    std::size_t k = 0, i = 0;
    while (true) {
      while (i < line.size() && Lexer::is_space(line[i])) ++i;
      if (i >= line.size()) break;
      std::size_t s = i;
      while (i < line.size() && !Lexer::is_space(line[i])) ++i;
      std::string_view tok = line.substr(s, i - s);
      if (k >= C)
        throw FormatError(FileKind::Motion, name, off + static_cast<std::int64_t>(s), ln,
                          "frame " + std::to_string(f + 1) + " has more than the " + std::to_string(C) +
                              " values the channels need");
      double v;
      if (!Lexer::parse_double(tok, v))
        throw FormatError(FileKind::Motion, name, off + static_cast<std::int64_t>(s), ln,
                          "non-numeric value '" + std::string(tok.substr(0, 40)) + "' in frame " +
                              std::to_string(f + 1));
      values[static_cast<std::size_t>(f) * C + k++] = v;
    }
    if (k != C)
      throw FormatError(FileKind::Motion, name, off, ln,
                        "frame " + std::to_string(f + 1) + " has " + std::to_string(k) + " values, the channels need " +
                            std::to_string(C));
  }
  {
    std::string_view line;
    std::int64_t ln = -1, off = -1;
    if (lex.next_line(line, ln, off))
      throw FormatError(FileKind::Motion, name, off, ln,
                        "more frame lines than 'Frames: " + std::to_string(frames) + "'");
  }

  // Local poses in file units and axes.
  const std::size_t F = static_cast<std::size_t>(frames);
  Motion m;
  m.source = name;
  m.frames = frames;
  m.frame_time = frame_time;
  m.names.resize(J);
  m.parents.resize(J);
  m.is_end_site.resize(J);
  m.offsets.resize(J * 3);
  m.channels.resize(J);
  m.rotations.assign(F * J * 4, 0.0);
  m.translations.assign(F * J * 3, 0.0);
  const char* codes[6] = {"Xp", "Yp", "Zp", "Xr", "Yr", "Zr"};
  for (std::size_t j = 0; j < J; ++j) {
    const RawJoint& rj = hp.joints[j];
    m.names[j] = rj.name;
    m.parents[j] = rj.parent;
    m.is_end_site[j] = rj.end_site ? 1 : 0;
    for (int c : rj.channels) m.channels[j] += codes[c];
  }
  for (std::size_t f = 0; f < F; ++f) {
    const double* row = values.data() + f * C;
    for (std::size_t j = 0; j < J; ++j) {
      const RawJoint& rj = hp.joints[j];
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      Eigen::Vector3d tr = rj.offset;
      bool has_pos = false;
      Eigen::Vector3d pos = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < rj.channels.size(); ++k) {
        int c = rj.channels[k];
        double v = row[rj.first_channel + k];
        if (c < 3) {
          pos[c] = v;
          has_pos = true;
        } else {
          q = q * axis_rotation(c - 3, v);
        }
      }
      if (has_pos) tr = pos;  // position channels replace the OFFSET (as Blender's importer does)
      double* qo = &m.rotations[(f * J + j) * 4];
      qo[0] = q.w(); qo[1] = q.x(); qo[2] = q.y(); qo[3] = q.z();
      double* to = &m.translations[(f * J + j) * 3];
      to[0] = tr.x(); to[1] = tr.y(); to[2] = tr.z();
    }
  }

  // Up axis and unit guesses from the first frame's posed joints (file units).
  char up = 'y';
  std::string up_opt = options.up_axis;
  std::transform(up_opt.begin(), up_opt.end(), up_opt.begin(), ::tolower);
  double scale = options.metres_per_unit;
  if (up_opt == "auto" || (scale == 0.0 && options.units == "auto")) {
    std::vector<char> root_far(J, 0);
    for (std::size_t j = 0; j < J; ++j)
      if (m.parents[j] >= 0 && m.parents[m.parents[j]] < 0 && m.channels[j].find('p') != std::string::npos)
        root_far[m.parents[j]] = 1;
    std::vector<Eigen::Quaterniond> wq(J);
    std::vector<Eigen::Vector3d> wp(J);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (std::size_t j = 0; j < J; ++j) {
      const double* qo = &m.rotations[j * 4];
      const double* to = &m.translations[j * 3];
      Eigen::Quaterniond q(qo[0], qo[1], qo[2], qo[3]);
      Eigen::Vector3d tr(to[0], to[1], to[2]);
      int p = m.parents[j];
      if (p < 0) {
        wq[j] = q;
        wp[j] = tr;
      } else {
        wq[j] = wq[p] * q;
        wp[j] = wp[p] + wq[p] * tr;
      }
      // Roots are left out: some files keep the root at the origin while the figure
      // (a 6-channel child) walks far away from it.
      if (p >= 0 || !root_far[j]) {
        lo = lo.cwiseMin(wp[j]);
        hi = hi.cwiseMax(wp[j]);
      }
    }
    Eigen::Vector3d ext = hi - lo;
    if (up_opt == "auto") up = ext.z() > ext.y() ? 'z' : 'y';
    else up = up_opt[0];
    if (scale == 0.0 && options.units == "auto") {
      double height = up == 'z' ? ext.z() : ext.y();
      if (!(height > 0)) lex.fail_here("cannot guess the length unit: the figure has no height; pass units");
      const char* cands[5] = {"m", "cm", "mm", "inch", "cmu"};
      double best = std::numeric_limits<double>::infinity();
      for (const char* c : cands) {
        double err = std::abs(std::log(height * unit_metres(c) / (0.9 * options.stature_hint_m)));
        if (err < best) {
          best = err;
          scale = unit_metres(c);
        }
      }
    }
  } else {
    up = up_opt[0];
  }
  if (scale == 0.0) scale = unit_metres(options.units);
  m.metres_per_unit = scale;
  m.up_axis = up;

  // Convert to Z up, metres: Y-up files as Blender's importer (forward -Z): (x, y, z) -> (x, -z, y).
  Eigen::Quaterniond conv = up == 'y' ? Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()))
                                      : Eigen::Quaterniond::Identity();
  Eigen::Matrix3d R = conv.toRotationMatrix();
  for (std::size_t j = 0; j < J; ++j) {
    Eigen::Vector3d o = scale * (R * hp.joints[j].offset);
    for (int k = 0; k < 3; ++k) m.offsets[j * 3 + k] = o[k];
  }
  if (up == 'y') {
    Eigen::Quaterniond ci = conv.conjugate();
    for (std::size_t i = 0; i < F * J; ++i) {
      double* qo = &m.rotations[i * 4];
      Eigen::Quaterniond q = conv * Eigen::Quaterniond(qo[0], qo[1], qo[2], qo[3]) * ci;
      qo[0] = q.w(); qo[1] = q.x(); qo[2] = q.y(); qo[3] = q.z();
    }
  }
  for (std::size_t i = 0; i < F * J; ++i) {
    double* to = &m.translations[i * 3];
    Eigen::Vector3d v = scale * (R * Eigen::Vector3d(to[0], to[1], to[2]));
    to[0] = v.x(); to[1] = v.y(); to[2] = v.z();
  }
  return m;
}

Motion read_bvh(const std::string& path, const BvhReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw FileError(path, "cannot read the file");
  std::string text = ss.str();
  return parse_bvh(text.data(), text.size(), path, options);
}

void validate_motion(const Motion& m) {
  const std::size_t J = m.names.size();
  const std::size_t F = static_cast<std::size_t>(std::max<std::int64_t>(m.frames, 0));
  if (J == 0) throw ParameterError("motion", "has no joints");
  if (m.frames <= 0) throw ParameterError("motion", "has no frames");
  if (m.parents.size() != J || m.offsets.size() != J * 3 || m.is_end_site.size() != J ||
      m.channels.size() != J || m.rotations.size() != F * J * 4 || m.translations.size() != F * J * 3)
    throw ParameterError("motion", "array sizes do not match joints x frames");
  for (std::size_t j = 0; j < J; ++j)
    if (m.parents[j] >= static_cast<std::int32_t>(j) || m.parents[j] < -1)
      throw ParameterError("motion", "parent of joint " + std::to_string(j) + " is not before it (depth-first order)");
  if (!(m.frame_time > 0 && std::isfinite(m.frame_time)))
    throw ParameterError("motion", "frame_time must be > 0");
  for (double v : m.rotations)
    if (!std::isfinite(v)) throw ParameterError("motion", "non-finite rotation");
  for (double v : m.translations)
    if (!std::isfinite(v)) throw ParameterError("motion", "non-finite translation");
}

}  // namespace asiswalk::body
