#!/usr/bin/env python3
"""Reference outputs of polarsh, the authors' earlier Python package, for s2l2's tests of
polarsh's layouts (tests/data/polarsh/).

polarsh (https://github.com/KAIST-VCLAB/polarized-spherical-harmonics, BSD-3-Clause) is
not on PyPI. Clone it, then run from the repository root:

    git clone https://github.com/KAIST-VCLAB/polarized-spherical-harmonics /tmp/polarsh
    git -C /tmp/polarsh checkout 59382374052989f533ccce41dba952d1b39450d0
    python3 tests/reference/polarsh_fixtures.py /tmp/polarsh

The first run creates tests/reference/.venv-polarsh and installs polarsh's dependencies
from polarsh-requirements.txt (pinned; about 2 min), then re-runs itself there. It stops
unless the checkout is at the pinned commit. It takes about 5 s and writes (the same bytes
on every run):

* cathedral_64_s0.exr ... _s3.exr  polarsh's own cathedral_64 map, copied byte for byte:
                                   a 256x192 cross cube map (edge 64), one Stokes
                                   component per file (channels B, G, R), rendered by the
                                   authors with Mitsuba 3; the Stokes vectors are in
                                   polarsh's cube-map frames
* cathedral_64_theta_phi_s1.exr, _s2.exr
                                   the same map converted by polarsh itself to its θφ frames
                                   (StokesField.to_SphFF(ThetaPhiFrameField()), in f64),
                                   unfolded to the cross (envmap_unfold, zeros outside the
                                   faces) and written by polarsh's imwrite_Stk (OpenCV, f32);
                                   its s0 and s3 files are the input's, byte for byte (checked),
                                   so they are not kept
* cube_grid_4.csv                  polarsh's SphereGridCube(4) texel by texel: where
                                   envmap_unfold puts it in the 16x12 cross (x, y), its
                                   direction (polarsh stores the direction of travel, "s2m"),
                                   its cube-map frame (CubemapFrameField, vec2Fcube) and its
                                   θφ frame (ThetaPhiFrameField, sph2Ftp), first two columns

tests/envmap.rs and cli/tests/envmap.rs compare s2l2's cross mapping, its Stokes-set reader
and its frame conversion with these files.
"""

import argparse
import hashlib
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import peers  # noqa: E402  (the venv bootstrap; importing it has no side effects)

OUT = os.path.join(peers.ROOT, "tests", "data", "polarsh")
VENV = os.path.join(HERE, ".venv-polarsh")
REQ = os.path.join(HERE, "polarsh-requirements.txt")
COMMIT = "59382374052989f533ccce41dba952d1b39450d0"
REGEN = "python3 tests/reference/polarsh_fixtures.py POLARSH_CHECKOUT"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("checkout", help="a clone of KAIST-VCLAB/polarized-spherical-harmonics")
    args = ap.parse_args()
    checkout = os.path.abspath(args.checkout)
    head = subprocess.run(["git", "-C", checkout, "rev-parse", "HEAD"], check=True,
                          capture_output=True, text=True).stdout.strip()
    if head != COMMIT:
        sys.exit("polarsh checkout %s is at %s, not %s" % (checkout, head, COMMIT))
    peers.bootstrap(__file__, "S2L2_POLARSH_IN_VENV", venv=VENV, req=REQ)

    sys.path.insert(0, os.path.join(checkout, "polarsh"))
    import numpy as np
    import polarsh as psh

    os.makedirs(OUT, exist_ok=True)
    name = "cathedral_64_s%d.exr"
    for k in range(4):
        shutil.copyfile(str(psh.data_dir / (name % k)), os.path.join(OUT, name % k))

    # The frame conversion, by polarsh.
    stk = psh.StokesField.from_cubeimage(str(psh.data_dir / name))
    assert stk.shape_grid == (6, 64, 64) and stk.Stk.shape == (6, 64, 64, 3, 4)
    tp = stk.to_SphFF(stk.SphGrid.ThetaPhiFrameField())
    cross = psh.envmap_unfold(tp.Stk)
    assert cross.shape == (192, 256, 3, 4)
    theta_phi = os.path.join(OUT, "cathedral_64_theta_phi_s%d.exr")
    psh.imwrite_Stk(theta_phi, cross)
    back = psh.imread_Stk(theta_phi)
    assert np.array_equal(back, cross.astype(np.float32)), "polarsh's own round trip"
    # A frame change leaves s0 and s3 alone: polarsh writes those two files byte for byte
    # as its input's, so only s1 and s2 are kept (the tests read s0 and s3 from the input).
    for k in (0, 3):
        with open(theta_phi % k, "rb") as a, open(os.path.join(OUT, name % k), "rb") as b:
            assert a.read() == b.read(), "s%d changed by the frame change" % k
        os.remove(theta_phi % k)

    # The grid, texel by texel: where envmap_unfold puts each texel of the stack.
    edge = 4
    grid = psh.SphereGridCube(edge)
    ids = np.arange(1, 6 * edge * edge + 1, dtype=np.float64).reshape(6, edge, edge)
    where = psh.envmap_unfold(ids, fill=0.0)
    assert where.shape == (3 * edge, 4 * edge)
    f_cube = grid.CubemapFrameField().F
    f_tp = grid.ThetaPhiFrameField().F
    rows = []
    for y in range(3 * edge):
        for x in range(4 * edge):
            t = int(where[y, x])
            if t == 0:
                continue
            face, r, c = np.unravel_index(t - 1, (6, edge, edge))
            w = grid.vec[face, r, c]
            fc, ft = f_cube[face, r, c], f_tp[face, r, c]
            assert np.allclose(fc[:, 2], w) and np.allclose(ft[:, 2], w)
            rows.append([x, y, int(face)] + list(w) + list(fc[:, 0]) + list(fc[:, 1])
                        + list(ft[:, 0]) + list(ft[:, 1]))
    assert len(rows) == 6 * edge * edge
    header = ["x", "y", "face", "wx", "wy", "wz",
              "cube_x0", "cube_x1", "cube_x2", "cube_y0", "cube_y1", "cube_y2",
              "tp_x0", "tp_x1", "tp_x2", "tp_y0", "tp_y1", "tp_y2"]
    path = os.path.join(OUT, "cube_grid_4.csv")
    with open(path, "w") as f:
        f.write("# polarsh %s SphereGridCube(%d) in its %dx%d cross (envmap_unfold); "
                "faces in polarsh's stack order 0..5 = Up Left Front Right Back Down; "
                "w = direction of travel; frames: columns x, y (the third is w). "
                "Regenerate: %s\n" % (COMMIT[:7], edge, 4 * edge, 3 * edge, REGEN))
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(repr(float(v)) if i >= 3 else str(v) for i, v in enumerate(row))
                    + "\n")

    for f in sorted(os.listdir(OUT)):
        with open(os.path.join(OUT, f), "rb") as fh:
            print("%s  %s" % (hashlib.sha256(fh.read()).hexdigest()[:16], f))
    print("wrote", path, "(%d rows)" % len(rows))


if __name__ == "__main__":
    main()
