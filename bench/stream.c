/* STREAM-style copy and triad on one core: the independent check of the memory floor
 * that `s2l2 bench` measures (bench/peers.py builds this with `cc -O3 -fno-builtin` and
 * runs it).
 *
 * Written here after the kernels of McCalpin's STREAM benchmark (copy: c = a; triad:
 * a = b + s*c) with its conventions: arrays of doubles far larger than the last-level
 * cache, each kernel timed NTIMES times, bytes counted as STREAM
 * counts them (copy 16 B per element, triad 24 B: the bytes read and written, without
 * the write-allocate reads that the hardware adds). A third pass has the shape of our
 * memory floor for encode: 8 float streams read and 12 written at once (output k is a
 * copy of input k mod 8; 80 B per element counted), with all arrays at one page offset
 * (as our floor's) and staggered, to separate the cost of many concurrent streams and
 * of their placement from that of our loop. Unlike STREAM, which keeps the best time,
 * it reports the median of the NTIMES times: the statistic of our floors (s2l2 bench),
 * so that the two compare like with like. Prints one JSON object.
 *
 * Usage: stream [elements]   (default 20000000: 160 MB per array) */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define NTIMES 11

/* The median of the NTIMES times in t (sorted in place): the statistic our floors report. */
static double median(double *t) {
    for (int i = 1; i < NTIMES; i++)
        for (int j = i; j > 0 && t[j - 1] > t[j]; j--) {
            double x = t[j];
            t[j] = t[j - 1];
            t[j - 1] = x;
        }
    return t[NTIMES / 2];
}

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The 20-stream pass: separate restrict pointers, so that the compiler may vectorize it
 * (bench/peers.py builds with -O3) as our loop is. */
static void streams20(long m, const float *restrict a0, const float *restrict a1,
                      const float *restrict a2, const float *restrict a3,
                      const float *restrict a4, const float *restrict a5,
                      const float *restrict a6, const float *restrict a7, float *restrict o0,
                      float *restrict o1, float *restrict o2, float *restrict o3,
                      float *restrict o4, float *restrict o5, float *restrict o6,
                      float *restrict o7, float *restrict o8, float *restrict o9,
                      float *restrict o10, float *restrict o11) {
    for (long j = 0; j < m; j++) {
        o0[j] = a0[j];
        o1[j] = a1[j];
        o2[j] = a2[j];
        o3[j] = a3[j];
        o4[j] = a4[j];
        o5[j] = a5[j];
        o6[j] = a6[j];
        o7[j] = a7[j];
        o8[j] = a0[j];
        o9[j] = a1[j];
        o10[j] = a2[j];
        o11[j] = a3[j];
    }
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
    /* The 20-stream pass over floats: 8 inputs and 12 outputs of n/2 elements (a quarter
     * of the bytes of a double array above, 40 MB by default, 800 MB for the 20: also far
     * beyond the cache), twice: with every array at the same offset from a page boundary
     * (as large mallocs and Rust's Vec place them, and so our floor's slices), and with
     * array k moved 272·k floats (17 cache lines each) into its allocation. At one
     * offset the 20 streams share one L1 set (8 ways) and alias every 4 KiB. */
    long m = n / 2;
    float *base[20];
    for (int k = 0; k < 20; k++) {
        base[k] = malloc((m + 272 * 20) * sizeof(float));
        if (!base[k]) {
            fprintf(stderr, "stream: out of memory\n");
            return 1;
        }
    }
    double many[2];
    for (int staggered = 0; staggered < 2; staggered++) {
        float *in[8], *out[12];
        for (int k = 0; k < 8; k++) {
            in[k] = base[k] + (staggered ? 272 * k : 0);
            for (long j = 0; j < m; j++)
                in[k][j] = (float)k;
        }
        for (int k = 0; k < 12; k++) {
            out[k] = base[8 + k] + (staggered ? 272 * (8 + k) : 0);
            for (long j = 0; j < m; j++)
                out[k][j] = 0.0f;
        }
        double t_many[NTIMES];
        for (int k = 0; k < NTIMES; k++) {
            double t = now();
            streams20(m, in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7], out[0],
                      out[1], out[2], out[3], out[4], out[5], out[6], out[7], out[8], out[9],
                      out[10], out[11]);
            t_many[k] = now() - t;
        }
        for (int o = 0; o < 12; o++) {
            if (out[o][m / 2] != (float)(o % 8)) {
                fprintf(stderr, "stream: wrong results in the 20-stream pass\n");
                return 1;
            }
        }
        many[staggered] = 80.0 * (double)m / median(t_many) / 1e9;
    }
    const double s = 3.0;
    double t_copy[NTIMES], t_triad[NTIMES];
    for (int k = 0; k < NTIMES; k++) {
        double t = now();
        for (long j = 0; j < n; j++)
            c[j] = a[j];
        t_copy[k] = now() - t;
        t = now();
        for (long j = 0; j < n; j++)
            a[j] = b[j] + s * c[j];
        t_triad[k] = now() - t;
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
    printf("{\"elements\": %ld, \"times\": %d, \"copy_gb_per_s\": %.4f, \"triad_gb_per_s\": %.4f, "
           "\"streams20_same_offset_gb_per_s\": %.4f, \"streams20_gb_per_s\": %.4f}\n",
           n, NTIMES, 16.0 * (double)n / median(t_copy) / 1e9,
           24.0 * (double)n / median(t_triad) / 1e9, many[0], many[1]);
    free(a);
    free(b);
    free(c);
    for (int k = 0; k < 20; k++)
        free(base[k]);
    return 0;
}
