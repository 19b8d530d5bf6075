"""OpenEXR's own write time for the channels of an EXR file (bench/exr_write.sh).

usage: python openexr_write.py IN.exr [RUNS]

Reads IN.exr (every channel, separately), then writes the same channels in f32 and in f16
with ZIP, PIZ, ZIPS, RLE and no compression, on 1 and 2 threads (OpenEXR.File's
num_threads), each synced to disk as s2l2's write is, best of RUNS, and prints a Markdown
table: compression, sample, size (MB), seconds on 1 and on 2 threads. Needs the `OpenEXR`
and `numpy` packages (pip).
"""

import os
import sys
import tempfile
import time

import numpy as np
import OpenEXR

path = sys.argv[1]
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 1
with OpenEXR.File(path, separate_channels=True) as f:
    channels = {k: np.ascontiguousarray(v.pixels) for k, v in f.channels().items()}
out = os.path.join(tempfile.gettempdir(), f"openexr-write-{os.getpid()}.exr")
methods = [("none", OpenEXR.NO_COMPRESSION), ("rle", OpenEXR.RLE_COMPRESSION),
           ("zips", OpenEXR.ZIPS_COMPRESSION), ("zip", OpenEXR.ZIP_COMPRESSION),
           ("piz", OpenEXR.PIZ_COMPRESSION)]
print(f"OpenEXR {OpenEXR.__version__} (Python binding), {len(channels)} channels of "
      f"{next(iter(channels.values())).shape[1]}x{next(iter(channels.values())).shape[0]}, best of {runs}\n")
print("| compression | sample | size (MB) | write, 1 thread (s) | write, 2 threads (s) |")
print("|---|---|---|---|---|")
for dtype, name in [(np.float32, "f32"), (np.float16, "f16")]:
    data = {k: v.astype(dtype) for k, v in channels.items()}
    for label, method in methods:
        times = []
        for threads in (1, 2):
            best = float("inf")
            for _ in range(runs):
                header = {"compression": method, "type": OpenEXR.scanlineimage}
                t = time.perf_counter()
                OpenEXR.File(header, data, num_threads=threads).write(out)
                # Synced, as s2l2's write (its file is on disk when the call returns).
                fd = os.open(out, os.O_RDONLY)
                os.fsync(fd)
                os.close(fd)
                best = min(best, time.perf_counter() - t)
            times.append(best)
        size = os.path.getsize(out) / 1e6
        print(f"| {label} | {name} | {size:.1f} | {times[0]:.2f} | {times[1]:.2f} |")
os.remove(out)
