// Plain data as bytes between ranks of one run (the same binary on every rank): scalars and enums
// as their object representation, so a long double crosses with every bit; strings, vectors,
// arrays, optionals and maps length-prefixed. A struct crosses by a `describe(archive, object)`
// found by argument-dependent lookup, which names its members once for both directions:
//
//   template <typename A> void describe(A& a, Point& p) { a(p.x, p.y, p.label); }
//
// Not a file format: nothing checks that both ends agree on a layout beyond the lengths.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace mfv::verify {

class WireWriter {
 public:
  template <typename... T>
  void operator()(const T&... values) {
    (put(values), ...);
  }
  const std::string& bytes() const { return out_; }
  std::string take() { return std::move(out_); }

 private:
  template <typename T>
  void put(const T& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      out_.append(reinterpret_cast<const char*>(&v), sizeof v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      put(static_cast<std::uint64_t>(v.size()));
      out_.append(v);
    } else {
      describe(*this, const_cast<T&>(v));
    }
  }
  template <typename T, typename A>
  void put(const std::vector<T, A>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const auto& e : v) put(e);
  }
  template <typename T, std::size_t N>
  void put(const std::array<T, N>& v) {
    for (const auto& e : v) put(e);
  }
  template <typename T>
  void put(const std::optional<T>& v) {
    put(v.has_value());
    if (v) put(*v);
  }
  template <typename K, typename V>
  void put(const std::map<K, V>& m) {
    put(static_cast<std::uint64_t>(m.size()));
    for (const auto& [k, v] : m) put(k), put(v);
  }

  std::string out_;
};

/// Reads what a WireWriter wrote, in the same order; std::length_error for bytes that end early.
class WireReader {
 public:
  explicit WireReader(std::string_view in) : in_(in) {}
  template <typename... T>
  void operator()(T&... values) {
    (get(values), ...);
  }
  bool done() const { return at_ == in_.size(); }

 private:
  void need(std::size_t n) const {
    if (in_.size() - at_ < n) throw std::length_error("wire: the bytes end inside a value");
  }
  std::size_t length() {
    std::uint64_t n = 0;
    get(n);
    if (n > in_.size() - at_) throw std::length_error("wire: a length beyond the bytes");
    return static_cast<std::size_t>(n);
  }
  template <typename T>
  void get(T& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      need(sizeof v);
      std::memcpy(&v, in_.data() + at_, sizeof v);
      at_ += sizeof v;
    } else if constexpr (std::is_same_v<T, std::string>) {
      const std::size_t n = length();
      v.assign(in_.substr(at_, n));
      at_ += n;
    } else {
      describe(*this, v);
    }
  }
  template <typename T, typename A>
  void get(std::vector<T, A>& v) {
    const std::size_t n = length();  // each element takes at least a byte
    v.resize(n);
    for (auto& e : v) get(e);
  }
  template <typename T, std::size_t N>
  void get(std::array<T, N>& v) {
    for (auto& e : v) get(e);
  }
  template <typename T>
  void get(std::optional<T>& v) {
    bool has = false;
    get(has);
    v.reset();
    if (has) get(v.emplace());
  }
  template <typename K, typename V>
  void get(std::map<K, V>& m) {
    const std::size_t n = length();
    m.clear();
    for (std::size_t i = 0; i < n; ++i) {
      K k{};
      V v{};
      get(k), get(v);
      m.emplace(std::move(k), std::move(v));
    }
  }

  std::string_view in_;
  std::size_t at_ = 0;
};

}  // namespace mfv::verify
