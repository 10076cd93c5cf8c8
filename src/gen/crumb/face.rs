//! Cut-face statistics: cells on a plane through a crumb volume, or on a photograph or render
//! of a cut face, measured the same way so that a generated slice can be held against a real
//! one.
//!
//! A face is a 2D grid of brightness (for a volume: density sampled on the plane). A pixel is
//! void where it is darker than the local mean by more than [`LOCAL_MEAN_MARGIN`] (Bradley
//! and Roth's adaptive threshold, window [`WINDOW_PER_DIAMETER`] of the face's diameter), the
//! threshold used for the figures of real slices this is compared against; the local mean is
//! never taken below [`GLOBAL_MEAN_FLOOR`] of the face's, so a wide dark region is void
//! throughout, not only at its rim. Void connected
//! to the grid's border is background (air around the slice, or outside the volume), not the
//! face. Cells are the 4-connected void components that remain, counted when at least
//! `1 / MIN_CELL_PER_FACE` of the face's area.

use super::stats::SizeDist;
use crate::model::shape::trilinear;
use crate::model::volume::Volume;
use glam::DVec3;
use serde::Serialize;

/// A pixel is void where it is below `(1 − margin)` × the mean of its window.
pub const LOCAL_MEAN_MARGIN: f64 = 0.15;
/// The local mean is taken as at least this share of the whole face's mean, so that the inside
/// of a wide uniform dark region (the background around a slice) is void too.
pub const GLOBAL_MEAN_FLOOR: f64 = 0.5;
/// The window's side is the face's diameter over this.
pub const WINDOW_PER_DIAMETER: f64 = 8.0;
/// Cells smaller than the face's area over this are not counted (4 voxels at 512³).
pub const MIN_CELL_PER_FACE: f64 = 65_000.0;

/// A grid of brightness values (x fastest) with the pixels that may belong to the face.
#[derive(Clone, Debug)]
pub struct FaceImage {
    pub width: usize,
    pub height: usize,
    pub values: Vec<f32>,
    /// Pixels that lie on the face's support (inside the volume's box, or the whole image).
    pub support: Vec<bool>,
}

/// What `miga stats` reports of a cut face.
#[derive(Clone, Debug, Serialize)]
pub struct FaceStats {
    /// Pixels (or voxel-sized samples) across the face grid.
    pub grid: [usize; 2],
    /// Area of the face in pixels: the support less the background.
    pub face_pixels: usize,
    /// Equivalent-disc diameter of the face, (4A/π)^½, in pixels.
    pub face_diameter: f64,
    /// Cells counted (at least `face area / 65,000`).
    pub cells: usize,
    /// √cells: the cells a line across the face meets (260–500 cells are 16–22 across).
    pub cells_across: f64,
    /// Mean equivalent-disc diameter of the counted cells over the face's diameter.
    pub mean_cell_diameter_rel: f64,
    /// The counted cells' equivalent-disc diameters, in pixels.
    pub cell_diameters: SizeDist,
    /// Void pixels of the face over its area (the threshold's void, counted cells or not).
    pub void_fraction: f64,
}

impl FaceImage {
    /// Samples `volume` (trilinearly, clamped at the edges) on the plane through `origin` with
    /// normal `normal`, both in volume space ([0, 1]³), one sample per voxel spacing over a
    /// square that covers the box's section. Samples outside the box are not support.
    pub fn from_plane(volume: &Volume, origin: [f64; 3], normal: [f64; 3]) -> Self {
        let n = DVec3::from(normal).normalize_or_zero();
        // The axis least aligned with n gives a basis (u, v) in the plane.
        let a = n.abs();
        let least = if a.x <= a.y && a.x <= a.z {
            DVec3::X
        } else if a.y <= a.z {
            DVec3::Y
        } else {
            DVec3::Z
        };
        let u = n.cross(least).normalize_or_zero();
        let v = n.cross(u);
        let spacing = 1.0 / volume.dims.iter().copied().max().unwrap_or(1).max(1) as f64;
        // The box's section lies within √3/2 of the box centre's projection onto the plane.
        let c = DVec3::splat(0.5);
        let centre = c - (c - DVec3::from(origin)).dot(n) * n;
        let half = 3f64.sqrt() / 2.0;
        let side = (2.0 * half / spacing).ceil() as usize;
        let mut values = Vec::with_capacity(side * side);
        let mut support = Vec::with_capacity(side * side);
        for j in 0..side {
            for i in 0..side {
                let a = (i as f64 + 0.5) * spacing - half;
                let b = (j as f64 + 0.5) * spacing - half;
                let p = centre + a * u + b * v;
                let inside = p.cmpge(DVec3::ZERO).all() && p.cmple(DVec3::ONE).all();
                support.push(inside);
                values.push(if inside {
                    trilinear(volume, p.to_array()) as f32
                } else {
                    0.0
                });
            }
        }
        FaceImage {
            width: side,
            height: side,
            values,
            support,
        }
    }

    /// A grey image (a photo or a render of a cut face): every pixel is support.
    pub fn from_luma(width: usize, height: usize, values: Vec<f32>) -> Self {
        FaceImage {
            width,
            height,
            support: vec![true; values.len()],
            values,
        }
    }

    /// Measures the face.
    pub fn measure(&self) -> FaceStats {
        let (w, h) = (self.width, self.height);
        let support_area = self.support.iter().filter(|&&s| s).count();
        let diameter0 = (4.0 * support_area as f64 / std::f64::consts::PI).sqrt();
        let void = self.threshold(((diameter0 / WINDOW_PER_DIAMETER).round() as usize).max(3));
        let labels = components(&void, w, h);
        let mut touches_border = vec![false; labels.count];
        let mut area = vec![0usize; labels.count];
        for y in 0..h {
            for x in 0..w {
                let i = x + w * y;
                if let Some(l) = labels.of[i] {
                    area[l] += 1;
                    let edge = x == 0 || y == 0 || x + 1 == w || y + 1 == h;
                    let next_to_outside = neighbours(x, y, w, h).any(|j| !self.support[j]);
                    if edge || next_to_outside {
                        touches_border[l] = true;
                    }
                }
            }
        }
        let background: usize = (0..labels.count)
            .filter(|&l| touches_border[l])
            .map(|l| area[l])
            .sum();
        let face_pixels = support_area - background;
        let void_pixels: usize = (0..labels.count)
            .filter(|&l| !touches_border[l])
            .map(|l| area[l])
            .sum();
        let min_area = face_pixels as f64 / MIN_CELL_PER_FACE;
        let diameters: Vec<f64> = (0..labels.count)
            .filter(|&l| !touches_border[l] && area[l] as f64 >= min_area)
            .map(|l| (4.0 * area[l] as f64 / std::f64::consts::PI).sqrt())
            .collect();
        let face_diameter = (4.0 * face_pixels as f64 / std::f64::consts::PI).sqrt();
        let dist = SizeDist::from_diameters(diameters);
        FaceStats {
            grid: [w, h],
            face_pixels,
            face_diameter,
            cells: dist.count,
            cells_across: (dist.count as f64).sqrt(),
            mean_cell_diameter_rel: if face_diameter > 0.0 {
                dist.mean / face_diameter
            } else {
                0.0
            },
            void_fraction: void_pixels as f64 / face_pixels.max(1) as f64,
            cell_diameters: dist,
        }
    }

    /// Void where a support pixel is darker than `(1 − margin)` × the mean of the support
    /// pixels in the `window`-sided square around it (an integral image of values and of
    /// support counts, so the window shrinks to the support at the face's edge).
    fn threshold(&self, window: usize) -> Vec<bool> {
        let (w, h) = (self.width, self.height);
        let mut sum = vec![0f64; (w + 1) * (h + 1)];
        let mut cnt = vec![0f64; (w + 1) * (h + 1)];
        for y in 0..h {
            for x in 0..w {
                let i = x + w * y;
                let s = if self.support[i] { 1.0 } else { 0.0 };
                let at = |x: usize, y: usize| x + (w + 1) * y;
                sum[at(x + 1, y + 1)] =
                    f64::from(self.values[i]) * s + sum[at(x, y + 1)] + sum[at(x + 1, y)]
                        - sum[at(x, y)];
                cnt[at(x + 1, y + 1)] = s + cnt[at(x, y + 1)] + cnt[at(x + 1, y)] - cnt[at(x, y)];
            }
        }
        let r = window / 2;
        let floor =
            GLOBAL_MEAN_FLOOR * sum[(w + 1) * (h + 1) - 1] / cnt[(w + 1) * (h + 1) - 1].max(1.0);
        let mut void = vec![false; w * h];
        for y in 0..h {
            for x in 0..w {
                let i = x + w * y;
                if !self.support[i] {
                    continue;
                }
                let (x0, y0) = (x.saturating_sub(r), y.saturating_sub(r));
                let (x1, y1) = ((x + r + 1).min(w), (y + r + 1).min(h));
                let at = |x: usize, y: usize| x + (w + 1) * y;
                let box_sum =
                    |t: &[f64]| t[at(x1, y1)] - t[at(x0, y1)] - t[at(x1, y0)] + t[at(x0, y0)];
                let mean = (box_sum(&sum) / box_sum(&cnt).max(1.0)).max(floor);
                void[i] = f64::from(self.values[i]) < (1.0 - LOCAL_MEAN_MARGIN) * mean;
            }
        }
        void
    }
}

/// 4-connected components of `set`: a label per pixel (None outside the set).
struct Labels {
    of: Vec<Option<usize>>,
    count: usize,
}

fn components(set: &[bool], w: usize, h: usize) -> Labels {
    let mut of = vec![None; set.len()];
    let mut count = 0;
    let mut stack = Vec::new();
    for start in 0..set.len() {
        if !set[start] || of[start].is_some() {
            continue;
        }
        of[start] = Some(count);
        stack.push(start);
        while let Some(i) = stack.pop() {
            for j in neighbours(i % w, i / w, w, h) {
                if set[j] && of[j].is_none() {
                    of[j] = Some(count);
                    stack.push(j);
                }
            }
        }
        count += 1;
    }
    Labels { of, count }
}

/// Indices of the 4 neighbours of (x, y) inside a w×h grid.
fn neighbours(x: usize, y: usize, w: usize, h: usize) -> impl Iterator<Item = usize> {
    let candidates = [
        (x > 0).then(|| x - 1 + w * y),
        (x + 1 < w).then(|| x + 1 + w * y),
        (y > 0).then(|| x + w * (y - 1)),
        (y + 1 < h).then(|| x + w * (y + 1)),
    ];
    candidates.into_iter().flatten()
}

#[cfg(test)]
mod tests;
