// read_scan: opening files, detecting formats, and the shared machinery
// (ByteSource, PointSink, number parsing) the format readers use.
#include "asiswalk/io/read_scan.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "asiswalk/io/scan_detail.hpp"

namespace asiswalk::io {

namespace fs = std::filesystem;
using detail::ByteSource;
using detail::PointSink;

Units parse_units(const std::string& text) {
  if (text == "auto") return Units::Auto;
  if (text == "m") return Units::Metres;
  if (text == "ft") return Units::Feet;
  if (text == "us-ft") return Units::USFeet;
  throw ParameterError("units", "expected \"auto\", \"m\", \"ft\" or \"us-ft\", got \"" + text + "\"");
}

const char* units_name(Units units) {
  switch (units) {
    case Units::Auto: return "auto";
    case Units::Metres: return "m";
    case Units::Feet: return "ft";
    case Units::USFeet: return "us-ft";
  }
  return "m";
}

double metres_per_unit(Units units) {
  switch (units) {
    case Units::Feet: return 0.3048;
    case Units::USFeet: return 1200.0 / 3937.0;
    default: return 1.0;
  }
}

const char* format_name(ScanFormat format) {
  switch (format) {
    case ScanFormat::Ply: return "PLY";
    case ScanFormat::Pcd: return "PCD";
    case ScanFormat::Text: return "text (XYZ/PTS/TXT/CSV)";
    case ScanFormat::Las: return "LAS";
    case ScanFormat::Laz: return "LAZ";
    case ScanFormat::E57: return "E57";
    default: return "unknown";
  }
}

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

ScanFormat format_from_extension(const std::string& ext) {
  if (ext == ".ply") return ScanFormat::Ply;
  if (ext == ".pcd") return ScanFormat::Pcd;
  if (ext == ".las") return ScanFormat::Las;
  if (ext == ".laz") return ScanFormat::Laz;
  if (ext == ".e57") return ScanFormat::E57;
  if (ext == ".xyz" || ext == ".pts" || ext == ".txt" || ext == ".csv" || ext == ".asc")
    return ScanFormat::Text;
  return ScanFormat::Unknown;
}

ScanFormat format_from_magic(const char* head, std::size_t n) {
  auto starts = [&](const char* s) {
    std::size_t len = std::strlen(s);
    return n >= len && std::memcmp(head, s, len) == 0;
  };
  if (starts("ply\n") || starts("ply\r\n")) return ScanFormat::Ply;
  if (starts("LASF")) {
    // Point data format id at byte 104; bit 7 (or 6) marks LASzip compression.
    if (n > 104 && (static_cast<unsigned char>(head[104]) & 0xC0)) return ScanFormat::Laz;
    return ScanFormat::Las;
  }
  if (starts("ASTM-E57")) return ScanFormat::E57;
  // PCD: comment lines, then VERSION (or FIELDS in older files).
  std::size_t i = 0;
  while (i < n && head[i] == '#') {
    while (i < n && head[i] != '\n') ++i;
    ++i;
  }
  if (i < n) {
    std::string_view rest(head + i, n - i);
    if (rest.substr(0, 8) == "VERSION " || rest.substr(0, 7) == "FIELDS ") return ScanFormat::Pcd;
  }
  return ScanFormat::Unknown;
}

}  // namespace

ScanFormat detect_format(const std::string& path, const char* head, std::size_t head_size) {
  std::string ext = lower_extension(path);
  ScanFormat by_ext = format_from_extension(ext);
  if (head_size == 0) detail::format_error(path, 0, -1, "empty file (0 bytes), no points");
  ScanFormat by_magic = format_from_magic(head, head_size);
  if (by_magic != ScanFormat::Unknown) return by_magic;
  switch (by_ext) {
    case ScanFormat::Text: return ScanFormat::Text;
    case ScanFormat::Ply:
      detail::format_error(path, 0, -1, "wrong magic: a PLY file starts with the line \"ply\"");
    case ScanFormat::Pcd:
      detail::format_error(path, 0, -1,
                           "wrong magic: a PCD file starts with a VERSION or FIELDS line");
    case ScanFormat::Las:
    case ScanFormat::Laz:
      detail::format_error(path, 0, -1, "wrong magic: a LAS/LAZ file starts with \"LASF\"");
    case ScanFormat::E57:
      detail::format_error(path, 0, -1, "wrong magic: an E57 file starts with \"ASTM-E57\"");
    default: break;
  }
  detail::format_error(path, -1, -1,
                       "unknown scan format (extension \"" + ext +
                           "\"): expected .ply, .pcd, .las, .laz, .e57, .xyz, .pts, .txt or .csv");
}

namespace detail {

// ---------------------------------------------------------------- ByteSource

ByteSource ByteSource::open_file(const std::string& path, std::size_t buffer_bytes) {
  std::error_code ec;
  auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw FileError(path, "no such file");
  if (fs::is_directory(st)) throw FileError(path, "is a directory, not a scan file");
  if (!fs::is_regular_file(st)) throw FileError(path, "not a regular file");
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw FileError(path, std::string("cannot open: ") + std::strerror(errno));
  struct stat sb {};
  if (::fstat(fd, &sb) != 0) {
    int e = errno;
    ::close(fd);
    throw FileError(path, std::string("cannot stat: ") + std::strerror(e));
  }
  ByteSource s;
  s.name_ = path;
  s.fd_ = fd;
  s.size_ = static_cast<std::uint64_t>(sb.st_size);
  s.buffer_bytes_ = std::max<std::size_t>(buffer_bytes, 64u << 10);
  s.buffer_.resize(s.buffer_bytes_);
  s.base_ = s.buffer_.data();
  return s;
}

ByteSource ByteSource::from_memory(const void* data, std::size_t size, std::string name,
                                   std::size_t buffer_bytes) {
  ByteSource s;
  s.buffer_bytes_ = std::max<std::size_t>(buffer_bytes, 64u << 10);
  s.name_ = std::move(name);
  s.base_ = static_cast<const char*>(data);
  s.size_ = size;
  s.end_ = size;
  return s;
}

ByteSource::ByteSource(ByteSource&& o) noexcept
    : name_(std::move(o.name_)), fd_(o.fd_), buffer_(std::move(o.buffer_)),
      base_(o.fd_ >= 0 ? buffer_.data() : o.base_), pos_(o.pos_), end_(o.end_),
      window_offset_(o.window_offset_), size_(o.size_), buffer_bytes_(o.buffer_bytes_),
      line_(o.line_) {
  o.fd_ = -1;
}

ByteSource::~ByteSource() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t ByteSource::fill(std::size_t n) {
  if (end_ - pos_ >= n) return n;
  if (fd_ < 0) return end_ - pos_;  // memory: all there is
  if (pos_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + pos_, end_ - pos_);
    window_offset_ += pos_;
    end_ -= pos_;
    pos_ = 0;
  }
  if (buffer_.size() < n) buffer_.resize(n);
  base_ = buffer_.data();
  while (end_ < n) {
    ssize_t got = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw FileError(name_, std::string("read failed: ") + std::strerror(errno));
    }
    if (got == 0) break;
    end_ += static_cast<std::size_t>(got);
  }
  return std::min(n, end_);
}

void ByteSource::seek(std::uint64_t off) {
  off = std::min(off, size_);
  if (off >= window_offset_ && off <= window_offset_ + end_) {
    pos_ = static_cast<std::size_t>(off - window_offset_);
    return;
  }
  if (fd_ < 0) return;  // memory: the window is everything
  if (::lseek(fd_, static_cast<off_t>(off), SEEK_SET) < 0)
    throw FileError(name_, std::string("seek failed: ") + std::strerror(errno));
  window_offset_ = off;
  pos_ = end_ = 0;
}

bool ByteSource::read_line(std::string_view& line) {
  constexpr std::size_t kMaxLine = 1u << 20;
  std::size_t scanned = 0;
  for (;;) {
    const char* start = base_ + pos_;
    std::size_t avail = end_ - pos_;
    const void* nl = avail > scanned ? std::memchr(start + scanned, '\n', avail - scanned) : nullptr;
    if (nl) {
      std::size_t len = static_cast<const char*>(nl) - start;
      std::size_t strip = (len > 0 && start[len - 1] == '\r') ? 1 : 0;
      line = std::string_view(start, len - strip);
      pos_ += len + 1;
      ++line_;
      return true;
    }
    scanned = avail;
    if (avail > kMaxLine) {
      ++line_;
      fail_line("line longer than 1 MiB (not a text line; binary data or a corrupt header?)");
    }
    std::size_t got = fill(avail + (64u << 10));
    if (got <= avail) {  // end of data
      if (avail == 0) return false;
      start = base_ + pos_;
      std::size_t strip = (start[avail - 1] == '\r') ? 1 : 0;
      line = std::string_view(start, avail - strip);
      pos_ += avail;
      ++line_;
      return true;
    }
  }
}

// ---------------------------------------------------------------- parsing

bool parse_double(std::string_view t, double& value) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  auto r = std::from_chars(first, last, value, std::chars_format::general);
  if (r.ec == std::errc() && r.ptr == last) return true;
  if (r.ec == std::errc::result_out_of_range && r.ptr == last) {
    std::string copy(t);
    value = std::strtod(copy.c_str(), nullptr);  // +-HUGE_VAL or a denormal/0
    return true;
  }
  return false;
}

std::size_t split_tokens(std::string_view line, std::string_view* out, std::size_t max_tokens,
                         bool& more) {
  auto is_sep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r'; };
  std::size_t n = 0, i = 0, len = line.size();
  more = false;
  while (i < len) {
    while (i < len && is_sep(line[i])) ++i;
    if (i >= len) break;
    std::size_t j = i;
    while (j < len && !is_sep(line[j])) ++j;
    if (n == max_tokens) {
      more = true;
      break;
    }
    out[n++] = line.substr(i, j - i);
    i = j;
  }
  return n;
}

// ---------------------------------------------------------------- PointSink

PointSink::PointSink(cloud::PointCloud& cloud, const ReadScanOptions& options, Progress* progress,
                     std::uint64_t total_bytes)
    : cloud_(cloud), options_(options), progress_(progress), total_bytes_(total_bytes) {
  if (options.origin) {
    cloud_.origin = *options.origin;
    for (double v : cloud_.origin)
      if (!std::isfinite(v)) throw ParameterError("origin", "must be finite");
    origin_set_ = true;
  }
}

void PointSink::begin_file(const std::string& name, const FileFields& fields, Units file_units,
                           std::uint64_t count_hint) {
  Units applied = options_.units != Units::Auto ? options_.units
                  : file_units != Units::Auto   ? file_units
                                                : Units::Metres;
  scale_ = metres_per_unit(applied);
  file_name_ = name;
  cloud_.sources.push_back(name);
  cloud_.source_units.push_back(units_name(applied));
  file_fields_ = fields;
  if (first_file_) {
    cloud_fields_ = fields;
    first_file_ = false;
  } else {
    // Keep an attribute only when every file has it.
    if (cloud_fields_.normals && !fields.normals) cloud_.normals = {}, cloud_fields_.normals = false;
    if (cloud_fields_.colors && !fields.colors) cloud_.colors = {}, cloud_fields_.colors = false;
    if (cloud_fields_.intensity && !fields.intensity)
      cloud_.intensity = {}, cloud_fields_.intensity = false;
    if (cloud_fields_.classification && !fields.classification)
      cloud_.classification = {}, cloud_fields_.classification = false;
  }
  std::size_t hint = static_cast<std::size_t>(std::min<std::uint64_t>(count_hint, 1u << 28));
  std::size_t n = cloud_.size() + hint;
  cloud_.positions.reserve(n * 3);
  if (cloud_fields_.normals) cloud_.normals.reserve(n * 3);
  if (cloud_fields_.colors) cloud_.colors.reserve(n * 3);
  if (cloud_fields_.intensity) cloud_.intensity.reserve(n);
  if (cloud_fields_.classification) cloud_.classification.reserve(n);
}

Chunk& PointSink::chunk(std::size_t n) {
  if (chunk_.xyz.size() < n * 3) {
    chunk_.xyz.resize(n * 3);
    chunk_.normals.resize(n * 3);
    chunk_.colors.resize(n * 3);
    chunk_.intensity.resize(n);
    chunk_.classification.resize(n);
  }
  return chunk_;
}

namespace {
double auto_origin(double v) { return std::fabs(v) < 1000.0 ? 0.0 : std::round(v); }

template <class T>
void append_kept(std::vector<T>& dst, const T* src, std::size_t n, std::size_t width,
                 const std::vector<std::uint8_t>* keep) {
  std::size_t old = dst.size();
  if (!keep) {
    dst.insert(dst.end(), src, src + n * width);
    return;
  }
  dst.resize(old + n * width);
  T* out = dst.data() + old;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i)
    if ((*keep)[i]) {
      for (std::size_t c = 0; c < width; ++c) out[k * width + c] = src[i * width + c];
      ++k;
    }
  dst.resize(old + k * width);
}
}  // namespace

void PointSink::commit(std::size_t n, std::uint64_t bytes_done) {
  if (n == 0) return;
  const double* xyz = chunk_.xyz.data();
  const double s = scale_;
  if (!origin_set_) {
    for (std::size_t i = 0; i < n; ++i) {
      double x = xyz[3 * i] * s, y = xyz[3 * i + 1] * s, z = xyz[3 * i + 2] * s;
      if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) {
        cloud_.origin = {auto_origin(x), auto_origin(y), auto_origin(z)};
        origin_set_ = true;
        break;
      }
    }
  }
  const double ox = cloud_.origin[0], oy = cloud_.origin[1], oz = cloud_.origin[2];
  std::size_t old = cloud_.positions.size();
  cloud_.positions.resize(old + 3 * n);
  float* out = cloud_.positions.data() + old;
  std::size_t k = 0;
  bool all_kept = true;
  for (std::size_t i = 0; i < n; ++i) {
    double x = xyz[3 * i] * s, y = xyz[3 * i + 1] * s, z = xyz[3 * i + 2] * s;
    bool ok = std::isfinite(x) & std::isfinite(y) & std::isfinite(z);
    out[3 * k] = static_cast<float>(x - ox);
    out[3 * k + 1] = static_cast<float>(y - oy);
    out[3 * k + 2] = static_cast<float>(z - oz);
    k += ok;
    all_kept &= ok;
  }
  cloud_.positions.resize(old + 3 * k);
  cloud_.dropped_nonfinite += static_cast<std::int64_t>(n - k);
  std::vector<std::uint8_t> keep;
  if (!all_kept) {
    keep.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      keep[i] = std::isfinite(xyz[3 * i] * s) && std::isfinite(xyz[3 * i + 1] * s) &&
                std::isfinite(xyz[3 * i + 2] * s);
  }
  const auto* kp = all_kept ? nullptr : &keep;
  if (cloud_fields_.normals) append_kept(cloud_.normals, chunk_.normals.data(), n, 3, kp);
  if (cloud_fields_.colors) append_kept(cloud_.colors, chunk_.colors.data(), n, 3, kp);
  if (cloud_fields_.intensity) append_kept(cloud_.intensity, chunk_.intensity.data(), n, 1, kp);
  if (cloud_fields_.classification)
    append_kept(cloud_.classification, chunk_.classification.data(), n, 1, kp);
  if (progress_ && total_bytes_ > 0) {
    double f = std::min(1.0, static_cast<double>(bytes_before_ + bytes_done) /
                                 static_cast<double>(total_bytes_));
    if (f >= last_reported_ + 0.005 || f == 1.0) {  // at most ~200 callbacks per read
      last_reported_ = f;
      progress_->report(f, "read " + fs::path(file_name_).filename().string());
    }
  }
}

void PointSink::add_viewpoint(double x, double y, double z) {
  cloud_.viewpoints.insert(cloud_.viewpoints.end(), {x * scale_, y * scale_, z * scale_});
}

void PointSink::report(double fraction_of_file) {}

void PointSink::end_file(std::uint64_t file_bytes) { bytes_before_ += file_bytes; }

void PointSink::finish() {
  cloud_.units = cloud_.source_units.empty() ? "m" : cloud_.source_units.front();
  for (const auto& u : cloud_.source_units)
    if (u != cloud_.units) cloud_.units = "mixed";
}

}  // namespace detail

// ---------------------------------------------------------------- entry points

namespace {

void read_one(ByteSource& src, ScanFormat format, PointSink& sink, const ReadScanOptions& options,
              cloud::PointCloud& cloud) {
  if (format == ScanFormat::Unknown) {
    std::size_t n = src.fill(512);
    format = detect_format(src.name(), src.data(), n);
  }
  std::size_t before_points = cloud.size();
  std::int64_t before_dropped = cloud.dropped_nonfinite;
  switch (format) {
    case ScanFormat::Ply: detail::read_ply(src, sink, options); break;
    case ScanFormat::Pcd: detail::read_pcd(src, sink, options); break;
    case ScanFormat::Text: detail::read_text(src, sink, options); break;
    case ScanFormat::Las: detail::read_las(src, sink, options); break;
    case ScanFormat::Laz:
      detail::format_error(src.name(), -1, -1,
                           "LAZ (compressed LAS) is read by asiswalk's Python layer with laspy and "
                           "lazrs; without them convert it to LAS (e.g. `pdal translate in.laz "
                           "out.las`)");
    case ScanFormat::E57:
      detail::format_error(src.name(), -1, -1,
                           "E57 is read by asiswalk's Python layer with pye57; without it convert "
                           "it to LAS, PLY or PCD (e.g. with CloudCompare)");
    default: detail::format_error(src.name(), -1, -1, "unknown scan format");
  }
  sink.end_file(src.size());
  if (cloud.size() == before_points) {
    std::int64_t dropped = cloud.dropped_nonfinite - before_dropped;
    if (dropped > 0)
      detail::format_error(src.name(), -1, -1,
                           "all " + std::to_string(dropped) +
                               " points have non-finite (NaN/inf) coordinates; no points left");
    detail::format_error(src.name(), -1, -1, "empty cloud: the file holds no points");
  }
}

}  // namespace

cloud::PointCloud read_scan(const std::vector<std::string>& paths, const ReadScanOptions& options,
                            Progress* progress) {
  if (paths.empty()) throw ParameterError("paths", "no scan file given");
  std::uint64_t total = 0;
  for (const auto& p : paths) {
    std::error_code ec;
    auto sz = fs::file_size(p, ec);
    if (!ec) total += sz;
  }
  cloud::PointCloud cloud;
  PointSink sink(cloud, options, progress, total);
  for (const auto& p : paths) {
    ByteSource src = ByteSource::open_file(p, options.chunk_bytes);
    read_one(src, ScanFormat::Unknown, sink, options, cloud);
  }
  sink.finish();
  report(progress, 1.0, "read");
  return cloud;
}

cloud::PointCloud read_scan_memory(const void* data, std::size_t size, const std::string& name,
                                   ScanFormat format, const ReadScanOptions& options,
                                   Progress* progress) {
  cloud::PointCloud cloud;
  PointSink sink(cloud, options, progress, size);
  ByteSource src = ByteSource::from_memory(data, size, name, options.chunk_bytes);
  if (format == ScanFormat::Unknown) {
    format = detect_format(name, static_cast<const char*>(data), std::min<std::size_t>(size, 512));
  }
  read_one(src, format, sink, options, cloud);
  sink.finish();
  return cloud;
}

}  // namespace asiswalk::io
