// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <cstring>

namespace nbv {

// Order-dependent combination of 64-bit words into a hash-table key (multiplicative, Fibonacci
// hashing: use the high bits for a power-of-two table; std::unordered_map's prime-sized tables use
// all of them). Tables keyed with it never let a result depend on the hash values (ids are given in
// order of first appearance), so it may change freely. Numbers that end up in data, such as
// scene_gen's lattice noise, come from Rng::SplitMix64 / DeriveSeed instead and must stay fixed.
inline uint64_t HashCombine(uint64_t hash, uint64_t word) {
  return (hash ^ word) * 0x9E3779B97F4A7C15ull;
}

// The bit pattern of a float or double as a word, so that exact duplicates hash alike.
template <typename Float>
uint64_t BitsOf(Float value) {
  static_assert(sizeof(Float) <= sizeof(uint64_t));
  uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof(Float));
  return bits;
}

}  // namespace nbv
