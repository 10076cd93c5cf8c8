//! The coarse occupancy grid for empty-space skipping: one flag per brick of B³ voxels saying
//! whether any point in the brick can have non-zero density. Plain Rust, no Vulkan.
//!
//! A trilinear sample at volume point p reads the voxels around `p·n − 0.5`, so a brick
//! covering voxel-space [bB, (b+1)B] depends on voxels bB−1 ..= (b+1)B: the flag takes the
//! maximum over that apron, and a brick marked empty has density exactly 0 everywhere inside.
//! Crust raises density to the crust density, so bricks touching the crust region are marked
//! occupied too. Cuts are not folded in: rays are clipped to the cuts' half-spaces instead.

use crate::scene::{Crust, CrustShape};
use crate::vol::Volume;

/// Edge of a brick in voxels.
pub const BRICK: usize = 8;

/// Occupancy flags, x fastest, with the grid's size in bricks.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Occupancy {
    pub bricks: [usize; 3],
    /// 1 where the brick may hold material, 0 where it is certainly empty.
    pub flags: Vec<u32>,
}

impl Occupancy {
    /// Fraction of bricks that are empty.
    pub fn empty_fraction(&self) -> f64 {
        let empty = self.flags.iter().filter(|&&f| f == 0).count();
        empty as f64 / self.flags.len().max(1) as f64
    }
}

/// Builds the occupancy of `volume` with `crust` (which adds material where ρ may be 0).
pub fn build(volume: &Volume, crust: &Crust) -> Occupancy {
    let n = volume.dims;
    let bricks = n.map(|d| d.div_ceil(BRICK));
    let mut flags = vec![0u32; bricks[0] * bricks[1] * bricks[2]];
    for bz in 0..bricks[2] {
        for by in 0..bricks[1] {
            for bx in 0..bricks[0] {
                let b = [bx, by, bz];
                let occupied = brick_has_density(volume, b) || brick_touches_crust(n, b, crust);
                flags[bx + bricks[0] * (by + bricks[1] * bz)] = u32::from(occupied);
            }
        }
    }
    Occupancy { bricks, flags }
}

fn brick_has_density(volume: &Volume, b: [usize; 3]) -> bool {
    let n = volume.dims;
    let range = |a: usize| {
        let lo = (b[a] * BRICK).saturating_sub(1);
        let hi = ((b[a] + 1) * BRICK).min(n[a] - 1);
        lo..=hi
    };
    for z in range(2) {
        for y in range(1) {
            for x in range(0) {
                if volume.at(x, y, z) != 0.0 {
                    return true;
                }
            }
        }
    }
    false
}

/// Does the brick's box (volume space) reach into the crust region?
fn brick_touches_crust(n: [usize; 3], b: [usize; 3], crust: &Crust) -> bool {
    if crust.density <= 0.0 || crust.thickness <= 0.0 {
        return false;
    }
    let lo: [f64; 3] = std::array::from_fn(|a| (b[a] * BRICK) as f64 / n[a] as f64);
    let hi: [f64; 3] =
        std::array::from_fn(|a| (((b[a] + 1) * BRICK) as f64 / n[a] as f64).min(1.0));
    let t = f64::from(crust.thickness);
    match crust.shape {
        CrustShape::None => false,
        CrustShape::Cylinder => {
            // Largest distance from the axis over the brick's xy rectangle.
            let far = |a: usize| (lo[a] - 0.5).abs().max((hi[a] - 0.5).abs());
            far(0).hypot(far(1)) > 0.5 - t
        }
        CrustShape::Box => (0..3).any(|a| lo[a] < t || hi[a] > 1.0 - t),
        CrustShape::Loaf => !loaf_brick_is_inner(lo, hi, t, f64::from(crust.dome)),
    }
}

/// Is the brick [lo, hi] entirely deeper than `t` inside the loaf (see
/// [`crate::shape::crust_depth`])? Each term of the depth is bounded over the box: the
/// planes at the box's extremes, the dome's depth (falling in |x − 0.5| and in y) at the
/// box's corner farthest out. The GPU's f32 dome depth may differ from the f64 one by a
/// little (see [`crate::shape::DOME_NEWTON_STEPS`]): the margin keeps the bound safe.
fn loaf_brick_is_inner(lo: [f64; 3], hi: [f64; 3], t: f64, dome: f64) -> bool {
    let far_x = (lo[0] - 0.5).abs().max((hi[0] - 0.5).abs());
    let planes =
        lo[1] >= t && hi[1] <= 1.0 - t && 0.5 - far_x >= t && lo[2] >= t && hi[2] <= 1.0 - t;
    let yc = 1.0 - dome;
    if !planes || hi[1] <= yc {
        return planes;
    }
    let margin = 5e-3;
    crate::shape::dome_depth([0.5, dome], [far_x, (hi[1] - yc).max(0.0)]) >= t + margin
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_crust() -> Crust {
        Crust {
            shape: CrustShape::None,
            thickness: 0.0,
            density: 1.0,
            ..Crust::default()
        }
    }

    #[test]
    fn a_single_voxel_marks_its_brick_and_the_neighbours_its_apron_reaches() {
        let mut v = Volume::filled([32, 32, 32], 0.0);
        let i = v.index(8, 20, 31);
        v.data[i] = 0.5;
        let o = build(&v, &no_crust());
        assert_eq!(o.bricks, [4, 4, 4]);
        let occupied: Vec<[usize; 3]> = (0..64)
            .filter(|&k| o.flags[k] == 1)
            .map(|k| [k % 4, (k / 4) % 4, k / 16])
            .collect();
        // Voxel 8 is the first of brick 1 and the apron of brick 0 in x; 20 sits inside brick 2 in y.
        assert_eq!(occupied, vec![[0, 2, 3], [1, 2, 3]]);
    }

    #[test]
    fn empty_bricks_really_are_empty_under_trilinear_sampling() {
        // Brute force: sample densely and check no non-zero sample lands in an empty brick.
        let mut v = Volume::filled([16, 16, 16], 0.0);
        for (x, y, z) in [(3, 3, 3), (7, 12, 0), (15, 15, 15)] {
            let i = v.index(x, y, z);
            v.data[i] = 1.0;
        }
        let o = build(&v, &no_crust());
        let trilinear = |p: [f64; 3]| {
            let u = p.map(|c| c * 16.0 - 0.5);
            let mut s = 0.0;
            for corner in 0..8 {
                let mut w = 1.0;
                let mut idx = [0usize; 3];
                for a in 0..3 {
                    let f = u[a].floor();
                    let bit = (corner >> a) & 1;
                    let frac = u[a] - f;
                    w *= if bit == 1 { frac } else { 1.0 - frac };
                    idx[a] = ((f as i64 + bit as i64).clamp(0, 15)) as usize;
                }
                s += w * f64::from(v.at(idx[0], idx[1], idx[2]));
            }
            s
        };
        let steps = 97;
        for k in 0..steps * steps * steps {
            let p = [k % steps, (k / steps) % steps, k / (steps * steps)]
                .map(|c| (c as f64 + 0.5) / steps as f64);
            let b = p.map(|c| ((c * 16.0) as usize / BRICK).min(1));
            if o.flags[b[0] + 2 * (b[1] + 2 * b[2])] == 0 {
                assert_eq!(
                    trilinear(p),
                    0.0,
                    "non-zero density at {p:?} in an empty brick"
                );
            }
        }
        assert!(o.empty_fraction() > 0.0);
    }

    #[test]
    fn crust_regions_are_occupied_even_where_density_is_zero() {
        let v = Volume::filled([64, 64, 64], 0.0);
        let cyl = Crust {
            shape: CrustShape::Cylinder,
            thickness: 0.05,
            density: 1.0,
            ..Crust::default()
        };
        let o = build(&v, &cyl);
        // Brick (0, 3, z) reaches x = 0, y in [0.375, 0.5]: inside the crust shell. The centre brick does not.
        assert_eq!(o.flags[3 * 8], 1);
        assert_eq!(o.flags[3 + 8 * 3], 0);
        let boxed = build(
            &v,
            &Crust {
                shape: CrustShape::Box,
                thickness: 0.01,
                density: 1.0,
                ..Crust::default()
            },
        );
        assert_eq!(boxed.flags[0], 1);
        assert_eq!(boxed.flags[3 + 8 * (3 + 8 * 3)], 0);
        assert_eq!(build(&v, &no_crust()).empty_fraction(), 1.0);
    }

    #[test]
    fn loaf_bricks_are_occupied_wherever_the_crust_reaches() {
        // Brute force against the depth function: every sample in the crust shell of the
        // loaf must lie in an occupied brick.
        let v = Volume::filled([32, 32, 32], 0.0);
        let loaf = Crust {
            shape: CrustShape::Loaf,
            thickness: 0.04,
            density: 1.0,
            browning: 0.0,
            dome: 0.35,
        };
        let o = build(&v, &loaf);
        let steps = 61;
        let mut shell = 0;
        for k in 0..steps * steps * steps {
            let p = [k % steps, (k / steps) % steps, k / (steps * steps)]
                .map(|c| (c as f64 + 0.5) / steps as f64);
            let d = crate::shape::crust_depth(CrustShape::Loaf, 0.35, p);
            if (0.0..0.04).contains(&d) {
                shell += 1;
                let b = p.map(|c| ((c * 32.0) as usize / BRICK).min(3));
                assert_eq!(o.flags[b[0] + 4 * (b[1] + 4 * b[2])], 1, "{p:?}");
            }
        }
        assert!(shell > 1000);
        // The loaf's core is skipped.
        assert_eq!(o.flags[1 + 4 + 16], 0, "brick (1, 1, 1)");
    }
}
