#!/usr/bin/env python3
"""PSNR (dB) between two 8-bit PNGs of the same size over their RGB channels (alpha ignored),
as the render tests' testutil::psnr computes it. Standard library only (no PIL on the bench
machine): decodes non-interlaced 8-bit grey, RGB and RGBA PNGs.

    bench/png_psnr.py A.png B.png
"""
import math
import struct
import sys
import zlib


def fail(message, code=2):
    print(f"png_psnr: {message}", file=sys.stderr)
    sys.exit(code)


def read_png(path):
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path}: not a PNG file")
    pos, idat, header = 8, [], None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        pos += 12 + length
    if header is None:
        fail(f"{path}: no IHDR chunk")
    width, height, depth, colour, _, _, interlace = header
    channels = {0: 1, 2: 3, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace:
        fail(f"{path}: only 8-bit grey, RGB or RGBA non-interlaced PNGs")
    try:
        raw = zlib.decompress(b"".join(idat))
    except zlib.error:
        fail(f"{path}: truncated or corrupt image data")
    if len(raw) < height * (width * channels + 1):
        fail(f"{path}: truncated image data")
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):  # PNG filters (ISO 15948, section 9)
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    rgb = []
    for line in rows:
        for x in range(width):
            px = line[x * channels:(x + 1) * channels]
            rgb.extend(px[:3] if channels >= 3 else px * 3)
    return width, height, rgb


def main():
    if len(sys.argv) != 3:
        fail("usage: png_psnr.py A.png B.png", 1)
    wa, ha, a = read_png(sys.argv[1])
    wb, hb, b = read_png(sys.argv[2])
    if (wa, ha) != (wb, hb):
        fail(f"sizes differ: {wa}x{ha} and {wb}x{hb}")
    se = sum((x - y) * (x - y) for x, y in zip(a, b))
    print("inf" if se == 0 else f"{10 * math.log10(255 * 255 / (se / len(a))):.1f}")


if __name__ == "__main__":
    main()
