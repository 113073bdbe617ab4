"""Writes the PNGs the bad-input tests need, byte by byte (no imaging library needed).

  make_png.py bomb FILE                  a valid 30000 x 30000 grey PNG of ~1 MB (0.9 GB decoded)
  make_png.py tiny FILE                  a 1 x 1 RGB PNG
  make_png.py rgba FILE W H OPAQUE_ROWS  an RGBA PNG, opaque in its first OPAQUE_ROWS rows only
  make_png.py grey FILE W H              a greyscale PNG: dark top third, checks of two greys below
  make_png.py badtext FILE W H           an RGB heap-like PNG whose tEXt chunk has a wrong CRC
"""
import struct
import sys
import zlib


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)


def png(path, w, h, colour_type, idat):
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, colour_type, 0, 0, 0))
                + chunk(b"IDAT", idat) + chunk(b"IEND", b""))


kind, path = sys.argv[1], sys.argv[2]
if kind == "bomb":
    z = zlib.compressobj(9)
    row = b"\0" * 30001
    png(path, 30000, 30000, 0, b"".join(z.compress(row) for _ in range(30000)) + z.flush())
elif kind == "tiny":
    png(path, 1, 1, 2, zlib.compress(b"\0\x80\x40\x20"))
elif kind == "rgba":
    w, h, opaque = (int(v) for v in sys.argv[3:6])
    rows = b"".join(b"\0" + bytes([40, 90, 190, 255 if y < opaque else 0]) * w for y in range(h))
    png(path, w, h, 6, zlib.compress(rows))
elif kind == "grey":
    w, h = (int(v) for v in sys.argv[3:5])
    level = lambda x, y: 20 if y < h // 3 else (200 if (x // 8 + y // 8) % 2 else 120)
    png(path, w, h, 0, zlib.compress(b"".join(b"\0" + bytes(level(x, y) for x in range(w)) for y in range(h))))
elif kind == "badtext":
    w, h = (int(v) for v in sys.argv[3:5])
    px = lambda x, y: bytes([20, 20, 20]) if y < h // 3 else (bytes([40, 90, 190]) if (x // 8 + y // 8) % 2 else bytes([220, 215, 200]))
    text = chunk(b"tEXt", b"Comment\0damaged")
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) + text[:-1] + bytes([text[-1] ^ 0x55])
                + chunk(b"IDAT", zlib.compress(b"".join(b"\0" + b"".join(px(x, y) for x in range(w)) for y in range(h))))
                + chunk(b"IEND", b""))
else:
    sys.exit("unknown kind " + kind)
