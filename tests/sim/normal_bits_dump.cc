// SPDX-License-Identifier: BSD-3-Clause
// Writes the bits of FastNormals, PreciseNormals and the fast transform's scalar
// pieces for a fixed set of requests to the file argv[1], one hex float per line,
// and the SIMD level that FastNormals ran at to stdout. Built twice: against the
// library (x86 SIMD when the CPU has it) and from sim/normal.cc compiled with
// MPCAL_PORTABLE_NORMALS; compare_normal_bits.cmake checks that the two files are
// identical, i.e. that the portable code gives the library's bits.

#include <cstdint>
#include <cstdio>
#include <vector>

#include "sim/normal.h"

namespace mpcal::sim {
namespace {

struct Request {
  RandomKey key;
  StreamId stream;
  std::uint32_t first_block = 0;
  std::size_t n = 0;
};

// Lengths around the 4 variates of a block and the 256 of a lane group, a start
// inside the counter space and one at its end, other streams and keys.
const Request kRequests[] = {
    {{20240601u, 7u}, {3, 1, StreamTag::kWhiteRaw}, 0, 1},
    {{20240601u, 7u}, {3, 1, StreamTag::kWhiteRaw}, 11, 255},
    {{20240601u, 7u}, {3, 1, StreamTag::kWhiteRaw}, 11, 256},
    {{20240601u, 7u}, {3, 1, StreamTag::kWhiteRaw}, 11, 257},
    {{20240601u, 7u}, {3, 1, StreamTag::kWhiteRaw}, 11, 12301},
    {{1u, 2u}, {25, 0, StreamTag::kBiasInstabilityRaw}, 100000, 4103},
    {{0xFFFFFFFFu, 0u}, {0, 1, StreamTag::kWhiteAggregate}, 0, 78},
    {{7u, 0xFFFFFFFFu}, {0xFFFFFFFFu, 1, StreamTag::kEarthHeading}, 0xFFFFFE00u, 1024},
};

void WriteHex(std::FILE* file, double x) { std::fprintf(file, "%a\n", x); }

void WriteNormals(std::FILE* file) {
  for (const Request& r : kRequests) {
    std::vector<float> fast(r.n);
    FastNormals(r.key, r.stream, r.first_block, fast);
    for (float z : fast) WriteHex(file, z);
    std::vector<double> precise(r.n);
    PreciseNormals(r.key, r.stream, r.first_block, precise);
    for (double z : precise) WriteHex(file, z);
  }
}

// The scalar pieces on a coarse grid of their inputs (every 2^20-th word, every
// 2^13-th float in [2^-32, 1]).
void WritePieces(std::FILE* file) {
  for (std::uint64_t w = 0; w <= 0xFFFFFFFFu; w += 1u << 20) {
    const auto word = static_cast<std::uint32_t>(w);
    WriteHex(file, FastUniform(word));
    const SinCos sc = FastSinCos(word);
    WriteHex(file, sc.sin);
    WriteHex(file, sc.cos);
  }
  for (float u = 0x1p-32f; u < 1.0f; u *= 1.0f + 0x1p-10f) WriteHex(file, FastLog(u));
}

}  // namespace
}  // namespace mpcal::sim

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_FILE\n", argv[0]);
    return 2;
  }
  std::FILE* file = std::fopen(argv[1], "w");
  if (file == nullptr) {
    std::fprintf(stderr, "%s: cannot write %s\n", argv[0], argv[1]);
    return 1;
  }
  mpcal::sim::WriteNormals(file);
  mpcal::sim::WritePieces(file);
  const bool written = std::fclose(file) == 0;
  std::printf("simd level %d\n", static_cast<int>(mpcal::sim::BestSimdLevel()));
  return written ? 0 : 1;
}
