// SPDX-License-Identifier: Apache-2.0
#include "util/sha256.h"

#include <openssl/evp.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "util/errors.h"

namespace nbv {

struct Sha256::Impl {
  EVP_MD_CTX* context = nullptr;
  bool finished = false;
};

Sha256::Sha256() : impl_(std::make_unique<Impl>()) {
  impl_->context = EVP_MD_CTX_new();
  if (impl_->context == nullptr || EVP_DigestInit_ex(impl_->context, EVP_sha256(), nullptr) != 1) {
    throw SystemError("OpenSSL: cannot initialise SHA-256");
  }
}

Sha256::~Sha256() { EVP_MD_CTX_free(impl_->context); }

void Sha256::Update(const void* data, size_t size) {
  if (impl_->finished) throw std::logic_error("Sha256::Update after HexDigest");
  if (size > 0 && EVP_DigestUpdate(impl_->context, data, size) != 1)
    throw SystemError("OpenSSL: SHA-256 update failed");
}

std::string Sha256::HexDigest() {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (impl_->finished || EVP_DigestFinal_ex(impl_->context, digest, &length) != 1) {
    throw std::logic_error("Sha256::HexDigest called twice or failed");
  }
  impl_->finished = true;
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 15];
  }
  return hex;
}

std::string Sha256Hex(const std::string& data) {
  Sha256 hash;
  hash.Update(data);
  return hash.HexDigest();
}

std::string Sha256OfFile(const std::string& path) {
  FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) throw ParseError(path, std::string("cannot open: ") + std::strerror(errno));
  Sha256 hash;
  char buffer[1 << 16];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof(buffer), file)) > 0) hash.Update(buffer, n);
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) throw ParseError(path, "read error");
  return hash.HexDigest();
}

}  // namespace nbv
