// Scan readers: every format on small files with known content, bad input,
// and the real files in ../shared/data/scans.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <unistd.h>

#include "asiswalk/io/read_scan.hpp"
#include "asiswalk/io/scan_detail.hpp"
#include "scan_builders.hpp"
#include "test_support.hpp"

using namespace asiswalk;
using asiswalk::io::ReadScanOptions;
using asiswalk::io::ScanFormat;
using asiswalk::test::Bytes;
namespace fs = std::filesystem;

namespace {

cloud::PointCloud mem(const std::string& data, const std::string& name,
                      const ReadScanOptions& o = {}) {
  return io::read_scan_memory(data.data(), data.size(), name, ScanFormat::Unknown, o);
}

// The FormatError a read throws (fails the test when none is thrown).
FormatError format_error_of(const std::string& data, const std::string& name) {
  try {
    mem(data, name);
  } catch (const FormatError& e) {
    return e;
  }
  FAIL("no FormatError for " << name);
  throw;  // unreachable
}

// A per-process scratch folder, removed when the tests end.
struct TempDir {
  fs::path path = fs::temp_directory_path() / ("asiswalk_io_test_" + std::to_string(::getpid()));
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

fs::path temp_dir() {
  static TempDir dir;
  fs::create_directories(dir.path);
  return dir.path;
}

std::string write_file(const std::string& name, const std::string& data) {
  auto p = temp_dir() / name;
  std::ofstream(p, std::ios::binary) << data;
  return p.string();
}

std::string ply_header(const std::string& format, const std::string& body) {
  return "ply\nformat " + format + " 1.0\ncomment test\n" + body + "end_header\n";
}

}  // namespace

TEST_CASE("PLY binary little endian: positions, normals, colours, intensity; faces skipped") {
  std::string h = ply_header("binary_little_endian",
                             "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "property float nx\nproperty float ny\nproperty float nz\n"
                             "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                             "property ushort extra\nproperty float scalar_Intensity\n"
                             "element face 1\nproperty list uchar int vertex_indices\n");
  Bytes b;
  b.text(h);
  for (int i = 0; i < 3; ++i) {
    b.put<float>(1.5f * i).put<float>(-2.0f * i).put<float>(0.25f * i);
    b.put<float>(0).put<float>(0).put<float>(1);
    b.put<std::uint8_t>(10 * i).put<std::uint8_t>(20 * i).put<std::uint8_t>(30 * i);
    b.put<std::uint16_t>(999).put<float>(100.0f + i);
  }
  b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  auto c = mem(b.s, "a.ply");
  REQUIRE(c.size() == 3);
  CHECK(c.positions[3] == 1.5f);
  CHECK(c.positions[7] == -4.0f);
  CHECK(c.positions[8] == 0.5f);
  REQUIRE(c.normals.size() == 9);
  CHECK(c.normals[5] == 1.0f);
  REQUIRE(c.colors.size() == 9);
  CHECK(int(c.colors[6]) == 20);
  CHECK(int(c.colors[8]) == 60);
  REQUIRE(c.intensity.size() == 3);
  CHECK(c.intensity[2] == 102.0f);
  CHECK(c.classification.empty());
  CHECK(c.units == "m");
  CHECK(c.origin == std::array<double, 3>{0, 0, 0});
}

TEST_CASE("PLY binary big endian with doubles, ushort colours and an element before the vertices") {
  std::string h = ply_header("binary_big_endian",
                             "element face 2\nproperty list uchar int vertex_indices\n"
                             "element vertex 2\nproperty double x\nproperty double y\nproperty double z\n"
                             "property ushort r\nproperty ushort g\nproperty ushort b\n"
                             "element camera 1\nproperty float view_px\n");
  Bytes b;
  b.text(h);
  b.put<std::uint8_t>(3).put<std::int32_t>(0, true).put<std::int32_t>(1, true).put<std::int32_t>(1, true);
  b.put<std::uint8_t>(1).put<std::int32_t>(0, true);
  b.put<double>(512345.678, true).put<double>(5403000.25, true).put<double>(300.5, true);
  b.put<std::uint16_t>(65535, true).put<std::uint16_t>(256, true).put<std::uint16_t>(0, true);
  b.put<double>(512346.0, true).put<double>(5403001.0, true).put<double>(301.0, true);
  b.put<std::uint16_t>(0, true).put<std::uint16_t>(0, true).put<std::uint16_t>(512, true);
  b.put<float>(7.0f, true);
  auto c = mem(b.s, "be.ply");
  REQUIRE(c.size() == 2);
  CHECK(c.origin == std::array<double, 3>{512346, 5403000, 0});
  CHECK(std::fabs(c.positions[0] + 0.322) < 1e-4);
  CHECK(std::fabs(c.positions[1] - 0.25) < 1e-6);
  CHECK(c.positions[2] == 300.5f);
  CHECK(int(c.colors[0]) == 255);
  CHECK(int(c.colors[1]) == 1);
  CHECK(int(c.colors[5]) == 2);
}

TEST_CASE("PLY: every numeric property type, binary and ascii") {
  const char* names[] = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double",
                         "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  for (const char* t : names) {
    CAPTURE(t);
    std::string tn(t);
    std::string props = "element vertex 1\nproperty " + tn + " x\nproperty " + tn +
                        " y\nproperty " + tn + " z\n";
    auto a = mem(ply_header("ascii", props) + "1 2 3\n", "t.ply");
    REQUIRE(a.size() == 1);
    CHECK(a.positions == std::vector<float>{1, 2, 3});
    Bytes b;
    b.text(ply_header("binary_little_endian", props));
    for (int v = 1; v <= 3; ++v) {
      if (tn == "char" || tn == "int8") b.put<std::int8_t>(v);
      else if (tn == "uchar" || tn == "uint8") b.put<std::uint8_t>(v);
      else if (tn == "short" || tn == "int16") b.put<std::int16_t>(v);
      else if (tn == "ushort" || tn == "uint16") b.put<std::uint16_t>(v);
      else if (tn == "int" || tn == "int32") b.put<std::int32_t>(v);
      else if (tn == "uint" || tn == "uint32") b.put<std::uint32_t>(v);
      else if (tn == "float" || tn == "float32") b.put<float>(v);
      else b.put<double>(v);
    }
    auto c = mem(b.s, "t.ply");
    REQUIRE(c.size() == 1);
    CHECK(c.positions == std::vector<float>{1, 2, 3});
  }
}

TEST_CASE("PLY ascii: a list property inside the vertex element, float colours, CRLF lines") {
  std::string s = "ply\r\nformat ascii 1.0\r\nelement vertex 2\r\nproperty float x\r\n"
                  "property list uchar int ids\r\nproperty float y\r\nproperty float z\r\n"
                  "property float red\r\nproperty float green\r\nproperty float blue\r\n"
                  "end_header\r\n1 2 7 8 2 3 1.0 0.5 0\r\n4 0 5 6 0 0 0\r\n";
  auto c = mem(s, "l.ply");
  REQUIRE(c.size() == 2);
  CHECK(c.positions == std::vector<float>{1, 2, 3, 4, 5, 6});
  CHECK(c.colors == std::vector<std::uint8_t>{255, 128, 0, 0, 0, 0});
}

TEST_CASE("PCD ascii, binary and binary_compressed give the same cloud; rgb, normals, intensity, viewpoint") {
  const std::string header_fields =
      "VERSION 0.7\nFIELDS x y z rgb normal_x normal_y normal_z intensity\nSIZE 4 4 4 4 4 4 4 4\n"
      "TYPE F F F F F F F F\nCOUNT 1 1 1 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\n"
      "VIEWPOINT 10 20 30 1 0 0 0\nPOINTS 3\n";
  float xyz[3][3] = {{1, 2, 3}, {-1, 0.5f, 2}, {0, 0, std::numeric_limits<float>::quiet_NaN()}};
  std::uint32_t rgb[3] = {0x00FF8001u, 0x00010203u, 0x00000000u};
  // ascii (rgb written as the float with the same bits, as PCL does)
  std::string ascii = "# .PCD v0.7 - Point Cloud Data file format\n" + header_fields + "DATA ascii\n";
  char line[256];
  for (int i = 0; i < 3; ++i) {
    float f;
    std::memcpy(&f, &rgb[i], 4);
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g 0 0 1 %d\n", xyz[i][0], xyz[i][1],
                  xyz[i][2], f, 50 + i);
    ascii += line;
  }
  Bytes aos, soa;
  for (int i = 0; i < 3; ++i) {
    aos.put(xyz[i][0]).put(xyz[i][1]).put(xyz[i][2]).put(rgb[i]);
    aos.put<float>(0).put<float>(0).put<float>(1).put<float>(50.0f + i);
  }
  for (int f = 0; f < 8; ++f)
    for (int i = 0; i < 3; ++i) soa.s.append(aos.s, i * 32 + f * 4, 4);
  Bytes binary, compressed;
  binary.text(header_fields + "DATA binary\n").text(aos.s);
  std::string lz = asiswalk::test::lzf_literals(soa.s);
  compressed.text(header_fields + "DATA binary_compressed\n")
      .put<std::uint32_t>(static_cast<std::uint32_t>(lz.size()))
      .put<std::uint32_t>(static_cast<std::uint32_t>(soa.s.size()))
      .text(lz);
  for (const auto& [data, label] : {std::pair{ascii, "ascii"}, std::pair{binary.s, "binary"},
                                    std::pair{compressed.s, "binary_compressed"}}) {
    CAPTURE(label);
    auto c = mem(data, "p.pcd");
    REQUIRE(c.size() == 2);
    CHECK(c.dropped_nonfinite == 1);
    CHECK(c.positions == std::vector<float>{1, 2, 3, -1, 0.5f, 2});
    CHECK(c.colors == std::vector<std::uint8_t>{255, 128, 1, 1, 2, 3});
    CHECK(c.normals[2] == 1.0f);
    CHECK(c.intensity == std::vector<float>{50, 51});
    CHECK(c.viewpoints == std::vector<double>{10, 20, 30});
  }
}

TEST_CASE("LZF decoder: literal runs and overlapping back references") {
  // "abcabcabcab": literal "abc", then a reference of length 8 at distance 3.
  const std::uint8_t in[] = {2, 'a', 'b', 'c', (6 << 5) | 0, 2};
  std::uint8_t out[11];
  REQUIRE(io::detail::lzf_decompress(in, sizeof in, out, sizeof out));
  CHECK(std::string(reinterpret_cast<char*>(out), 11) == "abcabcabcab");
  // Long reference (length field 7 + extra byte): 'x' then 20 more 'x'.
  const std::uint8_t in2[] = {0, 'x', (7 << 5) | 0, 11, 0};
  std::uint8_t out2[21];
  REQUIRE(io::detail::lzf_decompress(in2, sizeof in2, out2, sizeof out2));
  CHECK(std::string(reinterpret_cast<char*>(out2), 21) == std::string(21, 'x'));
  // A reference before the start, and output size mismatch, are rejected.
  const std::uint8_t bad[] = {(1 << 5) | 0, 5};
  CHECK_FALSE(io::detail::lzf_decompress(bad, sizeof bad, out, 3));
  CHECK_FALSE(io::detail::lzf_decompress(in, sizeof in, out, 10));
}

TEST_CASE("Text: XYZ, CSV with a header, PTS with count lines and intensity/RGB columns") {
  auto xyz = mem("1 2 3\n4 5 6\n", "a.xyz");
  CHECK(xyz.positions == std::vector<float>{1, 2, 3, 4, 5, 6});
  CHECK(xyz.colors.empty());
  auto csv = mem("Z,X,Y,Intensity\n3,1,2,7\n6,4,5,8\n", "a.csv");
  CHECK(csv.positions == std::vector<float>{1, 2, 3, 4, 5, 6});
  CHECK(csv.intensity == std::vector<float>{7, 8});
  auto pts = mem("2\n1 2 3 -100 255 0 10\n4 5 6 200 1 2 3\n1\n7 8 9 0 9 9 9\n", "a.pts");
  REQUIRE(pts.size() == 3);
  CHECK(pts.intensity == std::vector<float>{-100, 200, 0});
  CHECK(pts.colors == std::vector<std::uint8_t>{255, 0, 10, 1, 2, 3, 9, 9, 9});
  auto rgb = mem("# comment\n1;2;3;10;20;30\n", "a.txt");
  CHECK(rgb.colors == std::vector<std::uint8_t>{10, 20, 30});
  auto nrm = mem("1 2 3 0 0.6 0.8\n", "a.txt");
  CHECK(nrm.normals == std::vector<float>{0, 0.6f, 0.8f});
}

TEST_CASE("LAS: point formats 0-10, scale/offset, intensity, classification, RGB") {
  std::vector<test::LasPoint> pts = {{1000.5, 2000.25, 10.0, 100, 2, 65535, 32768, 0},
                                     {1001.0, 2001.0, 11.5, 200, 6, 256, 512, 1024}};
  for (int fmt = 0; fmt <= 10; ++fmt) {
    CAPTURE(fmt);
    int minor = fmt >= 6 ? 4 : 2;
    auto c = mem(test::make_las(minor, fmt, pts), "a.las");
    REQUIRE(c.size() == 2);
    CHECK(c.origin == std::array<double, 3>{1001, 2000, 0});
    CHECK(std::fabs(c.positions[0] + 0.5) < 1e-6);
    CHECK(std::fabs(c.positions[4] - 1.0) < 1e-6);
    CHECK(std::fabs(c.positions[5] - 11.5) < 1e-6);
    CHECK(c.intensity == std::vector<float>{100, 200});
    CHECK(c.classification == std::vector<std::uint8_t>{2, 6});
    bool rgb = fmt == 2 || fmt == 3 || fmt == 5 || fmt == 7 || fmt == 8 || fmt == 10;
    if (rgb) CHECK(c.colors == std::vector<std::uint8_t>{255, 128, 0, 1, 2, 4});
    else CHECK(c.colors.empty());
  }
}

TEST_CASE("LAS units: GeoTIFF key 3076 and WKT, overridden by the user") {
  std::vector<test::LasPoint> pts = {{1000, 2000, 100, 0, 0, 0, 0, 0}};
  auto ft = mem(test::make_las(2, 0, pts, 9002), "f.las");
  CHECK(ft.units == "ft");
  CHECK(std::fabs(ft.origin[0] + ft.positions[0] - 304.8) < 1e-4);
  CHECK(std::fabs(ft.positions[2] - 30.48) < 1e-4);
  auto us = mem(test::make_las(4, 6, pts, 0, "PROJCS[\"x\",UNIT[\"US survey foot\",0.304800609601219]]"),
                "u.las");
  CHECK(us.units == "us-ft");
  CHECK(std::fabs(us.positions[2] - 100 * 1200.0 / 3937.0) < 1e-4);
  ReadScanOptions metres;
  metres.units = io::Units::Metres;
  auto m = mem(test::make_las(2, 0, pts, 9002), "f.las", metres);
  CHECK(m.units == "m");
  CHECK(m.positions[2] == 100.0f);
  CHECK(mem(test::make_las(2, 0, pts, 9001), "m.las").units == "m");
}

TEST_CASE("Local origin: UTM coordinates stay within 1 mm; a given origin is used as is") {
  std::string s;
  char line[128];
  for (int i = 0; i < 1000; ++i) {
    std::snprintf(line, sizeof line, "%.4f %.4f %.4f\n", 512700.0 + i * 0.1234, 5403500.0 + i * 0.3217,
                  300.0 + i * 0.0011);
    s += line;
  }
  auto c = mem(s, "utm.xyz");
  REQUIRE(c.size() == 1000);
  CHECK(c.origin == std::array<double, 3>{512700, 5403500, 0});
  double worst = 0;
  for (int i = 0; i < 1000; ++i) {
    double x = 512700.0 + i * 0.1234, y = 5403500.0 + i * 0.3217, z = 300.0 + i * 0.0011;
    worst = std::max({worst, std::fabs(c.positions[3 * i] + c.origin[0] - x),
                      std::fabs(c.positions[3 * i + 1] + c.origin[1] - y),
                      std::fabs(c.positions[3 * i + 2] + c.origin[2] - z)});
  }
  CHECK(worst < 1e-3);
  ReadScanOptions o;
  o.origin = std::array<double, 3>{512000, 5400000, 100};
  auto g = mem(s, "utm.xyz", o);
  CHECK(g.origin == *o.origin);
  CHECK(std::fabs(g.positions[0] - 700.0) < 1e-3);
}

TEST_CASE("Several files merge with one origin; attributes kept only when all files have them") {
  auto a = write_file("m1.xyz", "1000.5 2000 3 10 20 30\n");
  auto b = write_file("m2.ply", ply_header("ascii", "element vertex 1\nproperty double x\nproperty double y\n"
                                                    "property double z\nproperty uchar red\nproperty uchar green\n"
                                                    "property uchar blue\n") + "1010 2010 4 1 2 3\n");
  auto c = write_file("m3.xyz", "1020 2020 5\n");
  auto two = io::read_scan({a, b});
  REQUIRE(two.size() == 2);
  CHECK(two.origin == std::array<double, 3>{1001, 2000, 0});
  CHECK(two.positions[3] == 9.0f);
  CHECK(two.colors == std::vector<std::uint8_t>{10, 20, 30, 1, 2, 3});
  CHECK(two.sources == std::vector<std::string>{a, b});
  auto three = io::read_scan({a, b, c});
  CHECK(three.size() == 3);
  CHECK(three.colors.empty());
}

TEST_CASE("NaN/inf coordinates are dropped and counted, not an error") {
  auto c = mem("1 2 3\nnan 0 0\n4 inf 6\n-inf 1 1\n7 8 9\n", "n.xyz");
  CHECK(c.size() == 2);
  CHECK(c.dropped_nonfinite == 3);
  CHECK(c.positions == std::vector<float>{1, 2, 3, 7, 8, 9});
  auto err = format_error_of("nan nan nan\n", "n.xyz");
  CHECK(err.problem().find("non-finite") != std::string::npos);
}

TEST_CASE("Bad input: each case names the file, where, and the problem") {
  std::string vertex3 = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  SUBCASE("truncated binary data") {
    Bytes b;
    b.text(ply_header("binary_little_endian", vertex3)).put<float>(1).put<float>(2);
    auto e = format_error_of(b.s, "t.ply");
    CHECK(e.path() == "t.ply");
    CHECK(e.offset() > 0);
    CHECK(e.problem().find("truncated") != std::string::npos);
  }
  SUBCASE("truncated header") {
    auto e = format_error_of("ply\nformat ascii 1.0\nelement vertex 3\n", "h.ply");
    CHECK(e.problem().find("end_header") != std::string::npos);
  }
  SUBCASE("wrong magic") {
    auto e = format_error_of("plx\nformat ascii 1.0\n", "w.ply");
    CHECK(e.offset() == 0);
    CHECK(e.problem().find("magic") != std::string::npos);
    CHECK(format_error_of("LASX" + std::string(300, '\0'), "w.las").problem().find("magic") !=
          std::string::npos);
  }
  SUBCASE("header/count mismatch") {
    auto e = format_error_of(ply_header("ascii", vertex3) + "1 2 3\n4 5 6\n", "c.ply");
    CHECK(e.line() == 10);
    CHECK(e.problem().find("header says 3") != std::string::npos);
    auto p = format_error_of("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\n"
                             "POINTS 4\nDATA ascii\n1 2 3\n", "c.pcd");
    CHECK(p.problem().find("mismatch") != std::string::npos);
    auto l = format_error_of(test::make_las(2, 0, {{1, 2, 3, 0, 0, 0, 0, 0}}).substr(0, 240), "c.las");
    CHECK(l.problem().find("header says 1 points") != std::string::npos);
    // Found by fuzz_las: a point-data offset beyond the end of the file.
    std::string far = test::make_las(2, 0, {{1, 2, 3, 0, 0, 0, 0, 0}}, 9002);
    std::uint32_t beyond = 1u << 30;
    std::memcpy(&far[96], &beyond, 4);
    CHECK(format_error_of(far, "o.las").problem().find("beyond the end") != std::string::npos);
    auto t = format_error_of("3\n1 2 3\n", "c.pts");
    CHECK(t.problem().find("PTS count") != std::string::npos);
  }
  SUBCASE("short property list") {
    auto e = format_error_of(ply_header("ascii", vertex3) + "1 2 3\n4 5\n7 8 9\n", "s.ply");
    CHECK(e.line() == 10);
    CHECK(e.problem().find("short property list") != std::string::npos);
    auto v = format_error_of(ply_header("ascii", "element vertex 1\nproperty float x\nproperty float y\n") + "1 2\n",
                             "v.ply");
    CHECK(v.problem().find("x, y and z") != std::string::npos);
    CHECK(format_error_of("1 2 3\n4 5\n", "s.xyz").line() == 2);
  }
  SUBCASE("non-numeric value in ascii") {
    auto e = format_error_of(ply_header("ascii", vertex3) + "1 2 3\n4 five 6\n7 8 9\n", "n.ply");
    CHECK(e.line() == 10);
    CHECK(e.problem().find("not a number: \"five\"") != std::string::npos);
    CHECK(format_error_of("1 2 3\n4 5 x6\n", "n.xyz").line() == 2);
  }
  SUBCASE("empty cloud") {
    auto e = format_error_of(ply_header("binary_little_endian",
                                        "element vertex 0\nproperty float x\nproperty float y\nproperty float z\n"),
                             "e.ply");
    CHECK(e.problem().find("empty cloud") != std::string::npos);
    CHECK(format_error_of("", "e.xyz").problem().find("empty") != std::string::npos);
    CHECK(format_error_of(test::make_las(2, 3, {}), "e.las").problem().find("empty") != std::string::npos);
  }
  SUBCASE("unknown extension, LAZ and E57") {
    auto e = format_error_of("hello", "scan.foo");
    CHECK(e.problem().find("unknown scan format") != std::string::npos);
    std::string laz = test::make_las(2, 3, {{1, 2, 3, 0, 0, 0, 0, 0}});
    laz[104] = static_cast<char>(3 | 0x80);
    CHECK(format_error_of(laz, "x.laz").problem().find("laspy") != std::string::npos);
    CHECK(format_error_of("ASTM-E57 junk", "x.e57").problem().find("pye57") != std::string::npos);
  }
}

TEST_CASE("Missing and unreadable paths are FileErrors naming the path") {
  CHECK_THROWS_AS(io::read_scan({"/nonexistent/scan.ply"}), FileError);
  auto dir = (temp_dir() / "adir.ply").string();
  fs::create_directories(dir);
  try {
    io::read_scan({dir});
    FAIL("no error");
  } catch (const FileError& e) {
    CHECK(e.path() == dir);
    CHECK(std::string(e.what()).find("directory") != std::string::npos);
  }
  CHECK_THROWS_AS(io::read_scan({}), ParameterError);
  CHECK_THROWS_AS(io::parse_units("yards"), ParameterError);
}

TEST_CASE("Progress reaches 1 and a false return cancels") {
  std::string s;
  for (int i = 0; i < 200000; ++i) s += "1 2 3\n";
  auto path = write_file("prog.xyz", s);
  double last = -1;
  Progress p([&](double f, const std::string&) {
    CHECK(f >= last);
    last = f;
    return true;
  });
  io::read_scan({path}, {}, &p);
  CHECK(last == 1.0);
  Progress stop([](double, const std::string&) { return false; });
  CHECK_THROWS_AS(io::read_scan({path}, {}, &stop), Cancelled);
}

TEST_CASE("A small read buffer gives the same cloud as the default one (chunk boundaries)") {
  Bytes b;
  const int n = 50000;
  b.text(ply_header("binary_little_endian", "element vertex " + std::to_string(n) +
                                              "\nproperty float x\nproperty float y\nproperty float z\n"
                                              "property uchar red\nproperty uchar green\nproperty uchar blue\n"));
  for (int i = 0; i < n; ++i)
    b.put<float>(i * 0.5f).put<float>(1).put<float>(-i * 0.25f)
        .put<std::uint8_t>(i & 255).put<std::uint8_t>(1).put<std::uint8_t>(2);
  auto path = write_file("chunks.ply", b.s);
  ReadScanOptions small;
  small.chunk_bytes = 64 << 10;
  auto a = io::read_scan({path}, small);
  auto c = io::read_scan({path});
  REQUIRE(a.size() == static_cast<std::size_t>(n));
  CHECK(a.positions == c.positions);
  CHECK(a.colors == c.colors);
  CHECK(a.positions[3 * (n - 1)] == (n - 1) * 0.5f);
}

// ------------------------------------------------------------------ real files

namespace {

// LAS header min/max (x, y, z) from the file's own bytes.
void las_header_bounds(const std::string& path, double mn[3], double mx[3]) {
  std::ifstream f(path, std::ios::binary);
  char h[227];
  f.read(h, sizeof h);
  for (int k = 0; k < 3; ++k) {
    std::memcpy(&mx[k], h + 179 + 16 * k, 8);
    std::memcpy(&mn[k], h + 187 + 16 * k, 8);
  }
}

}  // namespace

TEST_CASE("Real scans in ../shared/data/scans: counts and ranges") {
  auto dir = test::shared_data_dir();
  if (dir.empty()) {
    MESSAGE("../shared/data absent: skipped");
    return;
  }
  dir /= "scans";
  auto pcd = io::read_scan({(dir / "room_scan1.pcd").string()});
  CHECK(pcd.size() == 112586);
  CHECK(pcd.dropped_nonfinite == 0);
  auto ply = io::read_scan({(dir / "room_scan1_written_by_pcl.ply").string()});
  CHECK(ply.size() == 112586);
  CHECK(ply.positions == pcd.positions);  // same scan, PCL's LZF PCD and its PLY
  CHECK(io::read_scan({(dir / "samp11-utm.pcd").string()}).size() == 38010);
  auto ground = io::read_scan({(dir / "samp11-utm-ground.pcd").string()});
  CHECK(ground.size() == 21786);
  CHECK(ground.origin[1] > 5e6);

  for (const char* name : {"autzen_trim.las", "1.2-with-color.las"}) {
    CAPTURE(name);
    std::string path = (dir / name).string();
    ReadScanOptions file_units;
    file_units.units = io::Units::Metres;  // compare in the file's own numbers
    auto c = io::read_scan({path}, file_units);
    double mn[3], mx[3];
    las_header_bounds(path, mn, mx);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (std::size_t i = 0; i < c.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        double v = c.positions[3 * i + k] + c.origin[k];
        lo[k] = std::min(lo[k], v), hi[k] = std::max(hi[k], v);
      }
    for (int k = 0; k < 3; ++k) {
      CHECK(std::fabs(lo[k] - mn[k]) < 0.006);
      CHECK(std::fabs(hi[k] - mx[k]) < 0.006);
    }
    CHECK(c.colors.size() == 3 * c.size());
  }
  auto autzen = io::read_scan({(dir / "autzen_trim.las").string()});
  CHECK(autzen.size() == 110000);
  CHECK(autzen.units == "ft");  // ProjLinearUnitsGeoKey = 9002 and WKT UNIT["foot",0.3048]
  CHECK(io::read_scan({(dir / "1.2-with-color.las").string()}).size() == 1065);
  try {
    io::read_scan({(dir / "autzen_trim.laz").string()});
    FAIL("LAZ read in C++");
  } catch (const FormatError& e) {
    CHECK(e.problem().find("laspy") != std::string::npos);
  }
}
