//! Crust compression: why cells near the crust lie flat along it, and the step that makes
//! them so.
//!
//! In the oven the crust sets first while the interior keeps expanding (oven spring), so the
//! outer cells are pressed against the set crust: they come out flattened along the crust's
//! normal and elongated along the crust, while the centre cells stay rounder and a little
//! larger. Growth guided by a flow does not give that on its own, so it is applied after
//! growth as a smooth, monotone, invertible remap of the grown field along the crust normal.
//!
//! Output depth d below the crust's inner face (the outline's depth less the crust layer's
//! thickness t, which is left as grown) samples the grown field at source depth s(d), with
//!
//!   s'(d) = a + (g − a)·φ(d/b),   φ(u) = 1 − (3u² − 2u³) on [0, 1], 0 beyond,
//!   a = (D − g·b/2) / (D − b/2),
//!
//! g = `crust_compression`, b = `crust_band`, D the depth of the centre below the inner face.
//! Just under the crust s'(0) = g: cells there come out g times thinner along the normal and
//! unchanged along the crust; the compression eases off smoothly (C¹) over the band, and the
//! interior is expanded by 1/a about the centre so that the whole grown field still fits
//! (s(0) = 0, s(D) = D): the rising interior that did the pressing. b is capped at D/g, which
//! keeps a ≥ ½ and s strictly increasing.
//!
//! Gas cells compress, dough does not: the new density is the grown density averaged over
//! the output voxel's footprint in the grown field (trilinear samples at most one voxel apart
//! along each compressed direction, so no wall falls between samples), times the local
//! compression, clamped to [0, 1]. Walls keep their dough; cells lose their air, and the
//! crumb under the crust comes out denser, as it does in real bread.
//!
//! The outline is the scene's `[crust] shape`: a cylinder around z is compressed radially; a
//! box along each axis near its faces; a loaf along x near its sides, along z near its ends
//! and along y between its flat bottom and its domed top (on the dome's shoulders, where the
//! true normal is oblique, the x and y maps together approximate it). Without a crust
//! nothing is pressed, and the field is left as grown.

use crate::model::scene::{Crust, CrustShape};
use crate::model::volume::Volume;
use rayon::prelude::*;

/// The crust the interior is pressed against, in volume space: the scene's `[crust]`
/// shape, dome and thickness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outline {
    pub shape: CrustShape,
    /// Height of the loaf's dome ([`crate::model::shape::crust_depth`]).
    pub dome: f64,
    /// Depth of the crust layer below the outline.
    pub thickness: f64,
}

impl Default for Outline {
    /// The default scene's crust: a cylinder around z.
    fn default() -> Self {
        Outline::of(&Crust::default())
    }
}

impl Outline {
    /// The outline of a scene's `[crust]`.
    pub fn of(crust: &Crust) -> Outline {
        Outline {
            shape: crust.shape,
            dome: f64::from(crust.dome),
            thickness: f64::from(crust.thickness),
        }
    }

    /// Does [`compress`] with compression `g` over band `b` change the field?
    pub fn presses(&self, g: f64, b: f64) -> bool {
        self.shape != CrustShape::None && g > 1.0 && b > 0.0
    }
}

/// The depth remap s(d): compression `g` at the crust's inner face over a band `b` below a
/// crust layer `t` deep (volume units). The crust layer itself is left as grown.
#[derive(Clone, Copy, Debug)]
pub struct Profile {
    pub g: f64,
    pub b: f64,
    pub t: f64,
}

impl Profile {
    /// (s(d), s'(d)) below an outline whose centre lies at depth `centre`; the identity
    /// outside the outline (d ≤ 0), in the crust layer and at the centre.
    pub fn at(&self, d: f64, centre: f64) -> (f64, f64) {
        let t = self.t.clamp(0.0, 0.5 * centre);
        if d <= t || d >= centre {
            return (d, 1.0);
        }
        let (d, big_d) = (d - t, centre - t);
        let b = self.b.min(big_d / self.g);
        let a = (big_d - self.g * b / 2.0) / (big_d - b / 2.0);
        let u = (d / b).min(1.0);
        let phi = 1.0 - u * u * (3.0 - 2.0 * u);
        // ∫₀ᵘ φ = u − u³ + u⁴/2, ½ at u = 1.
        let big_phi = u - u.powi(3) + 0.5 * u.powi(4);
        (
            t + a * d + (self.g - a) * b * big_phi,
            a + (self.g - a) * phi,
        )
    }

    /// The slope of s deep inside (1: the interior is left as grown).
    pub fn interior_slope(&self, centre: f64) -> f64 {
        self.at(centre * (1.0 - 1e-9), centre).1
    }

    /// A coordinate t in [lo, hi] with crust at both ends: (source t, compression along t).
    fn two_sided(&self, x: f64, lo: f64, hi: f64) -> (f64, f64) {
        if !(lo..=hi).contains(&x) {
            return (x, 1.0);
        }
        let half = 0.5 * (hi - lo);
        if x - lo <= half {
            let (s, ds) = self.at(x - lo, half);
            (lo + s, ds)
        } else {
            let (s, ds) = self.at(hi - x, half);
            (hi - s, ds)
        }
    }
}

/// Where an output point samples the grown field, and the directions (unit, volume space)
/// along which the map compresses, with the compression factor (> 1).
#[derive(Clone, Copy)]
struct Footprint {
    src: [f64; 3],
    dirs: [([f64; 3], f64); 3],
    count: usize,
}

impl Footprint {
    fn push(&mut self, dir: [f64; 3], j: f64) {
        if j > 1.0 {
            self.dirs[self.count] = (dir, j);
            self.count += 1;
        }
    }
}

const AXES: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// Top of the loaf's outline above x (volume space): its dome.
fn loaf_top(dome: f64, x: f64) -> f64 {
    let e = ((x - 0.5) / 0.5).clamp(-1.0, 1.0);
    1.0 - dome + dome * (1.0 - e * e).sqrt()
}

/// The footprint of point `p`. A box's and a loaf's z map depends on z alone and is pushed
/// last, so `with_z` false leaves it out, for [`z_axis`] to add ([`press`] reuses the rest
/// along a column of constant x and y); a cylinder's does not depend on z.
fn footprint(outline: &Outline, prof: &Profile, p: [f64; 3], with_z: bool) -> Footprint {
    let mut f = Footprint {
        src: p,
        dirs: [([0.0; 3], 1.0); 3],
        count: 0,
    };
    let axis = |f: &mut Footprint, k: usize, lo: f64, hi: f64| {
        let (t, j) = prof.two_sided(p[k], lo, hi);
        f.src[k] = t;
        f.push(AXES[k], j);
    };
    match outline.shape {
        CrustShape::None => {}
        CrustShape::Cylinder => {
            let (u, w) = (p[0] - 0.5, p[1] - 0.5);
            let r = u.hypot(w);
            if r > 1e-12 {
                let (s, j) = prof.at(0.5 - r, 0.5);
                let k = (0.5 - s) / r;
                f.src[0] = 0.5 + u * k;
                f.src[1] = 0.5 + w * k;
                f.push([u / r, w / r, 0.0], j);
            }
        }
        CrustShape::Box => {
            axis(&mut f, 0, 0.0, 1.0);
            axis(&mut f, 1, 0.0, 1.0);
            if with_z {
                axis(&mut f, 2, 0.0, 1.0);
            }
        }
        CrustShape::Loaf => {
            axis(&mut f, 0, 0.0, 1.0);
            axis(&mut f, 1, 0.0, loaf_top(outline.dome, p[0]));
            if with_z {
                axis(&mut f, 2, 0.0, 1.0);
            }
        }
    }
    f
}

/// The z map of a box or loaf at `z` (source z, compression), what [`footprint`] with
/// `with_z` adds; None for shapes without one.
fn z_axis(outline: &Outline, prof: &Profile, z: f64) -> Option<(f64, f64)> {
    match outline.shape {
        CrustShape::Box | CrustShape::Loaf => Some(prof.two_sided(z, 0.0, 1.0)),
        CrustShape::None | CrustShape::Cylinder => None,
    }
}

/// A grown field to press: a float volume, or the grower's dough mask.
pub trait Field: Sync {
    fn dims(&self) -> [usize; 3];
    /// Density of voxel `i` (x fastest).
    fn at(&self, i: usize) -> f64;
}

impl Field for Volume {
    fn dims(&self) -> [usize; 3] {
        self.dims
    }
    fn at(&self, i: usize) -> f64 {
        f64::from(self.data[i])
    }
}

/// A size³ grid of dough (1) and air (0), one byte a voxel, as grown.
pub struct Dough {
    pub n: usize,
    pub cells: Vec<u8>,
}

impl Field for Dough {
    fn dims(&self) -> [usize; 3] {
        [self.n; 3]
    }
    fn at(&self, i: usize) -> f64 {
        f64::from(self.cells[i])
    }
}

/// Trilinear density of the grown field at `q` in voxel units (centres at integers),
/// clamped to the edge.
fn trilinear<F: Field>(v: &F, q: [f64; 3]) -> f64 {
    let n = v.dims();
    let mut i0 = [0usize; 3];
    let mut i1 = [0usize; 3];
    let mut w = [0.0; 3];
    for a in 0..3 {
        let c = q[a].clamp(0.0, (n[a] - 1) as f64);
        // c ≥ 0, so truncation is the floor (without a call into libm).
        i0[a] = c as usize;
        i1[a] = (i0[a] + 1).min(n[a] - 1);
        w[a] = c - i0[a] as f64;
    }
    let (r00, r10) = (n[0] * (i0[1] + n[1] * i0[2]), n[0] * (i1[1] + n[1] * i0[2]));
    let (r01, r11) = (n[0] * (i0[1] + n[1] * i1[2]), n[0] * (i1[1] + n[1] * i1[2]));
    let c = [
        v.at(r00 + i0[0]),
        v.at(r00 + i1[0]),
        v.at(r10 + i0[0]),
        v.at(r10 + i1[0]),
        v.at(r01 + i0[0]),
        v.at(r01 + i1[0]),
        v.at(r11 + i0[0]),
        v.at(r11 + i1[0]),
    ];
    // Inside dough or inside a cell every corner is the same, and every lerp below would
    // return it exactly (a + (a − a)·t = a): skip them.
    if c[1..].iter().all(|&x| x == c[0]) {
        return c[0];
    }
    let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
    let y0 = lerp(lerp(c[0], c[1], w[0]), lerp(c[2], c[3], w[0]), w[1]);
    let y1 = lerp(lerp(c[4], c[5], w[0]), lerp(c[6], c[7], w[0]), w[1]);
    lerp(y0, y1, w[2])
}

/// The output density at volume-space point `p`: the grown field averaged over the
/// footprint, times the compression, in [0, 1].
fn density<F: Field>(v: &F, f: &Footprint) -> f32 {
    let n = v.dims()[0] as f64;
    let centre = f.src.map(|c| c * n - 0.5);
    // Samples per compressed direction, at most one source voxel apart over the footprint's
    // length j (source voxels): each sample's trilinear tent is two voxels wide, so no
    // wall falls between samples.
    let mut k = [1usize; 3];
    let mut gain = 1.0;
    for (d, &(_, j)) in f.dirs[..f.count].iter().enumerate() {
        k[d] = j.ceil() as usize;
        gain *= j;
    }
    let mut sum = 0.0;
    for c in 0..k[2] {
        for b in 0..k[1] {
            for a in 0..k[0] {
                let mut q = centre;
                for (d, i) in [a, b, c].into_iter().enumerate().take(f.count) {
                    let (dir, j) = f.dirs[d];
                    let t = ((i as f64 + 0.5) / k[d] as f64 - 0.5) * j;
                    for (qa, da) in q.iter_mut().zip(dir) {
                        *qa += t * da;
                    }
                }
                sum += trilinear(v, q);
            }
        }
    }
    let avg = sum / (k[0] * k[1] * k[2]) as f64;
    (avg * gain).clamp(0.0, 1.0) as f32
}

/// Presses the grown crumb `v` (a cube of N³ voxels over the unit cube) against `outline`
/// with compression `g` at the crust over a band `b`; `g = 1` or no outline returns `v`
/// unchanged. Deterministic: each voxel is a pure function of `v`, whatever the threads
/// (those of the current rayon pool).
pub fn compress(v: Volume, outline: &Outline, g: f64, b: f64) -> Volume {
    if !outline.presses(g, b) || v.data.is_empty() {
        return v;
    }
    let data = press(&v, outline, g, b);
    Volume { data, ..v }
}

/// [`compress`] of the grower's dough mask: the float volume, pressed or as grown.
pub fn compress_dough(v: &Dough, outline: &Outline, g: f64, b: f64) -> Volume {
    let data = if outline.presses(g, b) && v.n > 0 {
        press(v, outline, g, b)
    } else {
        v.cells.par_iter().map(|&c| f32::from(c)).collect()
    };
    Volume {
        dims: [v.n; 3],
        data,
        bbox: [0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
    }
}

fn press<F: Field>(v: &F, outline: &Outline, g: f64, b: f64) -> Vec<f32> {
    let prof = Profile {
        g,
        b,
        t: outline.thickness,
    };
    let n = v.dims()[0];
    let at = |c: usize| (c as f64 + 0.5) / n as f64;
    let z_maps: Vec<_> = (0..n).map(|z| z_axis(outline, &prof, at(z))).collect();
    let mut out = vec![0.0f32; n * n * n];
    // Output rows by y, then z: a column of constant (x, y) shares its footprint but for the
    // z map, so each y's n footprints are found once and reused over all z.
    let mut by_y: Vec<Vec<&mut [f32]>> = (0..n).map(|_| Vec::with_capacity(n)).collect();
    for (row, data) in out.chunks_mut(n).enumerate() {
        by_y[row % n].push(data);
    }
    by_y.into_par_iter().enumerate().for_each(|(y, rows)| {
        let plane: Vec<Footprint> = (0..n)
            .map(|x| footprint(outline, &prof, [at(x), at(y), 0.5], false))
            .collect();
        for (z, data) in rows.into_iter().enumerate() {
            for (o, base) in data.iter_mut().zip(&plane) {
                let mut f = *base;
                match z_maps[z] {
                    Some((t, j)) => {
                        f.src[2] = t;
                        f.push(AXES[2], j);
                    }
                    None => f.src[2] = at(z),
                }
                *o = density(v, &f);
            }
        }
    });
    out
}

#[cfg(test)]
mod tests;
