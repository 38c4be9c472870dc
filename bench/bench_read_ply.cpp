// Reading a large binary PLY: asiswalk::io::read_scan against PCL's
// pcl::io::loadPLYFile on the same file in the same run.
//
//   bench_read_ply [--points N] [--dir DIR] [--repeat R] [--extras] [--keep]
//
// Writes an N-point (default 40 M) binary little-endian PLY with float x, y, z
// (--extras: plus uchar red/green/blue and float intensity) into DIR (default
// $TMPDIR or /tmp; never the repository), reads it once to warm the page cache,
// then times each reader R times (default 3) and prints the best and median
// MB/s and points/s. The file is deleted afterwards unless --keep.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/resource.h>

#include "asiswalk/io/read_scan.hpp"

#ifdef ASISWALK_HAVE_PCL
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#endif

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

void write_ply(const std::string& path, std::size_t n, bool extras) {
  std::ofstream f(path, std::ios::binary);
  f << "ply\nformat binary_little_endian 1.0\ncomment asiswalk bench_read_ply\n"
    << "element vertex " << n << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (extras)
    f << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float intensity\n";
  f << "end_header\n";
  const std::size_t stride = extras ? 19 : 12;
  std::vector<char> buf(stride * 1000000);
  std::uint32_t seed = 12345;
  for (std::size_t done = 0; done < n;) {
    std::size_t m = std::min<std::size_t>(1000000, n - done);
    for (std::size_t i = 0; i < m; ++i) {
      char* p = buf.data() + i * stride;
      std::size_t k = done + i;
      // A 100 m x 100 m x 3 m room-sized box, deterministic.
      seed = seed * 1664525u + 1013904223u;
      float xyz[3] = {static_cast<float>(k % 10000) * 0.01f, static_cast<float>(k / 10000 % 10000) * 0.01f,
                      static_cast<float>(seed >> 8) / 16777216.0f * 3.0f};
      std::memcpy(p, xyz, 12);
      if (extras) {
        p[12] = static_cast<char>(seed);
        p[13] = static_cast<char>(seed >> 8);
        p[14] = static_cast<char>(seed >> 16);
        float in = static_cast<float>(k % 4096);
        std::memcpy(p + 15, &in, 4);
      }
    }
    f.write(buf.data(), static_cast<std::streamsize>(m * stride));
    done += m;
  }
}

void warm(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::vector<char> buf(8 << 20);
  while (f.read(buf.data(), static_cast<std::streamsize>(buf.size())) || f.gcount() > 0) {
  }
}

// Process CPU time (user + system): on a shared machine wall time also counts
// the time other jobs hold the cores, so both are printed.
double cpu_seconds() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return r.ru_utime.tv_sec + r.ru_utime.tv_usec * 1e-6 + r.ru_stime.tv_sec + r.ru_stime.tv_usec * 1e-6;
}

struct Stats {
  double best, median, best_cpu;
};

template <class F>
Stats time_runs(int repeat, F&& run) {
  std::vector<double> t, c;
  for (int r = 0; r < repeat; ++r) {
    double c0 = cpu_seconds();
    auto t0 = Clock::now();
    run();
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    c.push_back(cpu_seconds() - c0);
  }
  std::sort(t.begin(), t.end());
  std::sort(c.begin(), c.end());
  return {t.front(), t[t.size() / 2], c.front()};
}

void print(const char* who, Stats s, double bytes, double points) {
  std::printf("%-24s wall best %7.3f s %7.1f MB/s %6.1f Mpt/s | median %7.3f s %7.1f MB/s"
              " | cpu best %7.3f s %7.1f MB/s %6.1f Mpt/s\n",
              who, s.best, bytes / s.best / 1e6, points / s.best / 1e6, s.median,
              bytes / s.median / 1e6, s.best_cpu, bytes / s.best_cpu / 1e6,
              points / s.best_cpu / 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 40000000;
  int repeat = 3;
  bool extras = false, keep = false;
  const char* tmp = std::getenv("TMPDIR");
  fs::path dir = tmp && *tmp ? tmp : "/tmp";
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--points" && i + 1 < argc) n = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--dir" && i + 1 < argc) dir = argv[++i];
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--extras") extras = true;
    else if (a == "--keep") keep = true;
    else {
      std::fprintf(stderr, "usage: %s [--points N] [--dir DIR] [--repeat R] [--extras] [--keep]\n", argv[0]);
      return 2;
    }
  }
  const std::string path =
      (dir / ("asiswalk_bench_" + std::to_string(n) + (extras ? "_extras" : "") + ".ply")).string();
  if (!fs::exists(path)) {
    auto t0 = Clock::now();
    write_ply(path, n, extras);
    std::printf("wrote %s in %.1f s\n", path.c_str(),
                std::chrono::duration<double>(Clock::now() - t0).count());
  }
  const double bytes = static_cast<double>(fs::file_size(path));
  std::printf("file: %s, %zu points, %.1f MB (x,y,z float%s), page cache warm, %d runs each\n",
              path.c_str(), n, bytes / 1e6, extras ? " + rgb uchar + intensity float" : "", repeat);
  warm(path);

  std::size_t got = 0;
  auto ours = time_runs(repeat, [&] {
    auto c = asiswalk::io::read_scan({path});
    got = c.size();
  });
  if (got != n) {
    std::fprintf(stderr, "asiswalk read %zu points, expected %zu\n", got, n);
    return 1;
  }
  print("asiswalk::io::read_scan", ours, bytes, static_cast<double>(n));
#ifdef ASISWALK_HAVE_PCL
  auto pcl_stats = time_runs(repeat, [&] {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    if (pcl::io::loadPLYFile(path, cloud) < 0) {
      std::fprintf(stderr, "PCL failed to read %s\n", path.c_str());
      std::exit(1);
    }
    got = cloud.size();
  });
  if (got != n) std::fprintf(stderr, "PCL read %zu points, expected %zu\n", got, n);
  print("pcl::io::loadPLYFile", pcl_stats, bytes, static_cast<double>(n));
  std::printf("speed-up over PCL: %.1fx wall, %.1fx cpu\n", pcl_stats.best / ours.best,
              pcl_stats.best_cpu / ours.best_cpu);
#else
  std::printf("PCL not found at configure time: no peer figure\n");
#endif
  if (!keep) fs::remove(path);
  return 0;
}
