//! Phase 2's lookup: the proposals kept this round, in a small open-addressing table keyed
//! by bucket (edge s + 1, so two cells in one bucket are within s of each other and a bucket
//! holds at most one kept proposal). Each slot carries its round, so nothing is cleared
//! between rounds. The table has twice as many slots as there are particles (at most half
//! full), a few MiB at most, so it stays in cache where a grid of buckets over the whole
//! volume (128 MiB at 512³) missed on nearly every probe.

use super::super::grow::GrowConfig;

/// The kept proposals of the current round.
pub(super) struct Kept {
    edge: usize,
    per_axis: usize,
    mask: usize,
    /// [round, bucket, cell]; round 0 (never a round) marks a slot never used.
    slot: Vec<[u32; 3]>,
}

impl Kept {
    /// A table for rounds of at most `particles` proposals on an n³ grid at separation s.
    pub(super) fn new(n: usize, s: u32, particles: usize) -> Self {
        let edge = s as usize + 1;
        let (per_axis, cap) = if s == 0 {
            (0, 0)
        } else {
            (
                n.div_ceil(edge),
                (2 * particles).next_power_of_two().max(64),
            )
        };
        Kept {
            edge,
            per_axis,
            mask: cap.saturating_sub(1),
            slot: vec![[0; 3]; cap],
        }
    }

    fn home(&self, bucket: u32) -> usize {
        (u64::from(bucket).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 32) as usize & self.mask
    }

    /// Keeps `h` in round `round` unless a proposal kept this round lies within `s` of it.
    pub(super) fn keep(&mut self, cfg: &GrowConfig, h: u32, round: u32) -> bool {
        let s = cfg.separation as usize;
        let c = cfg.coords(h);
        let e = self.edge;
        let lo = c.map(|v| v.saturating_sub(s) / e);
        let hi = c.map(|v| (v + s).min(cfg.n - 1) / e);
        let pa = self.per_axis;
        for bz in lo[2]..=hi[2] {
            for by in lo[1]..=hi[1] {
                for bx in lo[0]..=hi[0] {
                    let bucket = ((bz * pa + by) * pa + bx) as u32;
                    if let Some(o) = self.find(bucket, round) {
                        let q = cfg.coords(o);
                        if (0..3).all(|a| c[a].abs_diff(q[a]) <= s) {
                            return false;
                        }
                    }
                }
            }
        }
        let b = c.map(|v| v / e);
        let bucket = ((b[2] * pa + b[1]) * pa + b[0]) as u32;
        let mut i = self.home(bucket);
        while self.slot[i][0] == round {
            i = (i + 1) & self.mask;
        }
        self.slot[i] = [round, bucket, h];
        true
    }

    /// The cell kept in `bucket` this round, if any.
    fn find(&self, bucket: u32, round: u32) -> Option<u32> {
        let mut i = self.home(bucket);
        loop {
            let [r, b, h] = self.slot[i];
            if r != round {
                return None;
            }
            if b == bucket {
                return Some(h);
            }
            i = (i + 1) & self.mask;
        }
    }
}
