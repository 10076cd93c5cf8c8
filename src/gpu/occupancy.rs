//! The coarse occupancy grid for empty-space skipping: one flag per brick of B³ voxels saying
//! whether any point in the brick can have non-zero density. Plain Rust, no Vulkan.
//!
//! A trilinear sample at volume point p reads the voxels around `p·n − 0.5`, so a brick
//! covering voxel-space [bB, (b+1)B] depends on voxels bB−1 ..= (b+1)B: the flag takes the
//! maximum over that apron, and a brick marked empty has density exactly 0 everywhere inside.
//! Crust raises density to the crust density, so bricks touching the crust region are marked
//! occupied too. Cuts are not folded in: rays are clipped to the cuts' half-spaces instead.

use crate::model::scene::{Crust, CrustShape};
use crate::model::volume::Volume;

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
    with_crust(&density_bricks(volume), volume.dims, crust)
}

/// The density half of [`build`]: bricks whose apron holds a non-zero density. A renderer
/// keeps these flags instead of the volume to rebuild the occupancy for another crust.
pub fn density_bricks(volume: &Volume) -> Occupancy {
    let bricks = volume.dims.map(|d| d.div_ceil(BRICK));
    let mut flags = vec![0u32; bricks[0] * bricks[1] * bricks[2]];
    for bz in 0..bricks[2] {
        for by in 0..bricks[1] {
            for bx in 0..bricks[0] {
                let b = [bx, by, bz];
                flags[bx + bricks[0] * (by + bricks[1] * bz)] =
                    u32::from(brick_has_density(volume, b));
            }
        }
    }
    Occupancy { bricks, flags }
}

/// `density` (from [`density_bricks`] of a volume of `dims` voxels) with the bricks that
/// reach into `crust` marked occupied too.
pub fn with_crust(density: &Occupancy, dims: [usize; 3], crust: &Crust) -> Occupancy {
    let bricks = density.bricks;
    let mut flags = density.flags.clone();
    for bz in 0..bricks[2] {
        for by in 0..bricks[1] {
            for bx in 0..bricks[0] {
                let i = bx + bricks[0] * (by + bricks[1] * bz);
                if flags[i] == 0 && brick_touches_crust(dims, [bx, by, bz], crust) {
                    flags[i] = 1;
                }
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
/// [`crate::model::shape::crust_depth`])? Each term of the depth is bounded over the box: the
/// planes at the box's extremes, the dome's depth (falling in |x − 0.5| and in y) at the
/// box's corner farthest out. The GPU's f32 dome depth may differ from the f64 one by a
/// little (see [`crate::model::shape::DOME_NEWTON_STEPS`]): the margin keeps the bound safe.
fn loaf_brick_is_inner(lo: [f64; 3], hi: [f64; 3], t: f64, dome: f64) -> bool {
    let far_x = (lo[0] - 0.5).abs().max((hi[0] - 0.5).abs());
    let planes =
        lo[1] >= t && hi[1] <= 1.0 - t && 0.5 - far_x >= t && lo[2] >= t && hi[2] <= 1.0 - t;
    let yc = 1.0 - dome;
    if !planes || hi[1] <= yc {
        return planes;
    }
    let margin = 5e-3;
    crate::model::shape::dome_depth([0.5, dome], [far_x, (hi[1] - yc).max(0.0)]) >= t + margin
}

#[cfg(test)]
mod tests;
