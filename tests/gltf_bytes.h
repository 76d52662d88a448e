// tests/gltf_bytes.h: building glTF buffers inside tests.
//
//   std::vector<unsigned char> b;
//   test_support::append<float>(b, {0, 0, 0, 1, 0, 0});          // raw little-endian values
//   const std::string uri = test_support::data_uri(b);          // "data:application/octet-stream;base64,..."
#pragma once

#include <cstring>
#include <initializer_list>
#include <string>
#include <vector>

namespace test_support {

inline std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned v = (bytes[i] << 16) | ((i + 1 < bytes.size() ? bytes[i + 1] : 0) << 8) | (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[v & 63] : '=';
  }
  return out;
}

inline std::string data_uri(const std::vector<unsigned char>& bytes) { return "data:application/octet-stream;base64," + base64(bytes); }

// Appends `values` as their raw bytes (T = float, std::uint16_t, ...).
template <typename T>
void append(std::vector<unsigned char>& b, std::initializer_list<T> values) {
  for (T v : values) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    b.insert(b.end(), raw, raw + sizeof(T));
  }
}

}  // namespace test_support
