// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace nbv {

// NumPy .npy (format 1.0) serialisation of little-endian C-order arrays, readable by
// numpy.load: the exchange format of --dump directories and of the offline store's members.
// Element type by descriptor: "<f4" float, "<f8" double, "<i4" int32, "<i8" int64, "|u1" uint8.
std::string NpyBytes(const std::string& descriptor,
                     const std::vector<int64_t>& shape,
                     const void* data,
                     size_t element_size);

template <typename T>
struct NpyDescriptor;
template <>
struct NpyDescriptor<float> {
  static constexpr const char* kValue = "<f4";
};
template <>
struct NpyDescriptor<double> {
  static constexpr const char* kValue = "<f8";
};
template <>
struct NpyDescriptor<int32_t> {
  static constexpr const char* kValue = "<i4";
};
template <>
struct NpyDescriptor<int64_t> {
  static constexpr const char* kValue = "<i8";
};
template <>
struct NpyDescriptor<uint64_t> {
  static constexpr const char* kValue = "<u8";
};
template <>
struct NpyDescriptor<uint8_t> {
  static constexpr const char* kValue = "|u1";
};

template <typename T>
std::string NpyBytes(const std::vector<int64_t>& shape, const std::vector<T>& values) {
  return NpyBytes(NpyDescriptor<T>::kValue, shape, values.data(), sizeof(T));
}

// A parsed .npy array: descriptor, shape and the raw little-endian data.
struct NpyArray {
  std::string descriptor;
  std::vector<int64_t> shape;
  std::string data;
  int64_t num_elements() const;
};
// Parses .npy bytes; throws ParseError naming `where` for anything malformed.
NpyArray ParseNpy(const std::string& bytes, const std::string& where);

// Throws ParseError naming `where` unless `array` holds elements of `descriptor`.
void CheckNpyDescriptor(const NpyArray& array, const char* descriptor, const std::string& where);

// The elements of `array` as T; throws ParseError naming `where` if its dtype is not T's.
template <typename T>
std::vector<T> NpyValues(const NpyArray& array, const std::string& where) {
  CheckNpyDescriptor(array, NpyDescriptor<T>::kValue, where);
  std::vector<T> values(static_cast<size_t>(array.num_elements()));
  std::memcpy(values.data(), array.data.data(), values.size() * sizeof(T));
  return values;
}

}  // namespace nbv
