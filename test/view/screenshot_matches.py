"""Compares an X window dump (xwd's XWD format, 24/32-bit TrueColor) with a
PNG: the viewer's window against its headless frame of the same step.
Prints the share of differing pixels and exits 1 when the images differ
(other sizes, or more than --tolerance of the pixels off by more than 16 in
a channel: text antialiasing may differ by a few levels, nothing more).

Usage: screenshot_matches.py SHOT.xwd FRAME.png [--tolerance 0.001]
"""

import argparse
import struct
import sys

import matplotlib.image as mpimg
import numpy as np


def read_xwd(path):
    data = open(path, "rb").read()
    fields = struct.unpack(">25I", data[:100])
    header_size, version, _fmt, depth, width, height = fields[:6]
    byte_order, bits_per_pixel, bytes_per_line = fields[7], fields[11], fields[12]
    red_mask, green_mask, blue_mask, ncolors = fields[14], fields[15], fields[16], fields[19]
    if version != 7 or bits_per_pixel != 32 or depth < 24:
        sys.exit(f"{path}: XWD version {version}, {bits_per_pixel} bits per pixel, depth {depth}: not handled")
    start = header_size + 12 * ncolors
    rows = np.frombuffer(data[start:start + bytes_per_line * height], dtype=np.uint8).reshape(height, bytes_per_line)
    pixels = rows[:, :4 * width].reshape(height, width, 4).copy().view("<u4" if byte_order == 0 else ">u4")[..., 0]

    def channel(mask):
        shift = (mask & -mask).bit_length() - 1
        return ((pixels & mask) >> shift).astype(np.uint8)

    return np.dstack([channel(red_mask), channel(green_mask), channel(blue_mask)])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("shot")
    ap.add_argument("frame")
    ap.add_argument("--tolerance", type=float, default=0.001)
    a = ap.parse_args()
    shot = read_xwd(a.shot)
    frame = mpimg.imread(a.frame)
    frame = (frame[..., :3] * 255 + 0.5).astype(np.uint8) if frame.dtype != np.uint8 else frame[..., :3]
    if shot.shape != frame.shape:
        print(f"sizes differ: window {shot.shape[1]}x{shot.shape[0]}, frame {frame.shape[1]}x{frame.shape[0]}")
        return 1
    off = (np.abs(shot.astype(int) - frame.astype(int)).max(axis=2) > 16).mean()
    print(f"{shot.shape[1]}x{shot.shape[0]}: {100 * off:.3f} % of the pixels differ")
    return 0 if off <= a.tolerance else 1


if __name__ == "__main__":
    sys.exit(main())
