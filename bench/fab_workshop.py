#!/usr/bin/env python3
"""A Moving AI .map grid as a rail_planner workshop file, with a fleet.

The node reads only workshop YAML; the fab layouts in ../shared/data/fab are
.map grids. The grid goes into the workshop's raster form unchanged ('.'
track, anything else blocked), so station ids follow the raster rule
(row * width + column + 1), and the fleet is parked on distinct load ports
(track cells with exactly one track neighbour, the fab README's rule), the
same seed giving the same fleet. Written at run time to a temporary
directory: shared data is never copied into the repository.

    fab_workshop.py MAP OUT.yaml ROBOTS [--seed S] [--cell-m M] [--horizon-s H]
"""
import argparse
import random
import sys


def read_grid(path):
    """The rows of a Moving AI map (after its `map` line)."""
    with open(path) as f:
        lines = f.read().splitlines()
    try:
        start = lines.index("map") + 1
    except ValueError:
        sys.exit(f"{path}: no 'map' line, not a Moving AI map")
    header = dict(line.split(None, 1) for line in lines[:start - 1] if " " in line)
    rows = [r for r in lines[start:] if r]
    height, width = int(header["height"]), int(header["width"])
    if len(rows) != height or any(len(r) != width for r in rows):
        sys.exit(f"{path}: the grid is not {width} x {height}")
    return ["".join("." if c == "." else "@" for c in r) for r in rows]


def station_id(width, r, c):
    return r * width + c + 1


def load_ports(rows):
    """Station ids of the track cells with exactly one track neighbour."""
    height, width = len(rows), len(rows[0])
    ports = []
    for r in range(height):
        for c in range(width):
            if rows[r][c] != ".":
                continue
            n = sum(1 for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1))
                    if 0 <= r + dr < height and 0 <= c + dc < width and rows[r + dr][c + dc] == ".")
            if n == 1:
                ports.append(station_id(width, r, c))
    return ports


def fleet_homes(ports, robots, seed):
    if robots > len(ports):
        sys.exit(f"{robots} robots but only {len(ports)} load ports")
    return random.Random(seed).sample(ports, robots)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("map")
    ap.add_argument("out")
    ap.add_argument("robots", type=int)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--cell-m", type=float, default=1.0)
    ap.add_argument("--horizon-s", type=float, default=60.0)
    a = ap.parse_args()
    rows = read_grid(a.map)
    homes = fleet_homes(load_ports(rows), a.robots, a.seed)
    with open(a.out, "w") as f:
        f.write(f"name: fab_{a.robots}\n")
        # The track::Kinematics defaults, as the fab benchmarks use (1 m cells >= L_a + L_n).
        f.write("kinematics: {v_s: 1.0, v_g: 0.5, L_n: 0.5, L_a: 0.4, "
                "max_robots_per_segment: 4, turn_angle_deg: 30}\n")
        f.write(f"track:\n  raster:\n    cell_m: {a.cell_m}\n    rows: |\n")
        for r in rows:
            f.write(f"      {r}\n")
        f.write(f"session: {{horizon_s: {a.horizon_s}}}\n")
        f.write("fleet:\n")
        for i, home in enumerate(homes):
            f.write(f"  - {{id: {i + 1}, home: {home}, priority: {i % 3 + 1}}}\n")


if __name__ == "__main__":
    main()
