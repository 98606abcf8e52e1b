#!/usr/bin/env python3
"""A plan of one bin holding N boxes (default 200000, the largest order) for timing pictures:
`bench/picture_plan.py [N [X Y Z]] > plan.json; time jampacker render plan.json -o bin.png`
(bin X x Y x Z mm, default 12000 x 2400 x 2600: a container; the boxes fill it row by row,
layer by layer, so a deep bin means many boxes along each view ray)
(docs/benchmarks.md "Pictures"). Boxes of 3 kinds, mixed long and short, in layers with their
sequence bottom-up; skus cycle over 40 names, so the legend is full."""

import json
import random
import sys


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 200000
    rng = random.Random(13)
    bin_size = [int(v) for v in sys.argv[2:5]] if len(sys.argv) > 4 else [12000, 2400, 2600]
    kinds = [(40, 20, 20), (20, 20, 20), (60, 20, 20)]  # along x: short, cube, long
    placements, x, y, z = [], 0, 0, 0
    while len(placements) < n:
        dx, dy, dz = rng.choice(kinds)
        if x + dx > bin_size[0]:
            x, y = 0, y + 20
        if y + dy > bin_size[1]:
            x, y, z = 0, 0, z + 20
        if z + dz > bin_size[2]:
            raise SystemExit("the bin is full at %d boxes" % len(placements))
        placements.append({"sku": "S%02d" % (len(placements) % 40), "unit": len(placements),
                           "position": [x, y, z], "size": [dx, dy, dz],
                           "sequence": len(placements)})
        x += dx
    json.dump({"order_id": "BENCH", "units": "mm",
               "bins": [{"index": 0, "size": bin_size, "placements": placements}]}, sys.stdout)


if __name__ == "__main__":
    main()
