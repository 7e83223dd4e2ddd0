// SPDX-License-Identifier: BSD-3-Clause
// SHA-256 against the published test vectors of [FIPS180-4] (NIST's example
// computations), the running digest's snapshots, and digests of file prefixes.
#include "estimators/base/digest.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

constexpr char kEmpty[] =
    "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855";
constexpr char kAbc[] =
    "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
// The two-block message of 448 bits.
constexpr char k448Bits[] = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
constexpr char k448BitsDigest[] =
    "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1";
// One million 'a': longer than FileSha256Hex's 64 KiB buffer.
constexpr char kMillionA[] =
    "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0";

TEST(Digest, PublishedTestVectors) {
  EXPECT_EQ(Sha256Hex(""), kEmpty);
  EXPECT_EQ(Sha256Hex("abc"), kAbc);
  ASSERT_EQ(std::string(k448Bits).size() * 8, 448u);
  EXPECT_EQ(Sha256Hex(k448Bits), k448BitsDigest);
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')), kMillionA);
}

// Hex() is a snapshot: the digest of the bytes so far, and the digest goes on.
TEST(Digest, ASnapshotDoesNotDisturbLaterUpdates) {
  Sha256 h;
  EXPECT_EQ(h.Hex(), kEmpty);
  h.Update("a");
  EXPECT_EQ(h.Hex(), Sha256Hex("a"));
  EXPECT_EQ(h.Hex(), Sha256Hex("a"));  // twice: the same
  h.Update("bc");
  EXPECT_EQ(h.Hex(), kAbc);
  h.Update("");
  EXPECT_EQ(h.Hex(), kAbc);
  // Split anywhere, with snapshots between: the digest of the whole.
  Sha256 parts;
  const std::string message = k448Bits;
  for (std::size_t k = 0; k < message.size(); k += 5) {
    parts.Update(std::string_view(message).substr(k, 5));
    EXPECT_EQ(parts.Hex(), Sha256Hex(message.substr(0, k + 5))) << k;
  }
  EXPECT_EQ(parts.Hex(), k448BitsDigest);
  // A moved digest carries its state.
  Sha256 moved = std::move(h);
  EXPECT_EQ(moved.Hex(), kAbc);
}

fs::path WriteBytes(const fs::path& dir, const std::string& name,
                    const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
  return dir / name;
}

TEST(Digest, FileDigestOfTheWholeOrAPrefix) {
  const TempDir dir = FreshTempDir("digest_file");
  const fs::path abc = WriteBytes(dir, "abc.bin", "abcXYZ");
  EXPECT_EQ(FileSha256Hex(abc, 3), kAbc);
  EXPECT_EQ(FileSha256Hex(abc, 0), kEmpty);
  EXPECT_EQ(FileSha256Hex(abc, 6), Sha256Hex("abcXYZ"));
  EXPECT_EQ(FileSha256Hex(abc), Sha256Hex("abcXYZ"));
  const fs::path million = WriteBytes(dir, "a.bin", std::string(1000000, 'a'));
  EXPECT_EQ(FileSha256Hex(million), kMillionA);
  // Prefixes that end on, just past and well past the 64 KiB buffer.
  for (const std::int64_t length : {65536, 65537, 200000}) {
    EXPECT_EQ(FileSha256Hex(million, length),
              Sha256Hex(std::string(static_cast<std::size_t>(length), 'a')))
        << length;
  }
}

TEST(Digest, AShortOrMissingFileIsAnError) {
  const TempDir dir = FreshTempDir("digest_short");
  const fs::path abc = WriteBytes(dir, "abc.bin", "abcXYZ");
  try {
    FileSha256Hex(abc, 7);
    ADD_FAILURE() << "a 6-byte file gave a 7-byte digest";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "'" + abc.string() + "' is shorter than 7 bytes");
  }
  const fs::path million = WriteBytes(dir, "a.bin", std::string(1000000, 'a'));
  EXPECT_THROW(FileSha256Hex(million, 1000001), std::runtime_error);
  try {
    FileSha256Hex(dir / "none.bin");
    ADD_FAILURE() << "a missing file gave a digest";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read '" + (dir / "none.bin").string() + "'");
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
