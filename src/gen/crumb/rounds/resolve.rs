//! Phase 2's lookup: the proposals kept this round, in a small open-addressing table keyed
//! by bucket, a cube of 4(s + 1) voxels on a side (rounded up to a power of two). The cube of radius s around a proposal
//! meets one or two buckets along each axis (1.95 on average at s = 1, against 8 with
//! buckets of edge s + 1), and a bucket holds few proposals (tens of thousands of particles
//! in 512³ voxels: 0.2 per bucket), so a test probes two or three slots. Each slot carries
//! its round, so nothing is cleared between rounds. The table has at least twice as many
//! slots as there are particles (at most half full), a few MiB at most, so it stays in cache
//! where a grid of buckets over the whole volume (128 MiB at 512³) missed on nearly every
//! probe.

use super::super::grid::prefetch;
use super::super::grow::GrowConfig;

/// The kept proposals of the current round.
pub(super) struct Kept {
    /// log2 of the bucket's edge.
    shift: u32,
    per_axis: usize,
    mask: usize,
    /// [round, x | y << 10 | z << 20]; round 0 (never a round) marks a slot unused.
    slot: Vec<[u32; 2]>,
}

/// Voxel coordinates in one word (a grid edge is at most 1024).
fn pack(c: [usize; 3]) -> u32 {
    (c[0] | c[1] << 10 | c[2] << 20) as u32
}

fn unpack(p: u32) -> [usize; 3] {
    [0, 10, 20].map(|shift| (p >> shift) as usize & 1023)
}

impl Kept {
    /// A table for rounds of at most `particles` proposals on an n³ grid at separation s.
    pub(super) fn new(n: usize, s: u32, particles: usize) -> Self {
        debug_assert!(n <= 1024, "coordinates are packed in 10 bits");
        // A power of two, so that a bucket is a shift away from a voxel.
        let edge = (4 * (s as usize + 1)).next_power_of_two();
        let (per_axis, cap) = if s == 0 {
            (0, 0)
        } else {
            (
                n.div_ceil(edge),
                (2 * particles).next_power_of_two().max(64),
            )
        };
        Kept {
            shift: edge.trailing_zeros(),
            per_axis,
            mask: cap.saturating_sub(1),
            slot: vec![[0; 2]; cap],
        }
    }

    fn home(&self, bucket: u32) -> usize {
        (u64::from(bucket).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 32) as usize & self.mask
    }

    fn bucket(&self, b: [usize; 3]) -> u32 {
        let pa = self.per_axis;
        ((b[2] * pa + b[1]) * pa + b[0]) as u32
    }

    /// Whether `f` holds for any bucket the cube of radius s around `c` meets.
    fn any_bucket(&self, cfg: &GrowConfig, c: [usize; 3], mut f: impl FnMut(u32) -> bool) -> bool {
        let s = cfg.separation as usize;
        let e = self.shift;
        let lo = c.map(|v| v.saturating_sub(s) >> e);
        let hi = c.map(|v| (v + s).min(cfg.n - 1) >> e);
        for bz in lo[2]..=hi[2] {
            for by in lo[1]..=hi[1] {
                for bx in lo[0]..=hi[0] {
                    if f(self.bucket([bx, by, bz])) {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// Keeps `h` in round `round` unless a proposal kept this round lies within `s` of it.
    pub(super) fn keep(&mut self, cfg: &GrowConfig, h: u32, round: u32) -> bool {
        let s = cfg.separation as usize;
        let c = cfg.coords(h);
        if self.any_bucket(cfg, c, |b| self.near(b, round, c, s)) {
            return false;
        }
        let bucket = self.bucket(c.map(|v| v >> self.shift));
        let mut i = self.home(bucket);
        while self.slot[i][0] == round {
            i = (i + 1) & self.mask;
        }
        self.slot[i] = [round, pack(c)];
        true
    }

    /// Fetches the home slots [`Self::keep`] of `h` will read first.
    pub(super) fn prefetch(&self, cfg: &GrowConfig, h: u32) {
        self.any_bucket(cfg, cfg.coords(h), |b| {
            prefetch(&self.slot[self.home(b)]);
            false
        });
    }

    /// Whether a proposal kept this round in `bucket` lies within `s` of `c`. A bucket's
    /// entries all lie between its home slot and the next slot not of this round (nothing
    /// is removed within a round). Entries of other buckets met on the way are tested too:
    /// any kept proposal within s is a conflict, so the slot need not say its bucket.
    fn near(&self, bucket: u32, round: u32, c: [usize; 3], s: usize) -> bool {
        let mut i = self.home(bucket);
        loop {
            let [r, q] = self.slot[i];
            if r != round {
                return false;
            }
            let q = unpack(q);
            if (0..3).all(|a| c[a].abs_diff(q[a]) <= s) {
                return true;
            }
            i = (i + 1) & self.mask;
        }
    }
}
