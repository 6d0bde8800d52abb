#!/usr/bin/python3
"""Draws maps/demo_house.pgm, acslam's own 14 x 10 m demo flat (three rooms, a corridor with
doors, furniture), in map_server format (254 free, 0 occupied, 205 unknown; 0.05 m cells).
usage: scripts/make_demo_map.py OUT.pgm"""
import sys

W, H, RES = 300, 220, 0.05  # 15 x 11 m canvas; the flat spans [0.5, 14.5] x [0.5, 10.5] m
FREE, WALL, UNKNOWN = 254, 0, 205
img = [[UNKNOWN] * W for _ in range(H)]


def rect(x0, y0, x1, y1, v):
    """Fills [x0, x1) x [y0, y1) in metres (y up; image rows are flipped)."""
    for yy in range(int(round(y0 / RES)), int(round(y1 / RES))):
        for xx in range(int(round(x0 / RES)), int(round(x1 / RES))):
            if 0 <= xx < W and 0 <= yy < H:
                img[H - 1 - yy][xx] = v


rect(0.5, 0.5, 14.5, 10.5, FREE)
walls = [
    # outer walls
    (0.5, 0.5, 14.5, 0.65), (0.5, 10.35, 14.5, 10.5), (0.5, 0.5, 0.65, 10.5), (14.35, 0.5, 14.5, 10.5),
    # corridor y in [4.5, 6.0], doors in both walls
    (0.5, 4.35, 3.0, 4.5), (4.0, 4.35, 8.5, 4.5), (9.5, 4.35, 14.5, 4.5),
    (0.5, 6.0, 5.0, 6.15), (6.0, 6.0, 11.0, 6.15), (12.0, 6.0, 14.5, 6.15),
    # room dividers
    (6.0, 0.5, 6.15, 4.35), (8.5, 6.15, 8.65, 10.5),
    # furniture footprints: table, sideboard, shelf, sofa, bed, wardrobe
    (2.0, 1.5, 3.2, 2.3), (9.0, 1.2, 12.5, 1.8), (13.6, 2.0, 14.35, 4.0),
    (1.5, 8.0, 3.0, 9.0), (10.0, 8.5, 11.5, 9.5), (6.5, 8.8, 7.5, 10.35),
]
for w in walls:
    rect(*w, WALL)

with open(sys.argv[1], "wb") as f:
    f.write(b"P5\n# acslam demo_house\n%d %d\n255\n" % (W, H))
    for row in img:
        f.write(bytes(row))
