"""Write a SLAM-like occupancy grid as a ROS map_server map (YAML + PGM), and a scenario with robots on it.

    python tools/make_slam_map.py OUT_FOLDER [--robots 40] [--seed 1]

The map looks like what a SLAM package saves: rooms and corridors with walls a few cells thick and ragged,
speckle inside the rooms, furniture, and unknown (grey) cells outside what the robot saw. 0.05 m cells.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

CELL = 0.05
FREE, UNKNOWN, OCCUPIED = 254, 205, 0


def slam_image(seed: int = 1, size=(640, 480)) -> np.ndarray:
    """(rows, cols) uint8 pixels, top row first, as map_saver writes them."""
    from scipy.ndimage import binary_dilation, gaussian_filter

    rng = np.random.default_rng(seed)
    cols, rows = size
    seen = np.zeros((rows, cols), bool)
    walls = np.zeros((rows, cols), bool)
    # rooms on a 3 × 2 plan with a corridor between the rows of rooms
    rooms = []
    for r in range(2):
        for c in range(3):
            x0 = 40 + c * 190
            x1 = x0 + 180 + rng.integers(-10, 10)
            # the rooms' walls toward the corridor are its walls too
            y0, y1 = (40 + rng.integers(-10, 10), 218) if r == 0 else (262, 440 + rng.integers(-10, 10))
            rooms.append((x0, y0, x1, y1))
    corridor = (40, 215, 610, 265)
    for x0, y0, x1, y1 in rooms + [corridor]:
        seen[y0:y1, x0:x1] = True
    for x0, y0, x1, y1 in rooms:
        walls[y0:y0 + 3, x0:x1] = walls[y1 - 3:y1, x0:x1] = True
        walls[y0:y1, x0:x0 + 3] = walls[y0:y1, x1 - 3:x1] = True
        # a door 18 cells (0.9 m) wide toward the corridor
        door = x0 + rng.integers(30, 140)
        if y0 < 215:
            walls[y1 - 3:y1, door:door + 18] = False
        else:
            walls[y0:y0 + 3, door:door + 18] = False
        # furniture: a few boxes
        for _ in range(2):
            fx, fy = rng.integers(x0 + 30, x1 - 50), rng.integers(y0 + 30, y1 - 50)
            walls[fy:fy + rng.integers(8, 20), fx:fx + rng.integers(15, 35)] = True
    cx0, cy0, cx1, cy1 = corridor
    walls[:, cx0:cx0 + 3] |= (np.arange(rows)[:, None] >= cy0) & (np.arange(rows)[:, None] < cy1)
    walls[:, cx1 - 3:cx1] |= (np.arange(rows)[:, None] >= cy0) & (np.arange(rows)[:, None] < cy1)
    # ragged walls: a noisy dilation, and speckle
    noise = gaussian_filter(rng.random((rows, cols)), 1.5)
    walls = walls | (binary_dilation(walls) & (noise > 0.52))
    walls &= seen | binary_dilation(seen, iterations=2)
    speckle = (rng.random((rows, cols)) < 0.0015) & seen
    image = np.full((rows, cols), UNKNOWN, np.uint8)
    image[seen] = FREE
    image[walls | speckle] = OCCUPIED
    # the sensor saw a little way out of the doors' far sides: ragged edge of the known area
    edge = binary_dilation(seen, iterations=3) & ~seen & (noise > 0.5)
    image[edge] = FREE
    return image


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("--robots", type=int, default=40)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    from robpath.io import save_scenario
    from robpath.io.map_import import import_map
    from robpath.io.occupancy import write_pgm
    from robpath.model import RobotGroup, Target
    from robpath.model.parking import room_capacity

    os.makedirs(args.out, exist_ok=True)
    write_pgm(os.path.join(args.out, "office.pgm"), slam_image(args.seed))
    yaml_path = os.path.join(args.out, "office.yaml")
    with open(yaml_path, "w") as handle:
        handle.write(f"image: office.pgm\nresolution: {CELL}\norigin: [-12.0, -8.5, 0.0]\nnegate: 0\n"
                     "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n")
    out = os.path.join(args.out, "office-scenario.yaml")
    scenario = import_map(yaml_path, out, robot_radius=0.2)
    # robots start in the two left rooms and go to the far right rooms, to targets with room for every robot sent
    # there
    radius = 0.2
    while room_capacity(radius, 0.2) < args.robots - args.robots // 2:
        radius += 0.1
    targets = (Target(id="east-top", position=(26.5, 19.5), radius=round(radius, 1)),
               Target(id="east-bottom", position=(27.0, 6.5), radius=round(radius, 1)))
    robots = (RobotGroup(kind="random", count=args.robots // 2, area=(2.8, 15.8, 10.5, 21.5), target="east-bottom"),
              RobotGroup(kind="random", count=args.robots - args.robots // 2, area=(2.8, 2.8, 10.5, 8.0),
                         target="east-top"))
    scenario = scenario.with_(name="SLAM office", targets=targets, robots=robots)
    save_scenario(scenario, out)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
