#!/usr/bin/env python3
"""How well the moving-object filter (src/walkable/dynamic.rs) finds people.

The simulator `../shared/bench/simscan.py` colours the points it takes of a
walking person RGB (60, 80, 160) when the cloud's point format has colour
(some seeds of `--scene R` do). This script voxelises such a cloud on the
dataset's grid and compares with `indoor.voxel.dynamic` after a run:

    .venv-score/bin/python scripts/dynamic-check.py DATASET SIM_DIR

prints the voxels holding only person points, how many of them the filter
took as moving, and how many voxels without any person point it took as
moving (static surfaces it wrongly left out of the occupancy). Uses
DATABASE_URL (default: database indoorload_random on the local server).
"""
import glob
import os
import sys

import laspy
import numpy as np
import psycopg

PERSON = (60 * 257, 80 * 257, 160 * 257)


def key(i, j, k):
    return (int(i) << 42) + (int(j) << 21) + int(k)


def main():
    dataset, sim = sys.argv[1], sys.argv[2]
    cloud = sorted(glob.glob(os.path.join(sim, "cloud.la?")))[0]
    las = laspy.read(cloud)
    if "red" not in las.point_format.dimension_names:
        print(f"{dataset}: {cloud} has no colour; nothing to check")
        return
    url = os.environ.get("DATABASE_URL", "postgresql://postgres@127.0.0.1:5432/indoorload_random")
    with psycopg.connect(url) as con:
        cur = con.cursor()
        cur.execute("SELECT id, origin_x, origin_y, origin_z, voxel_size FROM indoor.dataset WHERE name = %s", (dataset,))
        row = cur.fetchone()
        if row is None:
            sys.exit(f"dataset {dataset!r} not found")
        did, ox, oy, oz, size = row
        pts = np.vstack([las.x, las.y, las.z]).T
        ijk = np.floor((pts - [ox, oy, oz]) / size).astype(np.int64)
        keys = (ijk[:, 0] << 42) + (ijk[:, 1] << 21) + ijk[:, 2]
        person = (np.asarray(las.red) == PERSON[0]) & (np.asarray(las.green) == PERSON[1]) & (np.asarray(las.blue) == PERSON[2])
        with_person = set(np.unique(keys[person]).tolist())
        with_other = set(np.unique(keys[~person]).tolist())
        cur.execute("SELECT i, j, k, dynamic FROM indoor.voxel WHERE dataset_id = %s", (did,))
        people = found = static_moving = 0
        for i, j, k, dynamic in cur:
            kk = key(i, j, k)
            only_person = kk in with_person and kk not in with_other
            people += only_person
            found += only_person and dynamic
            static_moving += dynamic and kk not in with_person
    print(f"{dataset}: person-only voxels {people}, taken as moving {found}; static voxels taken as moving {static_moving}")


if __name__ == "__main__":
    main()
