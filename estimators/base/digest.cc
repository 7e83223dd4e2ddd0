// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/base/digest.h"

#include <openssl/evp.h>

#include <array>
#include <fstream>
#include <stdexcept>

namespace mpcal {

struct Sha256::Context {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  ~Context() { EVP_MD_CTX_free(ctx); }
};

namespace {

void Check(int ok, const char* what) {
  if (ok != 1) throw std::runtime_error(std::string("SHA-256: ") + what + " failed");
}

}  // namespace

Sha256::Sha256() : context_(std::make_unique<Context>()) {
  if (context_->ctx == nullptr) throw std::runtime_error("SHA-256: no context");
  Check(EVP_DigestInit_ex(context_->ctx, EVP_sha256(), nullptr), "init");
}
Sha256::~Sha256() = default;
Sha256::Sha256(Sha256&&) noexcept = default;
Sha256& Sha256::operator=(Sha256&&) noexcept = default;

void Sha256::Update(std::string_view bytes) {
  Check(EVP_DigestUpdate(context_->ctx, bytes.data(), bytes.size()), "update");
}

std::string Sha256::Hex() const {
  Context copy;
  Check(EVP_MD_CTX_copy_ex(copy.ctx, context_->ctx), "copy");
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int size = 0;
  Check(EVP_DigestFinal_ex(copy.ctx, digest.data(), &size), "final");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 0xF];
  }
  return hex;
}

std::string Sha256Hex(std::string_view bytes) {
  Sha256 h;
  h.Update(bytes);
  return h.Hex();
}

std::string FileSha256Hex(const std::filesystem::path& path, std::int64_t length) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path.string() + "'");
  Sha256 h;
  std::array<char, 1 << 16> buffer{};
  std::int64_t left = length;
  while (length < 0 || left > 0) {
    const std::int64_t want =
        length < 0
            ? static_cast<std::int64_t>(buffer.size())
            : std::min<std::int64_t>(left, static_cast<std::int64_t>(buffer.size()));
    in.read(buffer.data(), want);
    const std::streamsize got = in.gcount();
    h.Update(std::string_view(buffer.data(), static_cast<std::size_t>(got)));
    left -= got;
    if (got < want) break;
  }
  if (in.bad() || (length >= 0 && left > 0)) {
    throw std::runtime_error("'" + path.string() + "' is shorter than " +
                             std::to_string(length) + " bytes");
  }
  return h.Hex();
}

}  // namespace mpcal
