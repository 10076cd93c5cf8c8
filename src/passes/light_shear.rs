//! The grid of pass 1's shear variant (`shaders/light_shear.comp`, recorded by
//! [`super::light_volume::LightVolumePass`]): the optical depth toward a directional
//! light on a grid sheared along the light, so that every column of texels lies on one light
//! ray (the shear of shear-warp volume rendering, Lacroute & Levoy 1994). One thread per
//! column carries the running optical depth away from the light: O(N³) samples, like the
//! sweep, with no resampling between slices, so none of the sweep's diffusion. Its error is
//! the march's (the midpoint rule along the ray, trilinear lookup between texels).
//!
//! The grid keeps the volume's texel spacing: N slices along the light's dominant axis a (in
//! volume units), and across it, in u = p_b − s_b·p_a and v = p_c − s_c·p_a with
//! s = w / w_a, as many texels as cover the unit cube's shadow, N·(1 + |s_b|) by
//! N·(1 + |s_c|): up to 4× the texels of an N³ volume at 45° on both axes, none off axis.

use glam::Vec3;

/// An affine map of 3-vectors as three rows (x, y, z coefficients and the constant).
pub type Affine = [[f32; 4]; 3];

/// The identity map: the light volume on the volume's own grid.
pub const IDENTITY: Affine = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
];

/// The sheared grid for one light direction and resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShearFrame {
    /// Texels along image x (across, axis b), y (across, axis c) and z (along, axis a).
    pub extent: [u32; 3],
    /// Volume point p → normalised texture coordinate.
    pub map: Affine,
    /// Normalised texture coordinate → volume point.
    pub unmap: Affine,
}

impl ShearFrame {
    /// The grid for the unit vector `toward_light` (world), a box of `extent` (world) and `n`
    /// slices. None when the direction is zero.
    pub fn new(toward_light: Vec3, extent: Vec3, n: u32) -> Option<Self> {
        let w = toward_light / extent;
        let aw = w.abs();
        let a = if aw.x >= aw.y && aw.x >= aw.z {
            0
        } else if aw.y >= aw.z {
            1
        } else {
            2
        };
        if !w.is_finite() || aw[a] <= 0.0 {
            return None;
        }
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        let nf = n as f32;
        let mut map = [[0.0; 4]; 3];
        let mut unmap = [[0.0; 4]; 3];
        let mut extent_out = [n; 3];
        for (row, axis) in [b, c].into_iter().enumerate() {
            let s = w[axis] / w[a];
            // u = p_axis − s·p_a spans [lo, lo + 1 + |s|] over the unit cube.
            let lo = (-s).min(0.0);
            let texels = (nf * (1.0 + s.abs()) - 1e-3).ceil().max(1.0) as u32;
            let width = texels as f32 / nf;
            extent_out[row] = texels;
            map[row][axis] = 1.0 / width;
            map[row][a] = -s / width;
            map[row][3] = -lo / width;
            // p_axis = u + s·p_a = t_row·width + lo + s·t_z.
            unmap[axis][row] = width;
            unmap[axis][2] = s;
            unmap[axis][3] = lo;
        }
        map[2][a] = 1.0;
        unmap[a][2] = 1.0;
        Some(ShearFrame {
            extent: extent_out,
            map,
            unmap,
        })
    }

    /// Texels in the grid.
    pub fn texels(&self) -> u64 {
        self.extent.iter().map(|&e| u64::from(e)).product()
    }
}

/// Applies an affine map to p.
pub fn apply(m: &Affine, p: Vec3) -> Vec3 {
    let row = |r: &[f32; 4]| r[0] * p.x + r[1] * p.y + r[2] * p.z + r[3];
    Vec3::new(row(&m[0]), row(&m[1]), row(&m[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames() -> Vec<ShearFrame> {
        let dirs = [
            Vec3::new(0.3, 0.8, -0.5),
            Vec3::new(-1.0, 0.2, 0.1),
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(0.5, -0.5, 0.5),
            Vec3::new(0.2, 0.1, -0.9),
        ];
        let extents = [Vec3::ONE, Vec3::new(1.0, 2.0, 0.5)];
        let mut out = Vec::new();
        for d in dirs {
            for e in extents {
                for n in [2, 17, 64] {
                    out.push(ShearFrame::new(d.normalize(), e, n).unwrap());
                }
            }
        }
        out
    }

    #[test]
    fn unmap_inverts_map() {
        for f in frames() {
            for p in [Vec3::ZERO, Vec3::ONE, Vec3::new(0.2, 0.7, 0.4)] {
                let back = apply(&f.unmap, apply(&f.map, p));
                assert!((back - p).length() < 1e-5, "{f:?} {p} -> {back}");
            }
        }
    }

    #[test]
    fn the_unit_cube_maps_inside_the_grid() {
        for f in frames() {
            for i in 0..8 {
                let corner = Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, (i >> 2) as f32);
                let t = apply(&f.map, corner);
                assert!(
                    t.cmpge(Vec3::splat(-1e-5)).all() && t.cmple(Vec3::splat(1.0 + 1e-5)).all(),
                    "{f:?}: corner {corner} -> {t}"
                );
            }
        }
    }

    #[test]
    fn columns_lie_along_the_light() {
        let d = Vec3::new(0.3, 0.8, -0.5).normalize();
        let e = Vec3::new(1.0, 2.0, 0.5);
        let f = ShearFrame::new(d, e, 32).unwrap();
        let w = (d / e).normalize();
        let a = apply(&f.unmap, Vec3::new(0.3, 0.6, 0.1));
        let b = apply(&f.unmap, Vec3::new(0.3, 0.6, 0.9));
        assert!((b - a).normalize().cross(w).length() < 1e-5);
    }

    #[test]
    fn texel_spacing_is_the_volumes_and_axis_lights_need_no_more_texels() {
        let f = ShearFrame::new(Vec3::Z, Vec3::ONE, 64).unwrap();
        assert_eq!(f.extent, [64, 64, 64]);
        for (row, id) in f.map.iter().chain(&f.unmap).zip(IDENTITY.iter().cycle()) {
            for (x, y) in row.iter().zip(id) {
                assert!((x - y).abs() < 1e-6, "{f:?}");
            }
        }
        let f = ShearFrame::new(Vec3::new(1.0, 1.0, 1.0).normalize(), Vec3::ONE, 64).unwrap();
        assert_eq!(f.extent, [128, 128, 64]);
        assert!(ShearFrame::new(Vec3::ZERO, Vec3::ONE, 8).is_none());
    }
}
