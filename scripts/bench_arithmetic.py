# SPDX-License-Identifier: BSD-3-Clause
"""How far each mpcal kernel is from the arithmetic it needs.

Usage: bench_arithmetic.py NEW_DIR

NEW_DIR holds the Google Benchmark JSON repetitions of scripts/bench (their context
gives the core clock, mhz_per_cpu). Prints a Markdown section: per kernel, its count of floating-point
operations (or of normal variates), the time that count takes at the machine's
peak for the instructions mpcal uses, the measured median, and their ratio.

Peak: mpcal's kernels use no FMA (so that every instruction set rounds alike, see
estimators/internal/norm_positions.cc and sim/normal.cc), so a core's peak is one vector
multiply and one vector add per cycle: 8 double operations per cycle with AVX2's
four lanes. The counts are of the algorithms as written, for cube26 (26 positions,
padded to 28 lanes in the Gauss-Helmert passes); the derivation of each is below.
"""
import glob
import json
import os
import sys

from bench_compare import medians

N = 26          # positions of cube26
LANES = 28      # N rounded up to the Gauss-Helmert group of 4
P = 9           # parameters

# LDL^T of a 9 x 9 matrix scaled to unit diagonal, and one solve: scaling 45 x 2
# products and 9 square roots and divisions; factor 9 divisions, 36 products of the
# column, sum_j (8 - j)(9 - j) / 2 = 120 multiply-subtracts; two triangular solves
# of 36 multiply-subtracts each, 9 + 18 scalings.
SOLVE = 2 * 45 + 18 + 9 + 36 + 2 * 120 + 2 * 2 * 36 + 27
# N^-1 from the factor: L^-1 (84 multiply-subtracts), L^-T D^-1 L^-1 (165 entries,
# 285 products and adds in all), D (.) D (2 x 81).
INVERSE = 2 * 84 + 2 * 285 + 2 * 81
# Per position and iteration: the linearisation (x, B, F, w, 1/M, A: 55 operations),
# the rows' sums (45 + 9 entries x 2, and 14 weighted copies of a row), the
# adjustment (A delta: 18, L: 9).
GH_POSITION = 55 + 54 * 2 + 14 + 27
GH = 2 * (LANES * GH_POSITION + SOLVE) + INVERSE + N * 12  # 2 iterations; faces
# Per position: x = K d (3), y (3), weight (1), the three rows' blocks (19 entries x
# 2, 9 weighted copies, 9 x 2 for rhs).
MSPM = N * (3 + 3 + 1 + 19 * 2 + 9 + 18) + SOLVE + INVERSE
# Per position: the face test (squared distance, 8), the weighted sums (4), the
# checks of the observation (finite, unit direction: 10); the six formulas (48).
SPM = N * (8 + 4 + 10) + 48

# The bound of cube26: the information by the solver's rows (NormPositions::
# Information: the rows, 26, and the sums, 122, per lane), then Eigen's symmetric
# eigendecomposition of the 9 x 9 (about 9 n^3 with the vectors [Golub & Van Loan,
# Sec. 8.3]).
CRLB = LANES * (26 + 122) + 9 * P ** 3

# The gyroscope's integration fit of log_imu.yaml (BM_IntegrationFitLogImu): 36
# poses, 35 motions of 201 RK4 steps (7035 steps, 7070 samples), 70 rotation
# residuals, 4 steps of Levenberg-Marquardt, so 5 passes of residual and Jacobian
# (the start and each step: estimators/gyro/gyro_integration.cc). A step of the
# forward pass (estimators/internal/rotation_integration.h): two corrected rates
# (2 x 18), the stages from 1 (three products by a pure quaternion, 20 each, and
# their sums, 131 in all), the product q (x) p (28) and h. Its tangent (TAN): X, Y1,
# Y2 and 1/q (91), six quaternion products (168) and their scalings, four Sandwich
# matrices (46 each), 477 in all; then the readings' weights into Phi (135).
INTEGRATION_STEPS = 35 * 201
INTEGRATION_SAMPLES = 35 * 202
FORWARD_STEP = 1 + 2 * 18 + 131 + 28
TANGENT_STEP = FORWARD_STEP + 477 + 135
# The weight, once: the forward pass kept as a path (each q normalised, 12 more), and
# per sample the transported noise (a product, a rotation matrix, two 3 x 3 products
# and the sum: 166). Dense: the directions' covariance D V D^T (3n = 108: the psi K_a
# term 108^2 x 17, D V D^T 108^2 x 215), its map to the residuals Gamma C Gamma^T
# (70 x 108 x 215 + 70^2 x 215), its Cholesky factor (70^3 / 3) and per pass the
# whitening of r and J (70^2 x 13).
WEIGHT = INTEGRATION_SAMPLES * (FORWARD_STEP + 12 + 166)
DENSE = (108**2 * 17 + 108**2 * 215 + 70 * 108 * 215 + 70**2 * 215 + 70**3 // 3
         + 5 * 70**2 * 13)
# Per pass and motion, the chain of J to the twelve (2 x 3 x 12 x 12: ~800), and the
# solver's QR of the 73 x 12 Jacobian per step (~20000).
INTEGRATION_FIT = (5 * INTEGRATION_STEPS * TANGENT_STEP + 5 * 35 * 800 + WEIGHT + DENSE
                   + 5 * 20000)

KERNELS = [
    ("BM_GaussHelmertCube26", GH, "flop",
     "2 iterations x (28 lanes x %d + 9 x 9 solve %d) + inverse %d + start"
     % (GH_POSITION, SOLVE, INVERSE)),
    ("BM_KnownOrientationLsqCube26", MSPM, "flop",
     "26 x 72 (three sparse rows) + solve + inverse"),
    ("BM_SixPositionCube26", SPM, "flop", "26 x 22 + 48"),
    ("BM_CrlbNormCube26", CRLB, "flop", "28 lanes x 148 + eigendecomposition 9 x 9^3"),
    ("BM_IntegrationFitLogImu", INTEGRATION_FIT, "flop",
     "5 passes x 7035 steps x %d + weight %d + dense %d + chain and solver"
     % (TANGENT_STEP, WEIGHT, DENSE)),
]
NORMALS = [
    ("BM_Generate/raw:0", 26 * 3, "26 positions x 3 axes, one mean each"),
    ("BM_Generate/raw:1", 26 * 3 * 4100, "26 x 3 x 4100 samples"),
    ("BM_GenerateRig", 26 * 3 + 26 * 3 + 26 + 26 * 2,
     "white 78, pose 78, rate jitter 26, heading 52"),
    ("BM_FastNormals/simd:2/batch:4096", 4096, "one batch"),
]


def text(seconds):
    for unit, scale in (("ms", 1e-3), ("µs", 1e-6)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def main():
    measured = medians(sys.argv[1])
    first = sorted(glob.glob(os.path.join(sys.argv[1], "rep*.json")))[0]
    with open(first) as f:
        hz = float(json.load(f)["context"]["mhz_per_cpu"]) * 1e6
    peak = 8 * hz
    print("## Against the arithmetic")
    print()
    print(f"Peak {peak / 1e9:.1f} Gflop/s per core: {hz / 1e9:.2f} GHz x 8 double "
          "operations per cycle (AVX2 multiply + add, no FMA; scripts/bench_arithmetic.py "
          "derives each count).")
    print()
    print("| kernel | operations | at peak | measured | measured / peak |")
    print("|---|---|---|---|---|")
    for name, count, unit, how in KERNELS:
        if name not in measured:
            continue
        at_peak = count / peak
        t = measured[name][0]
        print(f"| {name} | {count} {unit} ({how}) | {text(at_peak)} | {text(t)} | "
              f"{t / at_peak:.1f} |")
    print()
    print("| generator | normal variates | measured | per variate |")
    print("|---|---|---|---|")
    for name, count, how in NORMALS:
        if name not in measured:
            continue
        t = measured[name][0]
        print(f"| {name} | {count} ({how}) | {text(t)} | {text(t / count)} |")


if __name__ == "__main__":
    main()
