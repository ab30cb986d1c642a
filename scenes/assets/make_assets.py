#!/usr/bin/env python3
"""Writes the bench's own assets: carton, pallet, drum, stacked_load (OBJ + MTL + PNG).

Standard library only, deterministic (fixed seeds), so `python3 make_assets.py` in this folder
regenerates byte-identical files. Frame: z up, metres, base on z = 0 (the renderer rescales
each object to its scene size anyway). Faces are counter-clockwise seen from outside.
"""
import math
import random
import struct
import zlib


# ---------------------------------------------------------------- PNG textures
def write_png(path, width, height, pixel):
    rows = bytearray()
    for y in range(height):
        rows.append(0)
        for x in range(width):
            r, g, b = pixel(x, y)
            rows += bytes((max(0, min(255, int(r))), max(0, min(255, int(g))), max(0, min(255, int(b)))))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(bytes(rows), 9)))
        f.write(chunk(b"IEND", b""))


def value_noise(seed, cells, size):
    """Periodic smooth noise in [-1, 1], `cells` cells across a `size` square."""
    rng = random.Random(seed)
    grid = [[rng.uniform(-1, 1) for _ in range(cells)] for _ in range(cells)]

    def at(x, y):
        fx, fy = x * cells / size, y * cells / size
        x0, y0 = int(fx), int(fy)
        tx, ty = fx - x0, fy - y0
        tx, ty = tx * tx * (3 - 2 * tx), ty * ty * (3 - 2 * ty)
        a = grid[y0 % cells][x0 % cells]
        b = grid[y0 % cells][(x0 + 1) % cells]
        c = grid[(y0 + 1) % cells][x0 % cells]
        d = grid[(y0 + 1) % cells][(x0 + 1) % cells]
        return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty

    return at


def carton_texture(path):
    # Left half plain corrugated board, right half with a band of brown tape down the middle.
    size = 256
    coarse, fine = value_noise(11, 8, size), value_noise(12, 64, size)
    grain = random.Random(13)

    def pixel(x, y):
        n = 0.06 * coarse(x, y) + 0.03 * fine(x, y) + 0.02 * grain.uniform(-1, 1)
        r, g, b = 0.70 + n, 0.54 + n, 0.36 + n * 0.8
        if x >= size // 2 and abs(x - 3 * size // 4) < 14:  # tape: darker, glossier, a crisp edge
            r, g, b = 0.60 + n * 0.3, 0.44 + n * 0.3, 0.26 + n * 0.3
        return 255 * r, 255 * g, 255 * b

    write_png(path, size, size, pixel)


def wood_texture(path):
    # Planks along u: streaky grain plus a few knots.
    size = 256
    streak, blotch = value_noise(21, 32, size), value_noise(22, 6, size)
    grain = random.Random(23)
    knots = [(grain.uniform(0, size), grain.uniform(0, size)) for _ in range(4)]

    def pixel(x, y):
        s = streak(x * 0.08, y)  # stretched along x: grain lines
        n = 0.07 * s + 0.05 * blotch(x, y) + 0.015 * grain.uniform(-1, 1)
        for kx, ky in knots:
            d = math.hypot((x - kx) * 0.5, y - ky)
            if d < 6:
                n -= 0.12 * (1 - d / 6)
        return 255 * (0.72 + n), 255 * (0.58 + n), 255 * (0.40 + n * 0.8)

    write_png(path, size, size, pixel)


def drum_texture(path):
    # Painted steel, blue; v runs bottom (0) to top (1) of the side; rows near v = 1/3 and 2/3
    # hold darker, worn rolling rings. The top-right corner (u > 0.9, v > 0.9) is the lid colour.
    size = 256
    blotch, fine = value_noise(31, 8, size), value_noise(32, 64, size)
    grain = random.Random(33)

    def pixel(x, y):
        v = 1.0 - (y + 0.5) / size
        n = 0.04 * blotch(x, y) + 0.02 * fine(x, y) + 0.015 * grain.uniform(-1, 1)
        r, g, b = 0.10 + n, 0.24 + n, 0.55 + n
        if min(abs(v - 1 / 3), abs(v - 2 / 3)) < 0.02 or v < 0.02 or v > 0.98:
            r, g, b = 0.07 + n, 0.16 + n, 0.36 + n
        return 255 * r, 255 * g, 255 * b

    write_png(path, size, size, pixel)


# ---------------------------------------------------------------- OBJ geometry
class Obj:
    def __init__(self):
        self.v, self.vt, self.vn, self.groups = [], [], [], []  # groups: (material, faces)

    def material(self, name):
        self.groups.append((name, []))

    def quad(self, corners, normal, uvs):
        """corners counter-clockwise seen from outside (along `normal`)."""
        base_v, base_t = len(self.v), len(self.vt)
        self.v += corners
        self.vt += uvs
        self.vn.append(normal)
        n = len(self.vn)
        f = [(base_v + i + 1, base_t + i + 1, n) for i in range(4)]
        self.groups[-1][1].append(f)

    def box(self, x0, x1, y0, y1, z0, z1, uv_of, u0=0.0, u1=1.0):
        """Axis-aligned box; uv_of(face, a, b) maps the face's two in-plane coordinates (m)."""
        faces = {
            "+x": ([(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)], (1, 0, 0)),
            "-x": ([(x0, y1, z0), (x0, y0, z0), (x0, y0, z1), (x0, y1, z1)], (-1, 0, 0)),
            "+y": ([(x1, y1, z0), (x0, y1, z0), (x0, y1, z1), (x1, y1, z1)], (0, 1, 0)),
            "-y": ([(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)], (0, -1, 0)),
            "+z": ([(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)], (0, 0, 1)),
            "-z": ([(x0, y1, z0), (x1, y1, z0), (x1, y0, z0), (x0, y0, z0)], (0, 0, -1)),
        }
        for name, (corners, normal) in faces.items():
            self.quad(corners, normal, [uv_of(name, c) for c in corners])

    def write(self, path, mtl_name):
        with open(path, "w") as f:
            f.write("# Written by make_assets.py: z up, metres, base on z = 0.\n")
            f.write(f"mtllib {mtl_name}\n")
            for x, y, z in self.v:
                f.write(f"v {x:.6f} {y:.6f} {z:.6f}\n")
            for u, v in self.vt:
                f.write(f"vt {u:.6f} {v:.6f}\n")
            for x, y, z in self.vn:
                f.write(f"vn {x:.6f} {y:.6f} {z:.6f}\n")
            for material, faces in self.groups:
                f.write(f"usemtl {material}\n")
                for face in faces:
                    f.write("f " + " ".join(f"{a}/{b}/{c}" for a, b, c in face) + "\n")


def write_mtl(path, materials):
    with open(path, "w") as f:
        for name, texture in materials:
            f.write(f"newmtl {name}\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\nd 1\nillum 1\nmap_Kd {texture}\n\n")


def carton_uv(x0, x1, y0, y1, z0, z1):
    """Plain board on the long sides (+-y) and bottom, tape over the top and down the ends."""
    def uv(face, c):
        x, y, z = c
        fx = (x - x0) / (x1 - x0)
        fy = (y - y0) / (y1 - y0)
        fz = (z - z0) / (z1 - z0)
        if face in ("+z",):
            return 0.5 + 0.5 * fy, fx  # tape runs along x over the top... centred on y
        if face == "-z":
            return 0.5 * fx, fy
        if face in ("+x", "-x"):
            return 0.5 + 0.5 * fy, fz
        return 0.5 * fx, fz
    return uv


def world_uv(scale):
    def uv(face, c):
        x, y, z = c
        if face in ("+x", "-x"):
            return y / scale + 0.31 * x, z / scale
        if face in ("+y", "-y"):
            return x / scale, z / scale + 0.17 * y
        return x / scale, y / scale
    return uv


def add_carton(obj, x0, x1, y0, y1, z0, z1):
    obj.box(x0, x1, y0, y1, z0, z1, carton_uv(x0, x1, y0, y1, z0, z1))


def add_pallet(obj, ox=0.0, oy=0.0):
    """EUR pallet, 1.2 x 0.8 x 0.144: bottom boards, nine blocks, stringers, five top boards."""
    uv = world_uv(1.2)
    L, W = 1.2, 0.8
    x0, y0 = ox - L / 2, oy - W / 2
    t = 0.022
    for yc in (0.05, W / 2, W - 0.05):  # bottom boards along x
        obj.box(x0, x0 + L, y0 + yc - 0.05, y0 + yc + 0.05, 0.0, t, uv)
    for xc in (0.0725, L / 2, L - 0.0725):
        for yc in (0.05, W / 2, W - 0.05):  # blocks
            obj.box(x0 + xc - 0.0725, x0 + xc + 0.0725, y0 + yc - 0.05, y0 + yc + 0.05, t, t + 0.078, uv)
    for xc in (0.0725, L / 2, L - 0.0725):  # stringers along y
        obj.box(x0 + xc - 0.0725, x0 + xc + 0.0725, y0, y0 + W, t + 0.078, t + 0.1, uv)
    for yc, width in ((0.05, 0.1), (0.2225, 0.145), (W / 2, 0.1), (W - 0.2225, 0.145), (W - 0.05, 0.1)):
        obj.box(x0, x0 + L, y0 + yc - width / 2, y0 + yc + width / 2, t + 0.1, 0.144, uv)


def make_drum(path):
    # 24 facets are round enough at the distances the bench uses and keep the triangle count
    # (llvmpipe's per-triangle cost) low; the rolling rings are painted, not modelled.
    obj = Obj()
    obj.material("paint")
    r, h, segments = 0.286, 0.88, 24
    for i in range(segments):
        a0, a1 = 2 * math.pi * i / segments, 2 * math.pi * (i + 1) / segments
        c = [(r * math.cos(a0), r * math.sin(a0), 0.0), (r * math.cos(a1), r * math.sin(a1), 0.0),
             (r * math.cos(a1), r * math.sin(a1), h), (r * math.cos(a0), r * math.sin(a0), h)]
        am = 0.5 * (a0 + a1)
        obj.quad(c, (math.cos(am), math.sin(am), 0.0),
                 [(i / segments, 0.0), ((i + 1) / segments, 0.0), ((i + 1) / segments, 1.0), (i / segments, 1.0)])
    # Lid and bottom: one polygon each (assimp triangulates it), lid colour from the texture's corner.
    for z, normal, step in ((h, (0, 0, 1), 1), (0.0, (0, 0, -1), -1)):
        base_v, base_t = len(obj.v), len(obj.vt)
        order = list(range(segments))[::step]
        for i in order:
            a = 2 * math.pi * i / segments
            obj.v.append((r * math.cos(a), r * math.sin(a), z))
            obj.vt.append((0.95, 0.95))
        obj.vn.append(normal)
        n = len(obj.vn)
        obj.groups[-1][1].append([(base_v + k + 1, base_t + k + 1, n) for k in range(segments)])
    obj.write(path, "drum.mtl")
    write_mtl(path.replace(".obj", ".mtl"), [("paint", "drum.png")])


def main():
    carton_texture("carton.png")
    wood_texture("pallet.png")
    drum_texture("drum.png")

    carton = Obj()
    carton.material("cardboard")
    add_carton(carton, -0.3, 0.3, -0.2, 0.2, 0.0, 0.4)
    carton.write("carton.obj", "carton.mtl")
    write_mtl("carton.mtl", [("cardboard", "carton.png")])

    pallet = Obj()
    pallet.material("wood")
    add_pallet(pallet)
    pallet.write("pallet.obj", "pallet.mtl")
    write_mtl("pallet.mtl", [("wood", "pallet.png")])

    make_drum("drum.obj")

    # A pallet with two layers of 2 x 2 cartons (0.6 x 0.4 x 0.35 each).
    load = Obj()
    load.material("wood")
    add_pallet(load)
    load.material("cardboard")
    for layer in range(2):
        for ix in range(2):
            for iy in range(2):
                z0 = 0.144 + 0.35 * layer
                add_carton(load, -0.6 + 0.6 * ix, 0.6 * ix, -0.4 + 0.4 * iy, 0.4 * iy, z0, z0 + 0.35)
    load.write("stacked_load.obj", "stacked_load.mtl")
    write_mtl("stacked_load.mtl", [("wood", "pallet.png"), ("cardboard", "carton.png")])


if __name__ == "__main__":
    main()
