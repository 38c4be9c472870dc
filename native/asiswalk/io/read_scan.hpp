#pragma once
// Reading laser scans: PLY, PCD v0.7, XYZ/PTS/TXT/CSV and LAS 1.0-1.4 into one
// cloud::PointCloud. Several files (registered scans of one site) merge into
// one cloud with a common local origin. Coordinates are read in double, scaled
// to metres and shifted by the origin before float32 storage.
//
// LAZ and E57 are read by the Python layer (laspy/pye57); here they raise a
// FormatError that says so.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "asiswalk/cloud/point_cloud.hpp"
#include "asiswalk/progress.hpp"

namespace asiswalk::io {

enum class Units {
  Auto,     // what the file says (LAS GeoTIFF keys / WKT), else metres
  Metres,
  Feet,     // international foot, 0.3048 m
  USFeet,   // US survey foot, 1200/3937 m
};

// "auto", "m", "ft", "us-ft" (ParameterError otherwise); and back.
Units parse_units(const std::string& text);
const char* units_name(Units units);
double metres_per_unit(Units units);  // Auto -> 1

enum class ScanFormat { Unknown, Ply, Pcd, Text, Las, Laz, E57 };
const char* format_name(ScanFormat format);

// The format of a file from its first bytes (magic), else its extension.
// Throws FormatError on a known extension with the wrong magic, or an unknown one.
ScanFormat detect_format(const std::string& path, const char* head, std::size_t head_size);

struct ReadScanOptions {
  Units units = Units::Auto;                      // input unit; Auto = from the file, else metres
  std::optional<std::array<double, 3>> origin;    // world metres; none = first finite point of
                                                  // the first file, each axis rounded to whole
                                                  // metres (0 where |value| < 1000 m)
  std::size_t chunk_bytes = 128u << 10;           // read buffer, bytes (>= 64 KiB): small
                                                  // enough to stay in L2 between read()
                                                  // and decoding (128 KiB measured 2x
                                                  // faster than 4 MiB, BENCHMARKS.md)
};

// Reads and merges `paths` (at least one). Attributes (normals, colours,
// intensity, classification) are kept when every file has them. Points with
// a non-finite coordinate are dropped and counted.
// Throws FileError (missing/unreadable path), FormatError (malformed file),
// ParameterError, Cancelled.
cloud::PointCloud read_scan(const std::vector<std::string>& paths,
                            const ReadScanOptions& options = {}, Progress* progress = nullptr);

// The same for a file already in memory (tests, fuzzing); `name` is used in
// errors and for detection by extension when `format` is Unknown.
cloud::PointCloud read_scan_memory(const void* data, std::size_t size, const std::string& name,
                                   ScanFormat format = ScanFormat::Unknown,
                                   const ReadScanOptions& options = {},
                                   Progress* progress = nullptr);

}  // namespace asiswalk::io
