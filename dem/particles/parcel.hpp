#pragma once
/// @file parcel.hpp
/// @brief A byte buffer for sending trivially copyable values between ranks: put() appends,
/// a ParcelReader takes them back in the same order.

#include "base/error.hpp"

#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

namespace pulvis::dem {

struct Parcel {
  std::vector<char> bytes;

  template <class T> void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = bytes.size();
    bytes.resize(at + sizeof(T));
    std::memcpy(bytes.data() + at, &value, sizeof(T));
  }
  void clear() { bytes.clear(); }
};

class ParcelReader {
public:
  explicit ParcelReader(std::span<const char> bytes) : bytes_(bytes) {}
  template <class T> T take() {
    static_assert(std::is_trivially_copyable_v<T>);
    PULVIS_ASSERT(at_ + sizeof(T) <= bytes_.size(), "parcel read past its end");
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  [[nodiscard]] bool done() const { return at_ == bytes_.size(); }

private:
  std::span<const char> bytes_;
  std::size_t           at_ = 0;
};

} // namespace pulvis::dem
