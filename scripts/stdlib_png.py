"""PNG files with the Python standard library alone (zlib), for the demo page on a machine without
NumPy or OpenCV: reads the runs' images (non-interlaced greyscale, RGB or RGBA of 8 or 16 bits,
every filter type of the PNG specification, section 9) and writes 8-bit RGB.
"""
import struct
import zlib
from array import array

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_CHANNELS = {0: 1, 2: 3, 4: 2, 6: 4}  # colour type -> samples per pixel


def _chunks(data, path):
    if not data.startswith(_SIGNATURE):
        raise ValueError(f"{path}: not a PNG file")
    pos = len(_SIGNATURE)
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        yield kind, data[pos + 8:pos + 8 + length]
        pos += 12 + length


def _paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def _unfilter_row(kind, row, prev, bpp):
    """Undoes one scanline's filter in place (PNG specification, section 9.2)."""
    n = len(row)
    if kind == 1:
        for i in range(bpp, n):
            row[i] = (row[i] + row[i - bpp]) & 255
    elif kind == 2:
        row[:] = bytes((a + b) & 255 for a, b in zip(row, prev))
    elif kind == 3:
        for i in range(n):
            left = row[i - bpp] if i >= bpp else 0
            row[i] = (row[i] + ((left + prev[i]) >> 1)) & 255
    elif kind == 4:
        for i in range(n):
            left, up_left = (row[i - bpp], prev[i - bpp]) if i >= bpp else (0, 0)
            row[i] = (row[i] + _paeth(left, prev[i], up_left)) & 255
    elif kind != 0:
        raise ValueError(f"unknown PNG filter type {kind}")


def read_png(path):
    """(width, height, channels, samples): samples row-major, interleaved, array('B') for 8-bit
    and array('H') for 16-bit images."""
    with open(path, "rb") as f:
        data = f.read()
    header, compressed = None, []
    for kind, body in _chunks(data, path):
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            compressed.append(body)
    if header is None:
        raise ValueError(f"{path}: no IHDR chunk")
    width, height, depth, colour, _, _, interlace = header
    if depth not in (8, 16) or colour not in _CHANNELS or interlace:
        raise ValueError(f"{path}: unsupported PNG (bit depth {depth}, colour type {colour}, "
                         f"interlace {interlace})")
    channels = _CHANNELS[colour]
    bpp = channels * depth // 8
    stride = width * bpp
    raw = zlib.decompress(b"".join(compressed))
    pixels = bytearray(height * stride)
    prev = bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        row = bytearray(raw[start + 1:start + 1 + stride])
        _unfilter_row(raw[start], row, prev, bpp)
        pixels[y * stride:(y + 1) * stride] = row
        prev = row
    if depth == 8:
        return width, height, channels, array("B", pixels)
    samples = array("H", bytes(pixels))
    if struct.pack("=H", 1) != struct.pack(">H", 1):
        samples.byteswap()  # PNG stores 16-bit samples big-endian
    return width, height, channels, samples


def _chunk(kind, body):
    return (struct.pack(">I", len(body)) + kind + body +
            struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))


def encode_rgb_png(width, height, rgb):
    """The bytes of an 8-bit RGB PNG of `rgb` (width * height * 3 bytes, row-major)."""
    stride = width * 3
    if len(rgb) != height * stride:
        raise ValueError(f"encode_rgb_png: {len(rgb)} bytes for {width} x {height} RGB")
    rows = b"".join(b"\x00" + rgb[y * stride:(y + 1) * stride] for y in range(height))
    return (_SIGNATURE + _chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            _chunk(b"IDAT", zlib.compress(rows, 6)) + _chunk(b"IEND", b""))
