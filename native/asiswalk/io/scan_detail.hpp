#pragma once
// Internals shared by the scan readers (not part of the public API):
// ByteSource streams a file or a memory block through one buffer; PointSink
// takes decoded chunks, converts units, drops non-finite points and applies
// the local origin. Readers decode a whole chunk per call, so there is no
// per-point indirection anywhere.
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "asiswalk/cloud/point_cloud.hpp"
#include "asiswalk/error.hpp"
#include "asiswalk/io/read_scan.hpp"
#include "asiswalk/progress.hpp"

namespace asiswalk::io::detail {

[[noreturn]] inline void format_error(const std::string& name, std::int64_t offset,
                                      std::int64_t line, const std::string& problem) {
  throw FormatError(FileKind::Scan, name, offset, line, problem);
}

class ByteSource {
 public:
  // Throws FileError when the path is missing, a directory or unreadable.
  static ByteSource open_file(const std::string& path, std::size_t buffer_bytes);
  static ByteSource from_memory(const void* data, std::size_t size, std::string name,
                                std::size_t buffer_bytes);
  ByteSource(ByteSource&& other) noexcept;
  ByteSource& operator=(ByteSource&&) = delete;
  ~ByteSource();

  const std::string& name() const { return name_; }
  std::uint64_t size() const { return size_; }
  std::uint64_t offset() const { return window_offset_ + pos_; }   // of data()
  std::uint64_t remaining() const { return size_ - offset(); }
  std::int64_t line() const { return line_; }                     // lines returned so far
  std::size_t buffer_bytes() const { return buffer_bytes_; }

  // Makes up to n bytes contiguous at data(); returns how many (< n only at end of data).
  std::size_t fill(std::size_t n);
  const char* data() const { return base_ + pos_; }
  void consume(std::size_t n) { pos_ += n; }
  void seek(std::uint64_t offset);
  // Next line without '\n' / '\r\n'; false at end of data. The view lives
  // until the next call. Throws FormatError on a line longer than 1 MiB.
  bool read_line(std::string_view& line);

  [[noreturn]] void fail(const std::string& problem) const {
    format_error(name_, static_cast<std::int64_t>(offset()), -1, problem);
  }
  [[noreturn]] void fail_line(const std::string& problem) const {
    format_error(name_, -1, line_, problem);
  }

 private:
  ByteSource() = default;
  std::string name_;
  int fd_ = -1;                    // file mode when >= 0
  std::vector<char> buffer_;       // file mode
  const char* base_ = nullptr;     // buffer_.data() or the memory block
  std::size_t pos_ = 0, end_ = 0;  // current and end of valid bytes in base_
  std::uint64_t window_offset_ = 0;  // file offset of base_[0]
  std::uint64_t size_ = 0;
  std::size_t buffer_bytes_ = 128u << 10;
  std::int64_t line_ = 0;
};

// What a file provides besides positions.
struct FileFields {
  bool normals = false, colors = false, intensity = false, classification = false;
};

// Points decoded per pass in the binary readers: the Chunk (~250 KB) stays in
// L2 between decoding and commit; the read buffer itself is larger (chunk_bytes).
constexpr std::size_t kBlockPoints = 8192;

// One decoded chunk, filled by a reader then handed to PointSink::commit.
struct Chunk {
  std::vector<double> xyz;          // n by 3, file units
  std::vector<float> normals;       // n by 3
  std::vector<std::uint8_t> colors; // n by 3
  std::vector<float> intensity;     // n
  std::vector<std::uint8_t> classification;  // n
};

class PointSink {
 public:
  PointSink(cloud::PointCloud& cloud, const ReadScanOptions& options, Progress* progress,
            std::uint64_t total_bytes);

  // Starts a file. file_units: what the file says (Auto when it says nothing).
  void begin_file(const std::string& name, const FileFields& fields, Units file_units,
                  std::uint64_t count_hint);
  // Buffers for up to n points of the current file.
  Chunk& chunk(std::size_t n);
  // Takes the first n points of chunk(); `bytes_done` is this file's progress.
  void commit(std::size_t n, std::uint64_t bytes_done);
  // A scanner position in file units (world frame of the file).
  void add_viewpoint(double x, double y, double z);
  void end_file(std::uint64_t file_bytes);
  // Sets cloud.units; call once after all files.
  void finish();

  const FileFields& fields() const { return file_fields_; }
  std::size_t chunk_points() const { return chunk_points_; }
  void report(double fraction_of_file);

 private:
  cloud::PointCloud& cloud_;
  const ReadScanOptions& options_;
  Progress* progress_;
  std::uint64_t total_bytes_, bytes_before_ = 0;
  FileFields cloud_fields_, file_fields_;
  bool first_file_ = true, origin_set_ = false;
  double scale_ = 1;
  std::string file_name_;
  Chunk chunk_;
  std::size_t chunk_points_ = 65536;
  double last_reported_ = -1;
};

// One reader per format; each reads the whole (remaining) source into sink.
void read_ply(ByteSource& src, PointSink& sink, const ReadScanOptions& options);
void read_pcd(ByteSource& src, PointSink& sink, const ReadScanOptions& options);
void read_text(ByteSource& src, PointSink& sink, const ReadScanOptions& options);
void read_las(ByteSource& src, PointSink& sink, const ReadScanOptions& options);

// LZF (liblzf's format, used by PCD binary_compressed). Returns false on
// malformed input or when the output would not be exactly out_size bytes.
bool lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                    std::size_t out_size);

// Parses a number (decimal, exponent, nan, inf, optional leading '+').
bool parse_double(std::string_view token, double& value);

// Splits a text line into tokens at whitespace and/or commas (';' too).
// Returns the number of tokens written to out (up to max_tokens; more_tokens
// set when the line had more).
std::size_t split_tokens(std::string_view line, std::string_view* out, std::size_t max_tokens,
                         bool& more_tokens);

// Colour component conversions.
inline std::uint8_t color_from_unit(double v) {   // float colour 0..1
  if (!(v > 0)) return 0;
  if (v >= 1) return 255;
  return static_cast<std::uint8_t>(v * 255.0 + 0.5);
}
inline std::uint8_t color_clamp(double v) {       // integer colour 0..255
  if (!(v > 0)) return 0;
  if (v >= 255) return 255;
  return static_cast<std::uint8_t>(v + 0.5);
}

}  // namespace asiswalk::io::detail
