// SPDX-License-Identifier: Apache-2.0
#include "util/npy.h"

#include <cstring>
#include <stdexcept>

#include "util/errors.h"

namespace nbv {

std::string NpyBytes(const std::string& descriptor,
                     const std::vector<int64_t>& shape,
                     const void* data,
                     size_t element_size) {
  std::string dims;
  int64_t count = 1;
  for (const int64_t d : shape) {
    dims += std::to_string(d) + ",";
    count *= d;
  }
  if (shape.size() > 1) dims.pop_back();  // "(3,)" for one dimension, "(2,3)" otherwise
  std::string header =
      "{'descr': '" + descriptor + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  // Pad with spaces so that the data starts at a multiple of 64 bytes (numpy's alignment).
  const size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  std::string out = std::string("\x93NUMPY\x01\x00", 8);
  const uint16_t length = static_cast<uint16_t>(header.size());
  out += static_cast<char>(length & 0xFF);
  out += static_cast<char>(length >> 8);
  out += header;
  out.append(static_cast<const char*>(data), static_cast<size_t>(count) * element_size);
  return out;
}

void CheckNpyDescriptor(const NpyArray& array, const char* descriptor, const std::string& where) {
  if (array.descriptor != descriptor) {
    throw ParseError(where, "dtype '" + array.descriptor + "', expected '" + descriptor + "'");
  }
}

int64_t NpyArray::num_elements() const {
  int64_t count = 1;
  for (const int64_t d : shape) count *= d;
  return count;
}

NpyArray ParseNpy(const std::string& bytes, const std::string& where) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0)
    throw ParseError(where, "not a .npy array");
  if (bytes[6] != 1)
    throw ParseError(where, "unsupported .npy version " + std::to_string(int(bytes[6])));
  const size_t header_length =
      static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  if (10 + header_length > bytes.size()) throw ParseError(where, "truncated .npy header");
  const std::string header = bytes.substr(10, header_length);
  NpyArray array;
  const size_t descr = header.find("'descr': '");
  const size_t shape = header.find("'shape': (");
  if (descr == std::string::npos || shape == std::string::npos ||
      header.find("'fortran_order': False") == std::string::npos) {
    throw ParseError(where, "unsupported .npy header: " + header);
  }
  array.descriptor = header.substr(descr + 10, header.find('\'', descr + 10) - descr - 10);
  const size_t close = header.find(')', shape);
  std::string dims = header.substr(shape + 10, close - shape - 10);
  size_t start = 0;
  while (start < dims.size()) {
    const size_t comma = dims.find(',', start);
    const std::string item =
        dims.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const size_t first = item.find_first_not_of(' ');
    if (first != std::string::npos) {
      const std::string digits = item.substr(first, item.find_last_not_of(' ') - first + 1);
      // A dimension is a plain non-negative integer that, with the others, fits in the data.
      if (digits.empty() || digits.size() > 18 ||
          digits.find_first_not_of("0123456789") != std::string::npos) {
        throw ParseError(where, "bad .npy shape: (" + dims + ")");
      }
      array.shape.push_back(std::stoll(digits));
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  int64_t elements = 1;
  for (const int64_t d : array.shape) {
    if (d != 0 && elements > static_cast<int64_t>(bytes.size()) / d)
      throw ParseError(where, "shape (" + dims + ") is larger than the data");
    elements *= d;
  }
  size_t element_size = 0;
  if (array.descriptor == "<f4" || array.descriptor == "<i4") element_size = 4;
  if (array.descriptor == "<f8" || array.descriptor == "<i8" || array.descriptor == "<u8")
    element_size = 8;
  if (array.descriptor == "|u1" || array.descriptor == "|b1") element_size = 1;
  if (element_size == 0) throw ParseError(where, "unsupported dtype '" + array.descriptor + "'");
  const size_t expected = static_cast<size_t>(array.num_elements()) * element_size;
  if (bytes.size() - 10 - header_length != expected) {
    throw ParseError(where,
                     "data size " + std::to_string(bytes.size() - 10 - header_length) +
                         " does not match shape (" + std::to_string(expected) + " bytes expected)");
  }
  array.data = bytes.substr(10 + header_length);
  return array;
}

}  // namespace nbv
