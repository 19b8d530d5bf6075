/* STREAM-style copy and triad on one core: the independent check of the memory floor
 * that `s2l2 bench` measures (bench/peers.py builds this with `cc -O2` and runs it).
 *
 * Written here after the kernels of McCalpin's STREAM benchmark (copy: c = a; triad:
 * a = b + s*c) with its conventions: arrays of doubles far larger than the last-level
 * cache, each kernel timed NTIMES times, the best time kept, bytes counted as STREAM
 * counts them (copy 16 B per element, triad 24 B: the bytes read and written, without
 * the write-allocate reads that the hardware adds). Prints one JSON object.
 *
 * Usage: stream [elements]   (default 20000000: 160 MB per array) */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define NTIMES 10

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    long n = argc > 1 ? atol(argv[1]) : 20000000L;
    if (n < 1000) {
        fprintf(stderr, "stream: at least 1000 elements\n");
        return 2;
    }
    double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b), *c = malloc(n * sizeof *c);
    if (!a || !b || !c) {
        fprintf(stderr, "stream: out of memory\n");
        return 1;
    }
    for (long j = 0; j < n; j++) {
        a[j] = 1.0;
        b[j] = 2.0;
        c[j] = 0.0;
    }
    const double s = 3.0;
    double best_copy = 1e30, best_triad = 1e30;
    for (int k = 0; k < NTIMES; k++) {
        double t = now();
        for (long j = 0; j < n; j++)
            c[j] = a[j];
        t = now() - t;
        if (t < best_copy)
            best_copy = t;
        t = now();
        for (long j = 0; j < n; j++)
            a[j] = b[j] + s * c[j];
        t = now() - t;
        if (t < best_triad)
            best_triad = t;
    }
    /* Check the arithmetic as STREAM does: after k rounds a = b + s*a_prev, c = a_prev. */
    double want = 1.0;
    for (int k = 0; k < NTIMES; k++)
        want = 2.0 + s * want;
    double err = 0.0;
    for (long j = 0; j < n; j += n / 1000) {
        double d = a[j] - want;
        err += d < 0 ? -d : d;
    }
    if (err > 1e-6 * want) {
        fprintf(stderr, "stream: wrong results (%g)\n", err);
        return 1;
    }
    printf("{\"elements\": %ld, \"times\": %d, \"copy_gb_per_s\": %.4f, \"triad_gb_per_s\": %.4f}\n",
           n, NTIMES, 16.0 * (double)n / best_copy / 1e9, 24.0 * (double)n / best_triad / 1e9);
    free(a);
    free(b);
    free(c);
    return 0;
}
