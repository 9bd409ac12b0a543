#pragma once
// The snapshot of a batch of live games is the plain bytes of its buffers, one after another;
// restoring checks that the sizes match (the same task and batch size) before copying anything.
#include <cstddef>
#include <cstring>
#include <initializer_list>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace rarl {

template <class T>
std::span<const std::byte> bytes_of(const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  return std::as_bytes(std::span<const T>(v));
}
template <class T>
std::span<std::byte> bytes_of(std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  return std::as_writable_bytes(std::span<T>(v));
}
template <class T>
std::span<const std::byte> value_bytes(const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  return std::as_bytes(std::span<const T, 1>(&v, 1));
}
template <class T>
std::span<std::byte> value_bytes(T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  return std::as_writable_bytes(std::span<T, 1>(&v, 1));
}

inline std::string save_parts(std::span<const std::span<const std::byte>> parts) {
  std::string out;
  for (const auto& p : parts) out.append(reinterpret_cast<const char*>(p.data()), p.size());
  return out;
}

inline void load_parts(std::string_view bytes, std::span<const std::span<std::byte>> parts) {
  size_t expected = 0;
  for (const auto& p : parts) expected += p.size();
  if (bytes.size() != expected) throw std::runtime_error("the saved games do not match this task and batch size");
  size_t pos = 0;
  for (const auto& p : parts) {
    if (!p.empty()) std::memcpy(p.data(), bytes.data() + pos, p.size());  // an empty part may have no address
    pos += p.size();
  }
}

inline std::string save_parts(std::initializer_list<std::span<const std::byte>> parts) {
  return save_parts(std::span(parts.begin(), parts.size()));
}
inline void load_parts(std::string_view bytes, std::initializer_list<std::span<std::byte>> parts) {
  load_parts(bytes, std::span(parts.begin(), parts.size()));
}

}  // namespace rarl
