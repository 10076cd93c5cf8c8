//! Seeded noise densities for materials made without yeast (sponge): Perlin gradient noise
//! summed in octaves (fBm), and Worley (cellular) noise whose cell walls become the
//! material. Plain Rust, no Vulkan; the same seed and parameters give the same bytes on every
//! machine and thread count (lattice values come from a hash of the seed and the lattice
//! point, not from a random stream).

use crate::error::Result;
use crate::model::noise::{NoiseKind, NoiseParams};
use crate::model::volume::Volume;

impl NoiseParams {
    /// Density in [0, 1] at volume point `p` (the unit cube) for `seed`.
    pub fn density(&self, p: [f64; 3], seed: u64) -> f32 {
        let q = p.map(|c| c * self.frequency);
        let v = match self.kind {
            NoiseKind::Perlin => self.fbm(q, seed),
            NoiseKind::Worley => {
                let walls = worley_f2_minus_f1(q, seed);
                let warp = if self.warp > 0.0 {
                    self.warp * self.fbm(q.map(|c| 2.0 * c), seed ^ 0x5bd1_e995)
                } else {
                    0.0
                };
                // Negated so that "above threshold" is material for both kinds.
                -(walls + warp)
            }
        };
        let t = match self.kind {
            NoiseKind::Perlin => self.threshold,
            NoiseKind::Worley => -self.threshold,
        };
        smoothstep(t - self.softness, t + self.softness, v) as f32
    }

    /// Sum of `octaves` Perlin octaves, normalised so that the amplitudes sum to 1.
    fn fbm(&self, p: [f64; 3], seed: u64) -> f64 {
        let (mut sum, mut amp, mut norm, mut f) = (0.0, 1.0, 0.0, 1.0);
        for o in 0..self.octaves {
            sum += amp * perlin(p.map(|c| c * f), seed.wrapping_add(u64::from(o)));
            norm += amp;
            amp *= self.gain;
            f *= self.lacunarity;
        }
        if norm > 0.0 {
            sum / norm
        } else {
            0.0
        }
    }
}

/// Hermite step from 0 at `a` to 1 at `b` (a step function when a == b).
fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    if b <= a {
        return if x >= a { 1.0 } else { 0.0 };
    }
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// SplitMix64 finaliser of the seed and an integer lattice point.
fn hash(seed: u64, i: [i64; 3]) -> u64 {
    let mut h = seed ^ 0x9e37_79b9_7f4a_7c15;
    for c in i {
        h = h.wrapping_add(c as u64).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        h ^= h >> 31;
    }
    h = h.wrapping_mul(0x94d0_49bb_1331_11eb);
    h ^ (h >> 29)
}

/// Improved Perlin noise (quintic fade, the 12 cube-edge gradients) in about [-1, 1].
pub fn perlin(p: [f64; 3], seed: u64) -> f64 {
    const GRAD: [[f64; 3]; 12] = [
        [1., 1., 0.],
        [-1., 1., 0.],
        [1., -1., 0.],
        [-1., -1., 0.],
        [1., 0., 1.],
        [-1., 0., 1.],
        [1., 0., -1.],
        [-1., 0., -1.],
        [0., 1., 1.],
        [0., -1., 1.],
        [0., 1., -1.],
        [0., -1., -1.],
    ];
    let cell = p.map(|c| c.floor());
    let f: [f64; 3] = std::array::from_fn(|a| p[a] - cell[a]);
    let fade = |t: f64| t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
    let u = f.map(fade);
    let mut corners = [0.0; 8];
    for (k, value) in corners.iter_mut().enumerate() {
        let o = [k & 1, (k >> 1) & 1, (k >> 2) & 1];
        let lattice = std::array::from_fn(|a| cell[a] as i64 + o[a] as i64);
        let g = GRAD[(hash(seed, lattice) % 12) as usize];
        *value = (0..3).map(|a| g[a] * (f[a] - o[a] as f64)).sum();
    }
    let lerp = |a: f64, b: f64, t: f64| a + t * (b - a);
    let x: [f64; 4] = std::array::from_fn(|k| lerp(corners[2 * k], corners[2 * k + 1], u[0]));
    let y = [lerp(x[0], x[1], u[1]), lerp(x[2], x[3], u[1])];
    lerp(y[0], y[1], u[2])
}

/// F2 − F1 of Worley noise with one jittered feature point per unit cell: 0 on the wall
/// between two cells, growing toward a cell's feature point.
pub fn worley_f2_minus_f1(p: [f64; 3], seed: u64) -> f64 {
    let cell = p.map(|c| c.floor() as i64);
    let (mut f1, mut f2) = (f64::INFINITY, f64::INFINITY);
    for k in 0..27 {
        let o = [k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1];
        let c: [i64; 3] = std::array::from_fn(|a| cell[a] + o[a]);
        let h = hash(seed, c);
        let jitter = [h, h >> 21, h >> 42].map(|b| (b & 0x1f_ffff) as f64 / 2_097_152.0);
        let d2: f64 = (0..3)
            .map(|a| (c[a] as f64 + jitter[a] - p[a]).powi(2))
            .sum();
        if d2 < f1 {
            f2 = f1;
            f1 = d2;
        } else if d2 < f2 {
            f2 = d2;
        }
    }
    f2.sqrt() - f1.sqrt()
}

/// A size³ density volume of `params` in the unit cube, computed on all cores.
pub fn generate(params: &NoiseParams, size: usize, seed: u64) -> Result<Volume> {
    params.validate()?;
    crate::gen::crumb::check_size(size)?;
    let mut volume = Volume::filled([size; 3], 0.0);
    let slab = size * size;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let per = size.div_ceil(threads).max(1);
    std::thread::scope(|s| {
        for (chunk, data) in volume.data.chunks_mut(per * slab).enumerate() {
            s.spawn(move || {
                for (i, v) in data.iter_mut().enumerate() {
                    let idx = chunk * per * slab + i;
                    let ijk = [idx % size, (idx / size) % size, idx / slab];
                    let p = ijk.map(|c| (c as f64 + 0.5) / size as f64);
                    *v = params.density(p, seed);
                }
            });
        }
    });
    Ok(volume)
}

#[cfg(test)]
mod tests;
