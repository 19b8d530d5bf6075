#!/usr/bin/env python3
"""Peer vectors for s2l2::envmap::mapping::Mapping::Perspective: Mitsuba 3's `perspective`
sensor (to_world = look_at(origin 0, target forward, up), fov_axis x, film W x H).

Run from the repository root with the peers' virtual environment (see peers.py):

    tests/reference/.venv/bin/python tests/reference/envmap_perspective.py

Writes tests/data/peer_mitsuba_perspective.csv: per row a camera (forward, up, fov in
degrees, W, H), a film position in continuous pixel coordinates (x, y) (pixel centres at
+0.5; Mitsuba's position_sample is (x / W, y / H)), Mitsuba's ray direction
sensor.sample_ray(...).d, and the camera's world-space y axis
(to_world @ (0, 1, 0), the `vertical` of Mitsuba's stokes integrator, whose Stokes x axis is
cross(ray.d, vertical)). Deterministic output.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from peers import mitsuba_setup  # noqa: E402

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data",
                   "peer_mitsuba_perspective.csv")

CAMERAS = [
    # forward, up, fov, W, H
    ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), 90.0, 64, 48),
    ((0.0, 0.0, -1.0), (0.0, 1.0, 0.0), 60.0, 32, 32),
    ((0.3, -0.8, 0.5), (0.1, 0.2, 1.0), 45.0, 40, 20),
    ((-0.2, 0.4, -0.9), (1.0, 0.0, 0.0), 120.0, 17, 31),
    ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0), 90.0, 16, 16),
]


def main():
    mi, dr, double, versions = mitsuba_setup()
    rows = []
    for fwd, up, fov, w, h in CAMERAS:
        sensor = mi.load_dict({
            "type": "perspective",
            "fov": fov,
            "fov_axis": "x",
            "to_world": mi.ScalarTransform4f().look_at(origin=[0, 0, 0], target=list(fwd),
                                                       up=list(up)),
            "film": {"type": "hdrfilm", "width": w, "height": h},
        })
        vert = sensor.world_transform() @ mi.ScalarVector3f(0, 1, 0)
        pts = [(0.5, 0.5), (w - 0.5, 0.5), (0.5, h - 0.5), (w - 0.5, h - 0.5),
               (w / 2, h / 2), (0.0, 0.0), (float(w), float(h)), (w * 0.3 + 0.5, h * 0.7),
               (w * 0.9, h * 0.15 + 0.5)]
        for x, y in pts:
            ray, _ = sensor.sample_ray(0.0, 0.5, mi.ScalarPoint2f(x / w, y / h),
                                       mi.ScalarPoint2f(0.5, 0.5))
            d = ray.d
            rows.append([*fwd, *up, fov, w, h, x, y, float(d[0]), float(d[1]), float(d[2]),
                         float(vert[0]), float(vert[1]), float(vert[2])])
    with open(OUT, "w") as f:
        f.write("# peer values from Mitsuba 3 perspective sensor.sample_ray; %s | "
                "regenerate: tests/reference/.venv/bin/python tests/reference/envmap_perspective.py"
                " | columns: fx,fy,fz,ux,uy,uz,fov_deg,W,H,x,y,dx,dy,dz,vx,vy,vz\n" % versions)
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")
    print("wrote", OUT, len(rows), "rows")


if __name__ == "__main__":
    main()
