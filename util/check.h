// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdio>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>

namespace nbv {

// Thrown when an internal invariant is broken (a programming error, not bad input).
// Thrown rather than aborting so that a process can release DDS resources, remove
// half-written files and exit non-zero, and so that tests can REQUIRE_THROWS.
class CheckError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {

// Collects the streamed message and throws CheckError when destroyed, unless another exception is
// already unwinding through it (from the streamed expression): throwing then would terminate, so
// the message goes to stderr and the other exception goes on.
class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition)
      : uncaught_(std::uncaught_exceptions()) {
    stream_ << "[" << file << ":" << line << "] Check failed: " << condition << " ";
  }
  ~CheckFailure() noexcept(false) {
    if (std::uncaught_exceptions() > uncaught_) {
      std::fprintf(stderr, "%s\n", stream_.str().c_str());
      return;
    }
    throw CheckError(stream_.str());
  }
  std::ostringstream& stream() { return stream_; }

 private:
  int uncaught_;
  std::ostringstream stream_;
};

}  // namespace internal
}  // namespace nbv

// NBV_CHECK(cond) << "message";  throws nbv::CheckError with a [file:line] prefix.
#define NBV_CHECK(condition) \
  if (condition) {           \
  } else                     \
    ::nbv::internal::CheckFailure(__FILE__, __LINE__, #condition).stream()

#define NBV_CHECK_OP(a, op, b) NBV_CHECK((a)op(b)) << "(" << (a) << " vs " << (b) << ") "
#define NBV_CHECK_EQ(a, b) NBV_CHECK_OP(a, ==, b)
#define NBV_CHECK_NE(a, b) NBV_CHECK_OP(a, !=, b)
#define NBV_CHECK_LT(a, b) NBV_CHECK_OP(a, <, b)
#define NBV_CHECK_LE(a, b) NBV_CHECK_OP(a, <=, b)
#define NBV_CHECK_GT(a, b) NBV_CHECK_OP(a, >, b)
#define NBV_CHECK_GE(a, b) NBV_CHECK_OP(a, >=, b)
