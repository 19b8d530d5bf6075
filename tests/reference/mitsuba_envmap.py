"""Renders the Mitsuba 3 fixture of the polarized environment-map tests (tests/data/envmap/).

Run from the repository root:

    tests/reference/.venv/bin/python tests/reference/mitsuba_envmap.py

Tested with mitsuba 3.9.1, drjit 1.x, numpy 2.x, variant scalar_spectral_polarized (the only
scalar polarized variant of the pip wheel). It takes a few seconds and writes:

* mitsuba_view_a.exr      view A, 48x32, hdrfilm component_format float32
* mitsuba_view_a_f16.exr  view A again, written by Mitsuba with the hdrfilm default float16
* mitsuba_view_b.exr      view B: same origin and fov, forward turned 6 deg about world z,
                          then rolled 30 deg about the new forward (resampling oracle)
* mitsuba_views.csv       per view: origin, Mitsuba's camera axes (to_world columns: "left",
                          "up", forward), x fov, size
* mitsuba_pixels.csv      pixel samples (a 6-pixel grid and every 5th interior plate or
                          sphere pixel): ray direction at the pixel centre (Mitsuba's
                          sensor.sample_ray), what it hits (scene.ray_intersect), the normal
                          there, and S0.R ... S3.B as read back by Mitsuba's own EXR reader
                          (mi.Bitmap -> numpy), printed as exact float32 reprs

The scene (world z up): an unpolarized, smoothly varying environment (envmap emitter from a
procedural 64x32 bitmap); an ideal linear polarizer plate (Mitsuba `polarizer`, theta = 0) facing
view A, its surface V axis (the absorbing axis, Mitsuba docs) turned POLARIZER_ANGLE_DEG from
A's "up" towards A's right, so its transmission axis is at POLARIZER_ANGLE_DEG from A's right
towards A's up; a gold (`conductor`, material Au) sphere, whose Fresnel reflection polarizes
the environment (s-polarization dominates: the electric field along d x n).

Region codes in mitsuba_pixels.csv: 0 = environment, 1 = plate, 2 = sphere whose mirror
direction sees the environment, 3 = sphere whose mirror direction sees the plate (polarized light
reflected by gold: elliptical, s3 != 0); a pixel gets a code only when the rays through a 5x5
grid over its footprint (corners included) all agree (an interior pixel, not mixed with its
surroundings by the box filter), else -1.
"""

import math
import os

import numpy as np

import drjit as dr
import mitsuba as mi

VARIANT = "scalar_spectral_polarized"
W, H = 48, 32
FOV_X = 50.0
SPP = 64
POLARIZER_ANGLE_DEG = 30.0
OUT = os.path.join(os.path.dirname(__file__), "..", "data", "envmap")


def normalize(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def rotate(v, axis, deg):
    """Rodrigues: v turned by deg about the unit axis (right-handed)."""
    a = math.radians(deg)
    axis = normalize(axis)
    v = np.asarray(v, dtype=np.float64)
    return (v * math.cos(a) + np.cross(axis, v) * math.sin(a)
            + axis * np.dot(axis, v) * (1 - math.cos(a)))


def env_bitmap():
    """A smooth, unpolarized sky-like latlong texture (rows = elevation)."""
    h, w = 32, 64
    img = np.zeros((h, w, 3), dtype=np.float32)
    for y in range(h):
        for x in range(w):
            u, v = (x + 0.5) / w, (y + 0.5) / h
            base = 0.4 + 0.6 * (1.0 - v)
            blob = 2.5 * math.exp(-((u - 0.3) ** 2 + (v - 0.35) ** 2) / 0.01)
            img[y, x] = [base * 0.8 + blob, base * 0.9 + 0.5 * blob, base * 1.1 + 0.2 * blob]
    return mi.Bitmap(img)


def camera(origin, forward, up):
    return mi.ScalarTransform4f().look_at(
        origin=[float(c) for c in origin],
        target=[float(c) for c in np.asarray(origin) + forward],
        up=[float(c) for c in up])


def scene_dict(to_world, component_format):
    o = np.zeros(3)
    f_a, up_a = VIEW_A
    right_a = normalize(np.cross(f_a, up_a))
    up_a = np.cross(right_a, f_a)
    # Plate: centre left of the optical axis of view A, normal towards the camera.
    alpha = math.radians(POLARIZER_ANGLE_DEG)
    u = math.cos(alpha) * right_a + math.sin(alpha) * up_a  # transmission axis (surface U)
    v = -math.sin(alpha) * right_a + math.cos(alpha) * up_a  # absorbing axis (surface V)
    n = np.cross(u, v)  # = -f_a
    c = o + 4.0 * (f_a - 0.33 * right_a)
    half = 0.75
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = half * u, half * v, n, c
    sphere_c = o + 5.0 * (f_a + 0.28 * right_a + 0.02 * up_a)
    return {
        "type": "scene",
        "integrator": {"type": "stokes", "integrator": {"type": "path", "max_depth": 6}},
        "sensor": {
            "type": "perspective", "fov": FOV_X, "fov_axis": "x", "to_world": to_world,
            "film": {"type": "hdrfilm", "width": W, "height": H, "rfilter": {"type": "box"},
                     "component_format": component_format},
            "sampler": {"type": "independent", "sample_count": SPP, "seed": 7},
        },
        "plate": {"type": "rectangle", "to_world": mi.ScalarTransform4f(m.tolist()),
                  "bsdf": {"type": "polarizer"}},
        "sphere": {"type": "sphere", "center": [float(x) for x in sphere_c], "radius": 0.9,
                   "bsdf": {"type": "conductor", "material": "Au"}},
        "env": {"type": "envmap", "bitmap": env_bitmap()},
    }, (u, v, n, c, half, sphere_c)


F_A = normalize([1.0, 0.25, 0.15])
VIEW_A = (F_A, np.array([0.0, 0.0, 1.0]))
F_B = rotate(F_A, [0, 0, 1], 6.0)
UP_B0 = np.cross(normalize(np.cross(F_B, [0, 0, 1])), F_B)
VIEW_B = (F_B, rotate(UP_B0, F_B, 30.0))


def render(name, view, component_format):
    mi.set_variant(VARIANT)
    to_world = camera(np.zeros(3), *view)
    d, geo = scene_dict(to_world, component_format)
    scene = mi.load_dict(d)
    mi.render(scene, seed=0)
    path = os.path.join(OUT, name)
    scene.sensors()[0].film().write(path)
    return scene, to_world, geo


def exact(x):
    return repr(float(np.float32(x)))


def main():
    os.makedirs(OUT, exist_ok=True)
    versions = "mitsuba %s, drjit %s, numpy %s, variant %s" % (
        mi.__version__, dr.__version__, np.__version__, VARIANT)
    views = []
    pixel_rows = []
    for name, view, fmt in [("mitsuba_view_a.exr", VIEW_A, "float32"),
                            ("mitsuba_view_a_f16.exr", VIEW_A, "float16"),
                            ("mitsuba_view_b.exr", VIEW_B, "float32")]:
        scene, to_world, geo = render(name, view, fmt)
        label = name[len("mitsuba_"):-len(".exr")]
        mat = np.array(to_world.matrix, dtype=np.float64)
        views.append((label, mat))
        if fmt == "float16":
            continue
        bmp = mi.Bitmap(os.path.join(OUT, name))
        names = [bmp.struct_()[i].name for i in range(bmp.channel_count())]
        arr = np.array(bmp, copy=False)
        stokes_names = ["S%d.%s" % (k, c) for k in range(4) for c in "RGB"]
        idx = [names.index(s) for s in stokes_names]
        sensor = scene.sensors()[0]

        ray_of = [None]

        def hit(px, py):
            ray, _ = sensor.sample_ray(0.0, 0.5, mi.Point2f(px / W, py / H), mi.Point2f(0.5, 0.5))
            ray_of[0] = ray
            return ray, scene.ray_intersect(ray)

        def region(si):
            if not si.is_valid():
                return 0
            if "LinearPolarizer" in str(si.shape.bsdf()):
                return 1
            # The sphere: does the mirror reflection see the plate?
            d = np.array([float(c) for c in ray_of[0].d])
            nn = np.array([float(c) for c in si.n])
            r = d - 2.0 * np.dot(d, nn) * nn
            rr = mi.Ray3f(si.p + 1e-4 * si.n, mi.Vector3f(*[float(c) for c in r]))
            return 3 if scene.ray_intersect(rr).is_valid() else 2

        for y in range(H):
            for x in range(W):
                corners = [region(hit(x + a / 4, y + b / 4)[1])
                           for a in range(5) for b in range(5)]
                ray, si = hit(x + 0.5, y + 0.5)
                code = region(si)
                if any(c != code for c in corners):
                    code = -1  # mixed pixel
                keep = (x % 6 == 1 and y % 6 == 1) or (code in (1, 2, 3) and (x + 2 * y) % 5 == 0)
                if not keep:
                    continue
                nrm = si.n if si.is_valid() else [0.0, 0.0, 0.0]
                vals = arr[y, x, idx]
                pixel_rows.append([label, x, y, code] + [float(c) for c in ray.d]
                                  + [float(c) for c in nrm] + [float(v) for v in vals])

    u, v, n, c, half, sphere_c = geo
    with open(os.path.join(OUT, "mitsuba_views.csv"), "w") as f:
        f.write("# camera of each view: Mitsuba's look_at to_world matrix columns: left (col 0), "
                "up (col 1), forward (col 2), origin (col 3); fov along x in degrees; size. "
                "%s | regenerate: tests/reference/.venv/bin/python "
                "tests/reference/mitsuba_envmap.py\n" % versions)
        f.write("# polarizer plate (view A facing): transmission axis (surface U) %s, "
                "absorbing axis (surface V) %s, at %g deg from view A's right towards its up\n"
                % (" ".join(exact(t) for t in u), " ".join(exact(t) for t in v),
                   POLARIZER_ANGLE_DEG))
        f.write("# columns: view,lx,ly,lz,ux,uy,uz,fx,fy,fz,ox,oy,oz,fov_x,width,height\n")
        for label, mat in views:
            cols = [mat[:3, j] for j in range(4)]
            f.write(",".join([label] + [exact(t) for col in cols for t in col]
                             + [repr(FOV_X), str(W), str(H)]) + "\n")
    with open(os.path.join(OUT, "mitsuba_pixels.csv"), "w") as f:
        f.write("# pixels of the Mitsuba fixture EXRs read back by Mitsuba (mi.Bitmap, by channel "
                "name) into numpy; ray = sensor.sample_ray through the pixel centre ((x+0.5)/W, "
                "(y+0.5)/H); region 0 env, 1 plate, 2 sphere seeing the env, "
                "3 sphere seeing the plate, -1 mixed; normal = 0 for env. "
                "%s | regenerate: tests/reference/.venv/bin/python "
                "tests/reference/mitsuba_envmap.py\n" % versions)
        f.write("# columns: view,x,y,region,dx,dy,dz,nx,ny,nz,"
                + ",".join("S%d.%s" % (k, ch) for k in range(4) for ch in "RGB") + "\n")
        for r in pixel_rows:
            f.write(",".join([r[0], str(r[1]), str(r[2]), str(r[3])]
                             + [exact(t) for t in r[4:]]) + "\n")
    print("wrote", OUT, len(pixel_rows), "pixel rows;", versions)


if __name__ == "__main__":
    main()
