// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// SHA-256 digests (OpenSSL's EVP interface [FIPS180-4]) of the files a study or a
// calibration reads, of checkpoint payloads and of streamed output, as 64 lowercase
// hex digits: what a checkpoint compares to refuse a resume that would mix data, and
// what a calibration file records of its log.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

namespace mpcal {

// A running digest: Update with the bytes in order; Hex gives the digest of all the
// bytes so far and the digest goes on (a snapshot, for a checkpoint of a file still
// being written).
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(Sha256&&) noexcept;
  Sha256& operator=(Sha256&&) noexcept;
  void Update(std::string_view bytes);
  std::string Hex() const;

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

std::string Sha256Hex(std::string_view bytes);

// The digest of the first `length` bytes of the file (all of it when length < 0).
// Throws std::runtime_error naming the file when it cannot be read or is shorter.
std::string FileSha256Hex(const std::filesystem::path& path, std::int64_t length = -1);

}  // namespace mpcal
