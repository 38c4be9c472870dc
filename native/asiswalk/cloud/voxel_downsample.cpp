#include "asiswalk/cloud/voxel_downsample.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>
#include <thread>

#include "asiswalk/cloud/parallel_for.hpp"
#include "asiswalk/error.hpp"

namespace asiswalk::cloud {

namespace {

constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
constexpr int kBits = 21;  // per axis: 2^21 cells (63 km at 3 cm)

inline std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  return x ^ (x >> 33);
}

// Open addressing, linear probing; grows at half load.
class VoxelTable {
 public:
  struct Slot {
    double sum[3];
    std::uint32_t count;
    std::uint32_t first;
  };
  VoxelTable() { rehash(1u << 12); }

  Slot& at(std::uint64_t key, std::uint32_t index) {
    if (2 * (size_ + 1) > keys_.size()) rehash(keys_.size() * 2);
    std::size_t mask = keys_.size() - 1, i = mix(key) & mask;
    while (keys_[i] != kEmpty && keys_[i] != key) i = (i + 1) & mask;
    if (keys_[i] == kEmpty) {
      keys_[i] = key;
      slots_[i] = Slot{{0, 0, 0}, 0, index};
      ++size_;
    }
    return slots_[i];
  }
  std::size_t size() const { return size_; }
  template <class F>
  void for_each(F&& f) const {
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (keys_[i] != kEmpty) f(keys_[i], slots_[i]);
  }
  std::size_t bytes() const { return keys_.size() * (sizeof(std::uint64_t) + sizeof(Slot)); }

 private:
  void rehash(std::size_t cap) {
    std::vector<std::uint64_t> old_keys(cap, kEmpty);
    std::vector<Slot> old_slots(cap);
    old_keys.swap(keys_);
    old_slots.swap(slots_);
    size_ = 0;
    std::size_t mask = cap - 1;
    for (std::size_t j = 0; j < old_keys.size(); ++j) {
      if (old_keys[j] == kEmpty) continue;
      std::size_t i = mix(old_keys[j]) & mask;
      while (keys_[i] != kEmpty) i = (i + 1) & mask;
      keys_[i] = old_keys[j];
      slots_[i] = old_slots[j];
      ++size_;
    }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

}  // namespace

VoxelDownsampleResult voxel_downsample(const float* points, std::size_t n,
                                       const VoxelDownsampleOptions& options,
                                       const std::int32_t* attribute, Progress* progress) {
  const double size = options.voxel_size;
  if (!(size > 0) || !std::isfinite(size))
    throw ParameterError("options.voxel_size", "must be a finite number > 0 metres, got " +
                                                   std::to_string(size));
  if (n > 0 && !points) throw ParameterError("points", "null data");
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw ParameterError("points", "more than 2^32 points");
  VoxelDownsampleResult res;
  if (n == 0) return res;

  // Pass 1: bounds of the finite points (in parallel, fixed chunks).
  const std::size_t chunk = 1 << 20;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  std::vector<double> lo(chunks * 3, std::numeric_limits<double>::infinity());
  std::vector<double> hi(chunks * 3, -std::numeric_limits<double>::infinity());
  std::vector<std::size_t> bad(chunks, 0);
  parallel_for(chunks, 1, options.threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c) {
      for (std::size_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) {
        const float* p = points + 3 * i;
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) {
          ++bad[c];
          continue;
        }
        for (int k = 0; k < 3; ++k) {
          lo[c * 3 + k] = std::min(lo[c * 3 + k], double(p[k]));
          hi[c * 3 + k] = std::max(hi[c * 3 + k], double(p[k]));
        }
      }
    }
  });
  double blo[3], bhi[3];
  for (int k = 0; k < 3; ++k) {
    blo[k] = std::numeric_limits<double>::infinity();
    bhi[k] = -blo[k];
    for (std::size_t c = 0; c < chunks; ++c) {
      blo[k] = std::min(blo[k], lo[c * 3 + k]);
      bhi[k] = std::max(bhi[k], hi[c * 3 + k]);
    }
  }
  res.dropped_nonfinite = std::accumulate(bad.begin(), bad.end(), std::size_t{0});
  if (res.dropped_nonfinite == n) return res;
  for (int k = 0; k < 3; ++k) {
    res.origin[k] = blo[k];
    if ((bhi[k] - blo[k]) / size >= double(1 << kBits) - 1)
      throw ParameterError("options.voxel_size",
                           std::to_string(size) + " m is too small for the cloud's extent (" +
                               std::to_string(bhi[k] - blo[k]) + " m > 2^21 cells)");
  }
  report(progress, 0.1, "downsample");

  // Pass 2: thread t accumulates the voxels of hash partition t, in input order.
  const int T = std::max(1, std::min(resolve_threads(options.threads), 64));
  std::vector<VoxelTable> tables(T);
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const double inv = 1.0 / size;
  auto work = [&](int t) {
    try {
      VoxelTable& table = tables[t];
      std::uint64_t last_key = kEmpty;
      VoxelTable::Slot* last = nullptr;
      for (std::size_t i = 0; i < n; ++i) {
        if ((i & 0xFFFF) == 0) {
          if (stop.load(std::memory_order_relaxed)) return;
          if (t == 0 && progress) report(progress, 0.1 + 0.8 * double(i) / n, "downsample");
        }
        const float* p = points + 3 * i;
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) continue;
        std::uint64_t kx = std::uint64_t((p[0] - blo[0]) * inv);
        std::uint64_t ky = std::uint64_t((p[1] - blo[1]) * inv);
        std::uint64_t kz = std::uint64_t((p[2] - blo[2]) * inv);
        std::uint64_t key = (kx << (2 * kBits)) | (ky << kBits) | kz;
        if (key != last_key) {  // scans are coherent: neighbours often share a voxel
          last_key = key;
          last = (T > 1 && int(mix(key ^ 0x5bd1e995u) % T) != t)
                     ? nullptr  // another thread's voxel
                     : &table.at(key, static_cast<std::uint32_t>(i));
        }
        if (!last) continue;
        last->sum[0] += p[0];
        last->sum[1] += p[1];
        last->sum[2] += p[2];
        ++last->count;
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  {
    std::vector<std::thread> pool;
    for (int t = 1; t < T; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
  }
  if (error) std::rethrow_exception(error);

  // Gather and sort the occupied keys.
  struct Entry {
    std::uint64_t key;
    const VoxelTable::Slot* slot;
  };
  std::size_t m = 0;
  for (auto& tb : tables) m += tb.size();
  std::vector<Entry> entries;
  entries.reserve(m);
  for (auto& tb : tables) tb.for_each([&](std::uint64_t k, const VoxelTable::Slot& s) {
    entries.push_back({k, &s});
  });
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.key < b.key; });
  res.positions.resize(m * 3);
  res.count.resize(m);
  if (attribute) res.attribute.resize(m);
  for (std::size_t j = 0; j < m; ++j) {
    const auto& s = *entries[j].slot;
    for (int k = 0; k < 3; ++k) res.positions[3 * j + k] = static_cast<float>(s.sum[k] / s.count);
    res.count[j] = static_cast<std::int32_t>(s.count);
    if (attribute) res.attribute[j] = attribute[s.first];
  }
  report(progress, 1.0, "downsample");
  return res;
}

}  // namespace asiswalk::cloud
