#!/usr/bin/python3
"""Writes each block encoding of a shard.mpcal (experiments/output/shard_file.h) to
its own file: OUT_PREFIX_<k>.bin, the bytes of block k as AppendBlockResult wrote
them (what an MPI rank sends rank 0).

    extract_blocks.py SHARD OUT_PREFIX [K ...]   (default: every block)
"""
import json
import struct
import sys

MAGIC = b"mpcal shard\n"
TRAILER = 7 + 64 + 1  # "sha256 " + hex + "\n"


def blocks(data):
    if not data.startswith(MAGIC):
        raise SystemExit("not a shard file")
    at = len(MAGIC)
    (n,) = struct.unpack_from("<Q", data, at)
    header = json.loads(data[at + 8 : at + 8 + n])
    at += 8 + n
    out = []
    for _ in range(header["blocks"]):
        (n,) = struct.unpack_from("<Q", data, at)
        out.append(data[at + 8 : at + 8 + n])
        at += 8 + n
    if at != len(data) - TRAILER:
        raise SystemExit("the blocks do not end at the trailer")
    return out


def main():
    shard, prefix, wanted = sys.argv[1], sys.argv[2], [int(k) for k in sys.argv[3:]]
    with open(shard, "rb") as f:
        found = blocks(f.read())
    for k in wanted or range(len(found)):
        with open(f"{prefix}_{k}.bin", "wb") as f:
            f.write(found[k])


main()
