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
    /// A voxel's stored value: equal values are equal densities.
    type Value: Copy + PartialEq + Into<f64>;
    fn dims(&self) -> [usize; 3];
    /// The stored value of voxel `i` (x fastest).
    fn value(&self, i: usize) -> Self::Value;
}

impl Field for Volume {
    type Value = f32;
    fn dims(&self) -> [usize; 3] {
        self.dims
    }
    fn value(&self, i: usize) -> f32 {
        self.data[i]
    }
}

/// A size³ grid of dough (1) and air (0), one byte a voxel, as grown.
pub struct Dough {
    pub n: usize,
    pub cells: Vec<u8>,
}

impl Field for Dough {
    type Value = u8;
    fn dims(&self) -> [usize; 3] {
        [self.n; 3]
    }
    fn value(&self, i: usize) -> u8 {
        self.cells[i]
    }
}

/// Where a sample falls along one axis of the grown field: the two voxels it lies between
/// (clamped to the edge) and its weight towards the second.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Axis {
    i0: usize,
    i1: usize,
    w: f64,
}

impl Axis {
    /// The axis part of a trilinear sample at `q` (voxel units, centres at integers) on an
    /// axis of `n` voxels.
    fn at(q: f64, n: usize) -> Axis {
        let c = q.clamp(0.0, (n - 1) as f64);
        // c ≥ 0, so truncation is the floor (without a call into libm).
        let i0 = c as usize;
        Axis {
            i0,
            i1: (i0 + 1).min(n - 1),
            w: c - i0 as f64,
        }
    }
}

/// Trilinear density of the grown field at `q` in voxel units (centres at integers),
/// clamped to the edge.
#[cfg(test)]
fn trilinear<F: Field>(v: &F, q: [f64; 3]) -> f64 {
    let n = v.dims();
    sample(v, [0, 1, 2].map(|a| Axis::at(q[a], n[a])))
}

/// The trilinear sample between the voxels `a` gives along x, y and z.
#[inline]
fn sample<F: Field>(v: &F, a: [Axis; 3]) -> f64 {
    let n = v.dims();
    let [x, y, z] = a;
    let (r00, r10) = (n[0] * (y.i0 + n[1] * z.i0), n[0] * (y.i1 + n[1] * z.i0));
    let (r01, r11) = (n[0] * (y.i0 + n[1] * z.i1), n[0] * (y.i1 + n[1] * z.i1));
    let c = [
        v.value(r00 + x.i0),
        v.value(r00 + x.i1),
        v.value(r10 + x.i0),
        v.value(r10 + x.i1),
        v.value(r01 + x.i0),
        v.value(r01 + x.i1),
        v.value(r11 + x.i0),
        v.value(r11 + x.i1),
    ];
    // Inside dough or inside a cell every corner is the same, and every lerp below would
    // return it exactly (a + (a − a)·t = a): skip them. (Two stored values are equal
    // exactly when their densities are, so the test reads them as stored.)
    if c[1..].iter().all(|&x| x == c[0]) {
        return c[0].into();
    }
    let c = c.map(Into::<f64>::into);
    let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
    let y0 = lerp(lerp(c[0], c[1], x.w), lerp(c[2], c[3], x.w), y.w);
    let y1 = lerp(lerp(c[4], c[5], x.w), lerp(c[6], c[7], x.w), y.w);
    lerp(y0, y1, z.w)
}

/// Offset t of sample `i` of `k` spread over a footprint of length `j` (source voxels)
/// along one compressed direction: at most one source voxel apart, so that no wall falls
/// between samples (each sample's trilinear tent is two voxels wide).
fn offset(i: usize, k: usize, j: f64) -> f64 {
    ((i as f64 + 0.5) / k as f64 - 0.5) * j
}

/// The output density at volume-space point `p`: the grown field averaged over the
/// footprint, times the compression, in [0, 1]. The definition [`press`] computes, one
/// voxel at a time.
#[cfg(test)]
fn density<F: Field>(v: &F, f: &Footprint) -> f32 {
    let n = v.dims()[0] as f64;
    let centre = f.src.map(|c| c * n - 0.5);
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
                    let t = offset(i, k[d], j);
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

/// The samples of one output column's footprint across the crust's x and y maps, in the
/// order [`density`] takes them, with their gain. Every direction they press
/// along has no z component and the z map, when there is one, is pushed last, so the z
/// part of a sample is the z map's alone ([`ZSamples`]) and the x and y parts stay the same
/// down the column: adding t·0 to a coordinate changes at most the sign of a zero there,
/// which no trilinear weight or result depends on.
struct Column {
    xy: Vec<(Axis, Axis)>,
    gain: f64,
}

impl Column {
    fn of(f: &Footprint, n: usize) -> Column {
        let nf = n as f64;
        let centre = [f.src[0] * nf - 0.5, f.src[1] * nf - 0.5];
        let mut k = [1usize; 2];
        let mut gain = 1.0;
        for (d, &(dir, j)) in f.dirs[..f.count].iter().enumerate() {
            debug_assert!(dir[2] == 0.0 && d < 2, "x and y maps only");
            k[d] = j.ceil() as usize;
            gain *= j;
        }
        let mut xy = Vec::with_capacity(k[0] * k[1]);
        for b in 0..k[1] {
            for a in 0..k[0] {
                let mut q = centre;
                for (d, i) in [a, b].into_iter().enumerate().take(f.count) {
                    let (dir, j) = f.dirs[d];
                    let t = offset(i, k[d], j);
                    q[0] += t * dir[0];
                    q[1] += t * dir[1];
                }
                xy.push((Axis::at(q[0], n), Axis::at(q[1], n)));
            }
        }
        Column { xy, gain }
    }
}

/// The z parts of the samples of one output layer: the z map's samples when it compresses
/// there, else the layer's own centre.
struct ZSamples {
    z: Vec<Axis>,
    /// The compression along z (1: none).
    gain: f64,
}

impl ZSamples {
    fn of(map: Option<(f64, f64)>, own: f64, n: usize) -> ZSamples {
        let nf = n as f64;
        match map {
            Some((t, j)) if j > 1.0 => {
                let k = j.ceil() as usize;
                let centre = t * nf - 0.5;
                ZSamples {
                    z: (0..k)
                        .map(|i| Axis::at(centre + offset(i, k, j), n))
                        .collect(),
                    gain: j,
                }
            }
            Some((t, _)) => ZSamples {
                z: vec![Axis::at(t * nf - 0.5, n)],
                gain: 1.0,
            },
            None => ZSamples {
                z: vec![Axis::at(own * nf - 0.5, n)],
                gain: 1.0,
            },
        }
    }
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
    let layers: Vec<ZSamples> = (0..n)
        .map(|z| ZSamples::of(z_axis(outline, &prof, at(z)), at(z), n))
        .collect();
    let mut out = vec![0.0f32; n * n * n];
    // Output rows in blocks of BLOCK rows of y, each block down every z: a column of
    // constant (x, y) shares its footprint but for the z map, so each block's columns are
    // found once and reused over all z, and the block's rows at one z, adjacent in the
    // output, read adjacent rows of the grown field in the two layers about that z, the
    // upper of which the next z reads again.
    const BLOCK: usize = 8;
    let blocks = n.div_ceil(BLOCK);
    let mut by_block: Vec<Vec<&mut [f32]>> = (0..blocks).map(|_| Vec::with_capacity(n)).collect();
    for layer in out.chunks_mut(n * n) {
        for (b, rows) in layer.chunks_mut(BLOCK * n).enumerate() {
            by_block[b].push(rows);
        }
    }
    by_block
        .into_par_iter()
        .enumerate()
        .for_each(|(b, layers_out)| {
            let ys = b * BLOCK..(b * BLOCK + BLOCK).min(n);
            let plane: Vec<Vec<Column>> = ys
                .map(|y| {
                    (0..n)
                        .map(|x| {
                            Column::of(&footprint(outline, &prof, [at(x), at(y), 0.5], false), n)
                        })
                        .collect()
                })
                .collect();
            for (rows, layer) in layers_out.into_iter().zip(&layers) {
                for (data, cols) in rows.chunks_mut(n).zip(&plane) {
                    for (o, col) in data.iter_mut().zip(cols) {
                        let mut sum = 0.0;
                        for &z in &layer.z {
                            for &(x, y) in &col.xy {
                                sum += sample(v, [x, y, z]);
                            }
                        }
                        let avg = sum / (col.xy.len() * layer.z.len()) as f64;
                        *o = (avg * (col.gain * layer.gain)).clamp(0.0, 1.0) as f32;
                    }
                }
            }
        });
    out
}

#[cfg(test)]
mod tests;
