//! A resampling plan: the geometry of one resampling (which source texels each output texel
//! reads and with what multipliers) computed once, so that maps of the same mapping, field,
//! size and channels are resampled by the taps' sums alone.
//!
//! Of what [`resample`](super::resample) does per output texel, only the last step reads the
//! source's values: directions, pixel lookups, taps, their weights and, in the S2L2 method,
//! the gains `g_k` (module docs of [`super`]) depend on the two maps' mappings, fields and
//! sizes only. A [`Plan`] holds them per output texel (at most four taps: the bilinear and
//! nearest filters), 76 bytes per output texel, and [`Plan::apply`] sums the taps, the
//! same operations in the same order as the direct path, so the same bits. [`Plan::new`]
//! records the direct path's own lane pipeline (bilinear; per texel for nearest), so
//! building a plan costs about one `resample` of its maps. This is the split
//! OpenCV makes between `initUndistortRectifyMap` and `remap`; it pays where one geometry
//! is resampled many times (the frames of an animated sky, batches of training data).

use super::*;

/// One output texel's taps (the first `n`): source texel indices (row-major), normalized
/// weights, the S2L2 method's weighted gains, and the naive method's rotation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Entry {
    n: u32,
    at: [u32; 4],
    w: [f32; 4],
    gr: [f32; 4],
    gi: [f32; 4],
    turn: [f32; 2],
}

/// The geometry of resampling maps like one source to a `w × h` map in `to` (module docs).
///
/// ```
/// use s2l2::envmap::{resample::*, sky::Field, EnvMap, MapSpec, StokesImage};
/// let eq: MapSpec = "equirect".parse().unwrap();
/// let sky = |sun| Field::Rayleigh { sun }.render(eq, 64, 32, &["R", "G", "B"]).unwrap();
/// let to: MapSpec = "cube".parse().unwrap();
/// let opts = Options { threads: 1, ..Default::default() };
/// let plan = Plan::new(&sky([0.0, 0.6, 0.8]), to, 96, 16, opts).unwrap();
/// let mut dst = EnvMap::new(StokesImage::zeros(96, 16, &["R", "G", "B"]).unwrap(), to).unwrap();
/// // Each frame of a moving sun: the direct path's bits.
/// for sun in [[0.0, 0.6, 0.8], [0.6, 0.0, 0.8], [0.36, 0.48, 0.8]] {
///     let src = sky(sun);
///     plan.apply(&src, &mut dst).unwrap();
///     assert_eq!(dst, resample(&src, to, 96, 16, opts, None).unwrap());
/// }
/// // A source of another size is not the plan's.
/// let other = Field::Uniform { s3: 0.0 }.render(eq, 32, 16, &["R", "G", "B"]).unwrap();
/// assert!(matches!(plan.apply(&other, &mut dst), Err(ResampleError::NotPlanned { .. })));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    from: MapSpec,
    ws: usize,
    hs: usize,
    channels: Vec<String>,
    to: MapSpec,
    w: usize,
    h: usize,
    method: Method,
    threads: usize,
    entries: Vec<Entry>,
}

impl Plan {
    /// The plan of resampling maps of `src`'s spec, size and channels (its values are not
    /// read) to `w × h` in `to` with `opts` (its threads build the plan and apply it).
    /// [`ResampleError::PlanFilter`] for the box filter (more than four taps per texel);
    /// [`ResampleError::Image`] where the source has more than 2³² texels.
    pub fn new(
        src: &EnvMap,
        to: MapSpec,
        w: usize,
        h: usize,
        opts: Options,
    ) -> Result<Plan, ResampleError> {
        to.mapping
            .check_size(w, h)
            .map_err(ResampleError::Mapping)?;
        if opts.filter == Filter::Box {
            return Err(ResampleError::PlanFilter);
        }
        let (ws, hs) = (src.image.width(), src.image.height());
        let too_large = ResampleError::Image(ImageError::TooLarge);
        if ws as u64 * hs as u64 > 1 << 32 {
            return Err(too_large);
        }
        let len = w.checked_mul(h).ok_or(too_large.clone())?;
        let mut entries = Vec::new();
        entries.try_reserve_exact(len).map_err(|_| too_large)?;
        entries.resize(len, Entry::default());
        let build = Build::detected();
        let ctx = context(src, to, w, h, opts, build, false);
        for_rows(&mut entries, w, opts.threads, None, |j0, rows| {
            let job = Record {
                ctx: &ctx,
                j0,
                w,
                rows,
            };
            dispatch(build.level, job);
        });
        Ok(Plan {
            from: src.spec,
            ws,
            hs,
            channels: src.image.channels().to_vec(),
            to,
            w,
            h,
            method: opts.method,
            threads: opts.threads.max(1),
            entries,
        })
    }

    /// `src` resampled into `dst` by the plan, with [`resample`]'s bits for the plan's
    /// options: every texel of `dst` is written. `src` must have the spec, size and
    /// channels the plan was made for, and `dst` the plan's target spec and size and
    /// `src`'s channels, else [`ResampleError::NotPlanned`] (or
    /// [`ResampleError::Channels`]).
    pub fn apply(&self, src: &EnvMap, dst: &mut EnvMap) -> Result<(), ResampleError> {
        // The messages' descriptions, made only for an error.
        let have = |m: &EnvMap| format!("{} {}×{}", m.spec, m.image.width(), m.image.height());
        let shape = (src.spec, src.image.width(), src.image.height());
        if shape != (self.from, self.ws, self.hs) || src.image.channels() != self.channels {
            let source = format!("{} {}×{}", self.from, self.ws, self.hs);
            return Err(ResampleError::NotPlanned {
                planned: format!("source {source} {:?}", self.channels),
                found: format!("source {} {:?}", have(src), src.image.channels()),
            });
        }
        if (dst.spec, dst.image.width(), dst.image.height()) != (self.to, self.w, self.h) {
            return Err(ResampleError::NotPlanned {
                planned: format!("target {} {}×{}", self.to, self.w, self.h),
                found: format!("target {}", have(dst)),
            });
        }
        if dst.image.channels() != src.image.channels() {
            return Err(ResampleError::Channels {
                source: src.image.channels().to_vec(),
                target: dst.image.channels().to_vec(),
            });
        }
        self.apply_data(src.image.data(), dst.image.data_mut())
    }

    /// [`Plan::apply`] on the maps' interleaved data alone ([`StokesImage::data`]'s
    /// layout, the plan's channels): `src` of the plan's source size, `dst` of its target
    /// size, else [`ResampleError::NotPlanned`]. For data that lives elsewhere (a NumPy
    /// array, a GPU staging buffer), read and written in place.
    ///
    /// ```
    /// use s2l2::envmap::{resample::*, sky::Field, MapSpec};
    /// let eq: MapSpec = "equirect".parse().unwrap();
    /// let src = Field::Uniform { s3: 0.5 }.render(eq, 32, 16, &["Y"]).unwrap();
    /// let to: MapSpec = "cube".parse().unwrap();
    /// let opts = Options { threads: 1, ..Default::default() };
    /// let plan = Plan::new(&src, to, 48, 8, opts).unwrap();
    /// let mut out = vec![0.0f32; 48 * 8 * 4];
    /// plan.apply_data(src.image.data(), &mut out).unwrap();
    /// assert_eq!(out, resample(&src, to, 48, 8, opts, None).unwrap().image.data());
    /// assert!(plan.apply_data(src.image.data(), &mut out[4..]).is_err());
    /// ```
    pub fn apply_data(&self, src: &[f32], dst: &mut [f32]) -> Result<(), ResampleError> {
        let texel_len = 4 * self.channels.len();
        let (want_src, want_dst) = (self.ws * self.hs * texel_len, self.w * self.h * texel_len);
        if (src.len(), dst.len()) != (want_src, want_dst) {
            return Err(ResampleError::NotPlanned {
                planned: format!("source data of {want_src} floats and target data of {want_dst}"),
                found: format!("{} and {}", src.len(), dst.len()),
            });
        }
        let level = Level::detect();
        for_rows(dst, self.w * texel_len, self.threads, None, |j0, band| {
            let job = Sums {
                plan: self,
                data: src,
                j0,
                band,
            };
            dispatch(level, job);
        });
        Ok(())
    }

    /// The bytes the plan holds (76 per output texel).
    pub fn bytes(&self) -> usize {
        self.entries.len() * core::mem::size_of::<Entry>()
    }
}

/// Rows `j0…` (`rows`, `w` entries each) of a plan, recorded as [`Band::run`] fills a map's
/// rows: the bilinear filter through the lane pipeline ([`Ctx::block_lanes`], then
/// [`Ctx::record_lanes`]), other filters per texel ([`Ctx::entry`]).
struct Record<'a, 'b> {
    ctx: &'a Ctx<'b>,
    j0: usize,
    w: usize,
    rows: &'a mut [Entry],
}

impl Job for Record<'_, '_> {
    #[inline(always)]
    fn run(self, level: Level) {
        let Record { ctx, j0, w, rows } = self;
        let s2l2 = ctx.opts.method == Method::S2l2;
        let mut taps = [(0u32, 0u32, 0.0f32); MAX_TAPS];
        let starts: Vec<_> = (0..rows.len() / w)
            .map(|r| ctx.to_t.row(j0 + r, s2l2))
            .collect();
        if ctx.pipeline && ctx.opts.filter == Filter::Bilinear {
            let mut lanes = Lanes::new();
            for i0 in (0..w).step_by(BLOCK) {
                for (start, row) in starts.iter().zip(rows.chunks_exact_mut(w)) {
                    let n = (w - i0).min(BLOCK);
                    ctx.block_lanes(start, i0, n, &mut lanes, level);
                    ctx.record_lanes(start, i0, &mut row[i0..i0 + n], &lanes, &mut taps);
                }
            }
            return;
        }
        for (start, row) in starts.iter().zip(rows.chunks_exact_mut(w)) {
            for (i, e) in row.iter_mut().enumerate() {
                *e = ctx.entry(start, i, &mut taps);
            }
        }
    }
}

impl Ctx<'_> {
    /// The entries of texels `i0..i0 + out.len()` of row `start` from the lanes of
    /// [`Ctx::block_lanes`] (`s`): a live lane's four taps as [`Ctx::set_lane`] sums them,
    /// the others as [`Ctx::write_lanes`] leaves or computes them.
    #[inline(always)]
    fn record_lanes(
        &self,
        start: &RowStart,
        i0: usize,
        out: &mut [Entry],
        s: &Lanes,
        taps: &mut [Tap; MAX_TAPS],
    ) {
        let s2l2 = self.opts.method == Method::S2l2;
        for (l, e) in out.iter_mut().enumerate().take(LANES) {
            let lane = |a: &[[f32; LANES]; 4]| core::array::from_fn(|k| a[k][l]);
            *e = if s.live[l] {
                let (gr, gi, turn) = if s2l2 {
                    (lane(&s.gr), lane(&s.gi), [0.0; 2])
                } else {
                    let (c2, s2) = self.naive_angle(s.d.get(l));
                    ([0.0; 4], [0.0; 4], [c2, s2])
                };
                let at = core::array::from_fn(|k| s.at[k][l]);
                let w = lane(&s.gw);
                Entry {
                    n: 4,
                    at,
                    w,
                    gr,
                    gi,
                    turn,
                }
            } else if s.d.ok[l] && !s.fast[l] {
                let ct = if s2l2 {
                    core::array::from_fn(|m| s.ctt[m][l])
                } else {
                    [0.0; 10]
                };
                self.entry_at(i0 + l, start.j, s.d.get(l), &ct, taps)
            } else {
                Entry::default()
            };
        }
    }

    /// Output texel `i` of row `start`: its taps as [`Ctx::texel`] computes them (zero taps
    /// where it leaves the texel zero), the multipliers [`Ctx::accumulate`] uses.
    fn entry(&self, start: &RowStart, i: usize, taps: &mut [Tap; MAX_TAPS]) -> Entry {
        let Some((d, ct)) = self.target(start, i) else {
            return Entry::default();
        };
        self.entry_at(i, start.j, d, &ct, taps)
    }

    /// [`Ctx::entry`] of texel `(i, j)` at viewing direction `d`, where the target's `c_m`
    /// are `ct` (S2L2 method).
    #[inline(always)]
    fn entry_at(
        &self,
        i: usize,
        j: usize,
        d: [f32; 3],
        ct: &Coeffs,
        taps: &mut [Tap; MAX_TAPS],
    ) -> Entry {
        let Some((n, inv)) = self.collect(i, j, d, taps) else {
            return Entry::default();
        };
        let ws = self.src.image.width() as u32;
        let mut e = Entry {
            n: n as u32,
            ..Entry::default()
        };
        let s2l2 = self.opts.method == Method::S2l2;
        let ctp = turned(ct);
        for (k, &(ti, tj, wt)) in taps[..n].iter().enumerate() {
            // Exact: the plan's source has at most 2³² texels (`Plan::new`).
            e.at[k] = tj * ws + ti;
            if s2l2 {
                (e.w[k], e.gr[k], e.gi[k]) = self.tap_gain(ct, &ctp, ti, tj, wt * inv);
            } else {
                e.w[k] = wt * inv;
            }
        }
        if !s2l2 {
            let (c2, s2) = self.naive_angle(d);
            e.turn = [c2, s2];
        }
        e
    }
}

/// How many texels ahead [`Sums`] prefetches the taps.
const AHEAD: usize = 16;

/// Output rows `j0…` (`band`) of [`Plan::apply`], from the source's values `data`.
struct Sums<'a> {
    plan: &'a Plan,
    data: &'a [f32],
    j0: usize,
    band: &'a mut [f32],
}

impl Job for Sums<'_> {
    #[inline(always)]
    fn run(self, level: Level) {
        match self.plan.channels.len() {
            1 => self.sums::<4>(level),
            3 => self.sums::<12>(level),
            _ => self.sums::<0>(level),
        }
    }
}

impl Sums<'_> {
    /// The band's texels, `L = 4 · channels` floats each (or any number where `L = 0`):
    /// four S2L2 taps through the AVX sums of [`Ctx::set_lane`], others as
    /// [`Ctx::accumulate`] adds them into zeros.
    #[inline(always)]
    fn sums<const L: usize>(self, level: Level) {
        let Sums {
            plan,
            data,
            j0,
            band,
        } = self;
        let len = 4 * plan.channels.len();
        let entries = &plan.entries[j0 * plan.w..][..band.len() / len];
        let texels: &[[f32; L]] = if L > 0 { data.as_chunks::<L>().0 } else { &[] };
        for (t, (e, out)) in entries.iter().zip(band.chunks_exact_mut(len)).enumerate() {
            // The taps of the texel `AHEAD` on, asked of the cache (a hint).
            if let Some(f) = entries.get(t + AHEAD) {
                prefetch_pairs(data, len, [f.at[0], f.at[2]]);
            }
            if L > 0 && plan.method == Method::S2l2 && e.n == 4 {
                let taps = e.at.map(|a| &texels[a as usize]);
                if avx_sum::<L>(level, out, taps, e.w, e.gr, e.gi) {
                    continue;
                }
            }
            out.fill(0.0);
            for k in 0..e.n as usize {
                let px = &data[e.at[k] as usize * len..][..len];
                match plan.method {
                    Method::S2l2 => add_s2l2(out, px, e.w[k], e.gr[k], e.gi[k]),
                    Method::Naive => add_plain(out, px, e.w[k]),
                }
            }
            if plan.method == Method::Naive && e.n > 0 {
                turn(out, (e.turn[0], e.turn[1]));
            }
        }
    }
}
