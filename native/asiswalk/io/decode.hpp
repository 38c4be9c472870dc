#pragma once
// Column decoding for fixed-layout binary records (PLY, PCD, LAS): a flat list
// of (offset, type, target) per layout, and one tight loop per property and
// chunk — the switch on the type runs once per chunk, not per point.
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <cstring>
#include <string>
#include <vector>

#include "asiswalk/io/scan_detail.hpp"

namespace asiswalk::io::detail {

enum class PType : std::uint8_t { I8, U8, I16, U16, I32, U32, I64, U64, F32, F64 };

inline std::size_t type_size(PType t) {
  switch (t) {
    case PType::I8: case PType::U8: return 1;
    case PType::I16: case PType::U16: return 2;
    case PType::I32: case PType::U32: case PType::F32: return 4;
    default: return 8;
  }
}

// Where a property's value goes in a Chunk.
enum class Target : std::uint8_t {
  X, Y, Z, NX, NY, NZ, R, G, B, Intensity, Classification,
  PackedRgb,  // PCD "rgb"/"rgba": 4 bytes holding 0x00RRGGBB (as float or uint)
  Rgb16R, Rgb16G, Rgb16B,  // LAS: 16-bit colour, shift decided per file
};

struct Column {
  std::size_t offset;  // bytes from the record start
  PType type;
  Target target;
};

constexpr bool kHostLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

template <class T, bool Swap>
inline T load(const char* p) {
  T v;
  if constexpr (!Swap || sizeof(T) == 1) {
    std::memcpy(&v, p, sizeof(T));
  } else if constexpr (sizeof(T) == 2) {
    std::uint16_t u;
    std::memcpy(&u, p, 2);
    u = __builtin_bswap16(u);
    std::memcpy(&v, &u, 2);
  } else if constexpr (sizeof(T) == 4) {
    std::uint32_t u;
    std::memcpy(&u, p, 4);
    u = __builtin_bswap32(u);
    std::memcpy(&v, &u, 4);
  } else {
    std::uint64_t u;
    std::memcpy(&u, p, 8);
    u = __builtin_bswap64(u);
    std::memcpy(&v, &u, 8);
  }
  return v;
}

template <class T>
inline std::uint8_t to_color(T v) {
  if constexpr (std::is_floating_point_v<T>) return color_from_unit(static_cast<double>(v));
  else if constexpr (std::is_same_v<T, std::uint16_t>) return static_cast<std::uint8_t>(v >> 8);
  else return color_clamp(static_cast<double>(v));
}

// Decodes n records of `stride` bytes starting at base for one column.
// rgb16_shift: LAS colour, 8 to keep the high byte, 0 when the file stores 0-255.
template <class T, bool Swap>
void decode_column_t(const char* base, std::size_t stride, std::size_t n, const Column& col,
                     Chunk& c, int rgb16_shift) {
  const char* p = base + col.offset;
  switch (col.target) {
    case Target::X: case Target::Y: case Target::Z: {
      double* d = c.xyz.data() + (static_cast<int>(col.target) - static_cast<int>(Target::X));
      for (std::size_t i = 0; i < n; ++i) d[3 * i] = static_cast<double>(load<T, Swap>(p + i * stride));
      break;
    }
    case Target::NX: case Target::NY: case Target::NZ: {
      float* d = c.normals.data() + (static_cast<int>(col.target) - static_cast<int>(Target::NX));
      for (std::size_t i = 0; i < n; ++i) d[3 * i] = static_cast<float>(load<T, Swap>(p + i * stride));
      break;
    }
    case Target::R: case Target::G: case Target::B: {
      std::uint8_t* d = c.colors.data() + (static_cast<int>(col.target) - static_cast<int>(Target::R));
      for (std::size_t i = 0; i < n; ++i) d[3 * i] = to_color(load<T, Swap>(p + i * stride));
      break;
    }
    case Target::Intensity: {
      float* d = c.intensity.data();
      for (std::size_t i = 0; i < n; ++i) d[i] = static_cast<float>(load<T, Swap>(p + i * stride));
      break;
    }
    case Target::Classification: {
      std::uint8_t* d = c.classification.data();
      for (std::size_t i = 0; i < n; ++i) d[i] = color_clamp(static_cast<double>(load<T, Swap>(p + i * stride)));
      break;
    }
    case Target::PackedRgb: {
      std::uint8_t* d = c.colors.data();
      for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t u = load<std::uint32_t, Swap>(p + i * stride);
        d[3 * i] = static_cast<std::uint8_t>(u >> 16);
        d[3 * i + 1] = static_cast<std::uint8_t>(u >> 8);
        d[3 * i + 2] = static_cast<std::uint8_t>(u);
      }
      break;
    }
    case Target::Rgb16R: case Target::Rgb16G: case Target::Rgb16B: {
      std::uint8_t* d = c.colors.data() + (static_cast<int>(col.target) - static_cast<int>(Target::Rgb16R));
      for (std::size_t i = 0; i < n; ++i) {
        unsigned v = static_cast<unsigned>(load<std::uint16_t, Swap>(p + i * stride)) >> rgb16_shift;
        d[3 * i] = static_cast<std::uint8_t>(v > 255 ? 255 : v);
      }
      break;
    }
  }
}

template <bool Swap>
void decode_column_s(const char* base, std::size_t stride, std::size_t n, const Column& col,
                     Chunk& c, int rgb16_shift) {
  switch (col.type) {
    case PType::I8: decode_column_t<std::int8_t, Swap>(base, stride, n, col, c, rgb16_shift); break;
    case PType::U8: decode_column_t<std::uint8_t, Swap>(base, stride, n, col, c, rgb16_shift); break;
    case PType::I16: decode_column_t<std::int16_t, Swap>(base, stride, n, col, c, rgb16_shift); break;
    case PType::U16: decode_column_t<std::uint16_t, Swap>(base, stride, n, col, c, rgb16_shift); break;
    case PType::I32: decode_column_t<std::int32_t, Swap>(base, stride, n, col, c, rgb16_shift); break;
    case PType::U32: decode_column_t<std::uint32_t, Swap>(base, stride, n, col, c, rgb16_shift); break;
    case PType::I64: decode_column_t<std::int64_t, Swap>(base, stride, n, col, c, rgb16_shift); break;
    case PType::U64: decode_column_t<std::uint64_t, Swap>(base, stride, n, col, c, rgb16_shift); break;
    case PType::F32: decode_column_t<float, Swap>(base, stride, n, col, c, rgb16_shift); break;
    case PType::F64: decode_column_t<double, Swap>(base, stride, n, col, c, rgb16_shift); break;
  }
}

inline void decode_columns(const char* base, std::size_t stride, std::size_t n,
                           const std::vector<Column>& cols, bool swap, Chunk& c,
                           int rgb16_shift = 8) {
  for (const auto& col : cols) {
    if (swap) decode_column_s<true>(base, stride, n, col, c, rgb16_shift);
    else decode_column_s<false>(base, stride, n, col, c, rgb16_shift);
  }
}

// Decodes one value of type t at p (for the row-by-row paths).
inline double load_value(const char* p, PType t, bool swap) {
  switch (t) {
#define ASISWALK_LOAD(E, T) \
  case PType::E: return static_cast<double>(swap ? load<T, true>(p) : load<T, false>(p));
    ASISWALK_LOAD(I8, std::int8_t)
    ASISWALK_LOAD(U8, std::uint8_t)
    ASISWALK_LOAD(I16, std::int16_t)
    ASISWALK_LOAD(U16, std::uint16_t)
    ASISWALK_LOAD(I32, std::int32_t)
    ASISWALK_LOAD(U32, std::uint32_t)
    ASISWALK_LOAD(I64, std::int64_t)
    ASISWALK_LOAD(U64, std::uint64_t)
    ASISWALK_LOAD(F32, float)
    ASISWALK_LOAD(F64, double)
#undef ASISWALK_LOAD
  }
  return 0;
}

// Stores one already-converted value (row-by-row paths: ascii, PLY with lists).
// `is_float_type` picks the colour convention (0..1 floats vs 0..255 ints),
// `is_u16` the 16-bit colour convention.
inline void store_value(Chunk& c, std::size_t i, Target t, double v, PType type) {
  switch (t) {
    case Target::X: case Target::Y: case Target::Z:
      c.xyz[3 * i + (static_cast<int>(t) - static_cast<int>(Target::X))] = v; break;
    case Target::NX: case Target::NY: case Target::NZ:
      c.normals[3 * i + (static_cast<int>(t) - static_cast<int>(Target::NX))] = static_cast<float>(v); break;
    case Target::R: case Target::G: case Target::B: {
      std::uint8_t u = (type == PType::F32 || type == PType::F64) ? color_from_unit(v)
                       : type == PType::U16 ? color_clamp(std::floor(v / 256.0))
                                            : color_clamp(v);
      c.colors[3 * i + (static_cast<int>(t) - static_cast<int>(Target::R))] = u;
      break;
    }
    case Target::Intensity: c.intensity[i] = static_cast<float>(v); break;
    case Target::Classification: c.classification[i] = color_clamp(v); break;
    case Target::PackedRgb: {
      std::uint32_t u;
      if (type == PType::F32) {
        float f = static_cast<float>(v);
        std::memcpy(&u, &f, 4);
      } else {
        u = (v >= 0 && v <= 4294967295.0) ? static_cast<std::uint32_t>(v) : 0u;
      }
      c.colors[3 * i] = static_cast<std::uint8_t>(u >> 16);
      c.colors[3 * i + 1] = static_cast<std::uint8_t>(u >> 8);
      c.colors[3 * i + 2] = static_cast<std::uint8_t>(u);
      break;
    }
    default: break;
  }
}

}  // namespace asiswalk::io::detail
