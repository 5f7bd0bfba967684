"""PNG pictures for the benchmark reports, with the standard library alone
(no image package is a dependency): read 8-bit RGB/RGBA, crop, lay out in a
grid with labels-free gutters, write RGB."""
import struct
import zlib


def read(path):
    """(width, height, rows): rows of bytearrays, 3 bytes (RGB) per pixel."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(path + " is not a PNG")
    pos, idat = 8, b""
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            if depth != 8 or colour not in (2, 6):
                raise ValueError(path + ": 8-bit RGB or RGBA only")
            ch = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = width * ch
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for i in range(ch, stride):
                line[i] = (line[i] + line[i - ch]) & 255
        elif f == 2:
            for i in range(stride):
                line[i] = (line[i] + prev[i]) & 255
        elif f == 3:
            for i in range(stride):
                line[i] = (line[i] + ((line[i - ch] if i >= ch else 0) + prev[i]) // 2) & 255
        elif f == 4:
            for i in range(stride):
                a = line[i - ch] if i >= ch else 0
                b, c = prev[i], (prev[i - ch] if i >= ch else 0)
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        prev = line
        if ch == 4:
            line = bytearray(b for x in range(width) for b in line[4 * x:4 * x + 3])
        rows.append(line)
    return width, height, rows


def crop(picture, x0, y0, w, h):
    _, _, rows = picture
    return w, h, [bytearray(r[3 * x0:3 * (x0 + w)]) for r in rows[y0:y0 + h]]


def grid(cells, columns, gutter=6, background=(255, 255, 255)):
    """Pictures laid out row by row, each cell the size of the largest."""
    cw = max(c[0] for c in cells)
    ch = max(c[1] for c in cells)
    rows_n = (len(cells) + columns - 1) // columns
    W, H = columns * cw + (columns + 1) * gutter, rows_n * ch + (rows_n + 1) * gutter
    out = [bytearray(bytes(background) * W) for _ in range(H)]
    for k, (w, h, rows) in enumerate(cells):
        x0 = gutter + (k % columns) * (cw + gutter) + (cw - w) // 2
        y0 = gutter + (k // columns) * (ch + gutter) + (ch - h) // 2
        for y in range(h):
            out[y0 + y][3 * x0:3 * (x0 + w)] = rows[y]
    return W, H, out


def write(path, picture):
    w, h, rows = picture
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xffffffff)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
