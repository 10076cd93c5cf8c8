//! The grid of pass 1's shear variant (`shaders/light_shear.comp`, recorded by
//! [`crate::gpu::passes::light_volume::LightVolumePass`]): the optical depth toward a directional
//! light on a grid sheared along the light, so that every column of texels lies on one light
//! ray (the shear of shear-warp volume rendering, Lacroute & Levoy 1994). One thread per
//! column carries the running optical depth away from the light: O(N³) samples, like the
//! sweep, with no resampling between slices, so none of the sweep's diffusion. Its error is
//! the march's (the midpoint rule along the ray, trilinear lookup between texels).
//!
//! The grid keeps the volume's texel spacing: N + 1 slices along the light's dominant axis a
//! (at p_a = k/N, the cube's faces included, so that a lookup near the lit face interpolates
//! where a grid of voxel centres, the march's, can only clamp), and across it, in
//! u = p_b − s_b·p_a and v = p_c − s_c·p_a with s = w / w_a, as many texels as cover the
//! unit cube's shadow, N·(1 + |s_b|) by N·(1 + |s_c|): up to 4× the texels of an N³ volume
//! at 45° on both axes.
//!
//! A point light's grid ([`CubeFrame`]) is projective instead: six faces of a cube around
//! the light, each a pyramid of rays with depth slices.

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
        let a = longest_axis(w);
        if !w.is_finite() || w[a].abs() <= 0.0 {
            return None;
        }
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        let nf = n.max(1) as f32;
        let mut map = [[0.0; 4]; 3];
        let mut unmap = [[0.0; 4]; 3];
        let mut extent_out = [n + 1; 3];
        // N + 1 slices from face to face, p_a = k/N: p_a = z0 + t_z·zs.
        let zs = (nf + 1.0) / nf;
        let z0 = -0.5 / nf;
        for (row, axis) in [b, c].into_iter().enumerate() {
            let s = w[axis] / w[a];
            // u = p_axis − s·p_a spans [lo, lo + 1 + |s|] over the unit cube. Texel centres
            // lie at lo + (i + ½)/N, the volume's voxel centres when s = 0: there τ across
            // the columns is piecewise linear with its kinks at those centres, so the
            // lookup interpolates it exactly. (Centres on the cube's edges instead cost 40%
            // more error for an axis light at light_res = the volume's resolution.)
            let lo = (-s).min(0.0);
            let texels = (nf * (1.0 + s.abs()) - 1e-3).ceil().max(1.0) as u32;
            let width = texels as f32 / nf;
            let start = lo;
            extent_out[row] = texels;
            // t_row = (u − start) / width.
            map[row][axis] = 1.0 / width;
            map[row][a] = -s / width;
            map[row][3] = -start / width;
            // p_axis = u + s·p_a = start + t_row·width + s·(z0 + t_z·zs).
            unmap[axis][row] = width;
            unmap[axis][2] = s * zs;
            unmap[axis][3] = start + s * z0;
        }
        map[2][a] = 1.0 / zs;
        map[2][3] = -z0 / zs;
        unmap[a][2] = zs;
        unmap[a][3] = z0;
        Some(ShearFrame {
            extent: extent_out,
            map,
            unmap,
        })
    }
}

/// The axis along which v is longest (the first of equals), as the shaders pick it.
fn longest_axis(v: Vec3) -> usize {
    let a = v.abs();
    if a.x >= a.y && a.x >= a.z {
        0
    } else if a.y >= a.z {
        1
    } else {
        2
    }
}

/// Faces of the cube grid around a point light.
pub const CUBE_FACES: usize = 6;

/// Vectors of the uniform block per face of the cube grid.
pub const FACE_VECS: usize = 4;

/// Workgroups per row of the cube grid's dispatch of tiles.
pub const TILE_ROW: u32 = 1024;

/// One face of a [`CubeFrame`]: the pyramid of volume points p whose offset d = p − L from
/// the light is largest along axis a, on the side `sign`. A point there has depth
/// D = sign·d_a and projective coordinates u = d_b / D, v = d_c / D (b, c the next axes),
/// so a fixed (u, v) is one ray from the light.
///
/// A light far from the box (a point light standing in for the sun) would make d and u lose
/// their precision in f32: at 10⁵ volume units u ≈ 0.6 has an ulp of 6·10⁻⁸, three texels.
/// So the face is measured from a reference point r on its far side (r_a = the far slice,
/// r_b = r_c = ½), with exact small differences: q = p − r, D = D_r + sign·q_a and
/// u − u_r = (q_b − u_r·sign·q_a) / D, where D_r and u_r = (r_b − L_b) / D_r are computed
/// in f64. Texel coordinates are taken from u − u_r, depths from p_a − (slice 0's p_a).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CubeFace {
    pub axis: usize,
    pub sign: f32,
    /// u − u_r, v − v_r at texel (0, 0)'s outer corner; texel (i, j)'s centre is at
    /// `lo + ((i + ½)·du[0], (j + ½)·du[1])`.
    pub lo: [f32; 2],
    /// Texel size in u and v: at most the volume's spacing 1/N at the face's farthest slice,
    /// finer nearer the light.
    pub du: [f32; 2],
    /// Texels across, in u and v.
    pub size: [u32; 2],
    /// Slice k lies at p_a = `slice0 + sign·k·delta` (at most 1/N apart, from the box's
    /// nearest point to its farthest, or from the light when it is inside the box's slab),
    /// at depth `d0 + k·delta`.
    pub slice0: f32,
    pub d0: f32,
    pub delta: f32,
    pub slices: u32,
    /// The reference point's coordinate along a, its depth D_r, and (u_r, v_r).
    pub r_a: f32,
    pub d_r: f32,
    pub uv_r: [f32; 2],
    /// Image texel of the face's texel (0, 0) in slice 0, where [`pack`] put the face.
    pub origin: [u32; 3],
}

/// The light volume of a point light on six projective grids, one per face of a cube
/// around the light (a cube shadow map's layout, with depth slices): every column of texels
/// lies on one ray from the light, so the shear's column walk fills it with nothing
/// resampled. Faces that hold no point of the unit cube are left out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CubeFrame {
    /// The light, in volume space.
    pub light: Vec3,
    pub faces: [Option<CubeFace>; CUBE_FACES],
    /// Texels of the image the faces are packed into.
    pub extent: [u32; 3],
}

impl CubeFrame {
    /// The grid for a point light at `light` (volume space) and resolution `n`. None when
    /// the position is not finite.
    pub fn new(light: Vec3, n: u32) -> Option<Self> {
        if !light.is_finite() {
            return None;
        }
        let l = light.to_array().map(f64::from);
        let nf = f64::from(n.max(1));
        let mut faces = [None; CUBE_FACES];
        for (f, slot) in faces.iter_mut().enumerate() {
            let (a, sign) = (f / 2, if f % 2 == 0 { 1.0 } else { -1.0 });
            // Depth of the box's nearest and farthest points on this side of the light.
            let (e0, e1) = (sign * -l[a], sign * (1.0 - l[a]));
            let (near, far) = (e0.min(e1).max(0.0), e0.max(e1));
            if far <= 0.0 {
                continue;
            }
            // The reference point: on the far slice, centred across.
            let r_a = l[a] + sign * far;
            let du = 1.0 / (nf * far);
            let mut lo = [0.0; 2];
            let mut size = [0; 2];
            let mut dus = [0.0; 2];
            let mut uv_r = [0.0; 2];
            let mut empty = false;
            for (k, axis) in [(a + 1) % 3, (a + 2) % 3].into_iter().enumerate() {
                let u_r = (0.5 - l[axis]) / far;
                uv_r[k] = u_r as f32;
                // u = d_b / D over the box's extent in b and this face's depths, within the
                // pyramid |u| <= 1 (D > 0 but for the light's own point), as u − u_r.
                let (mut u0, mut u1) = (f64::INFINITY, f64::NEG_INFINITY);
                for d in [near.max(1e-9 * far), far] {
                    for q in [-0.5, 0.5] {
                        // (q_b − u_r·(D − D_r)) / D at p_b = ½ + q.
                        let u = (q - u_r * (d - far)) / d;
                        u0 = u0.min(u);
                        u1 = u1.max(u);
                    }
                }
                let (lo_pyr, hi_pyr) = (-1.0 - u_r, 1.0 - u_r);
                if u0.max(lo_pyr) > u1.min(hi_pyr) {
                    empty = true;
                }
                // Where the pyramid's side (|u| = 1, the seam with the next face) bounds the
                // range, half a texel more: a lookup at the seam interpolates true values of
                // this face. Where the box bounds it, none: a column past the box would hold
                // τ = 0 and brighten the box's edge; the outer columns are the box's edge
                // rays instead.
                let a0 = if u0 < lo_pyr { lo_pyr - 0.5 * du } else { u0 };
                let b0 = if u1 > hi_pyr { hi_pyr + 0.5 * du } else { u1 };
                // Texel centres from a0 to b0 inclusive, no farther apart than du.
                let texels = ((b0 - a0) / du - 1e-3).ceil().max(1.0) as u32 + 1;
                let spacing = (b0 - a0).max(0.0) / f64::from(texels - 1);
                size[k] = texels;
                lo[k] = (a0 - 0.5 * spacing) as f32;
                dus[k] = spacing.max(1e-30 * du) as f32;
            }
            if empty {
                continue;
            }
            let slices = ((far - near) * nf - 1e-3).ceil().max(1.0) as u32 + 1;
            *slot = Some(CubeFace {
                axis: a,
                sign: sign as f32,
                lo,
                du: dus,
                size,
                slice0: (l[a] + sign * near) as f32,
                d0: near as f32,
                delta: ((far - near) / f64::from(slices - 1)) as f32,
                slices,
                r_a: r_a as f32,
                d_r: far as f32,
                uv_r,
                origin: [0; 3],
            });
        }
        let extent = pack(&mut faces);
        Some(CubeFrame {
            light,
            faces,
            extent,
        })
    }

    /// Texels in the image.
    pub fn texels(&self) -> u64 {
        self.extent.iter().map(|&e| u64::from(e)).product()
    }

    /// Texels of the faces, the ones the light pass writes (the image's others are padding).
    pub fn face_texels(&self) -> u64 {
        self.faces
            .iter()
            .flatten()
            .map(|c| u64::from(c.size[0]) * u64::from(c.size[1]) * u64::from(c.slices))
            .sum()
    }

    /// The light pass runs one workgroup per tile of 8×8 columns of the faces kept, tiles
    /// numbered face after face: no workgroup for the packing's padding or for a face left
    /// out, and about the same work in any contiguous share of the dispatch (lavapipe
    /// splits it so; a layer of workgroups per face of the cube cost it ~80 ms of empty
    /// ones, and faces of unequal size one core's idling). Returns each kept face with its
    /// first tile, and the total.
    pub fn tiles(&self) -> (Vec<(usize, u32)>, u32) {
        let mut out = Vec::new();
        let mut total = 0;
        for (f, face) in self.faces.iter().enumerate() {
            if let Some(c) = face {
                out.push((f, total));
                total += c.size[0].div_ceil(8) * c.size[1].div_ceil(8);
            }
        }
        (out, total)
    }

    /// The uniform block's `light_columns`: (face, first tile) of each face kept, two
    /// pairs per vector, and (faces kept, tiles) in the last.
    pub fn column_table(&self) -> [[u32; 4]; 4] {
        let (faces, total) = self.tiles();
        let mut out = [[0; 4]; 4];
        for (i, (f, start)) in faces.iter().enumerate() {
            out[i / 2][2 * (i % 2)] = *f as u32;
            out[i / 2][2 * (i % 2) + 1] = *start;
        }
        out[3] = [faces.len() as u32, total, 0, 0];
        out
    }

    /// Threads of the light pass's dispatch: a workgroup of 8×8 per tile, [`TILE_ROW`]
    /// workgroups wide (fewer for a small grid), as many rows as the tiles need.
    pub fn dispatch(&self) -> [u32; 2] {
        let total = self.tiles().1.max(1);
        let width = total.min(TILE_ROW);
        [8 * width, 8 * total.div_ceil(width)]
    }

    /// The face holding volume point p, and p's continuous texel coordinates in it (texel
    /// centres at + ½; z counts slices from the face's first). As the march's lookup.
    pub fn locate(&self, p: Vec3) -> Option<(usize, Vec3)> {
        let d = p - self.light;
        let a = longest_axis(d);
        let f = 2 * a + usize::from(d[a] < 0.0);
        let c = self.faces[f]?;
        let q_a = p[a] - c.r_a;
        let depth = (c.d_r + c.sign * q_a).max(1e-30);
        let du = (p[(a + 1) % 3] - 0.5 - c.uv_r[0] * c.sign * q_a) / depth;
        let dv = (p[(a + 2) % 3] - 0.5 - c.uv_r[1] * c.sign * q_a) / depth;
        let t = Vec3::new(
            (du - c.lo[0]) / c.du[0],
            (dv - c.lo[1]) / c.du[1],
            c.sign * (p[a] - c.slice0) / c.delta + 0.5,
        );
        Some((f, t))
    }

    /// The volume point at continuous texel coordinates t of face f (inverse of
    /// [`Self::locate`]). As the light pass places its texels.
    pub fn point(&self, f: usize, t: Vec3) -> Option<Vec3> {
        let c = self.faces[f]?;
        let (b, cc) = ((c.axis + 1) % 3, (c.axis + 2) % 3);
        let duv = [c.lo[0] + t.x * c.du[0], c.lo[1] + t.y * c.du[1]];
        let p_a = c.slice0 + c.sign * (t.z - 0.5) * c.delta;
        let q_a = p_a - c.r_a;
        let mut p = Vec3::ZERO;
        p[c.axis] = p_a;
        p[b] = 0.5 + c.d_r * duv[0] + c.sign * q_a * (c.uv_r[0] + duv[0]);
        p[cc] = 0.5 + c.d_r * duv[1] + c.sign * q_a * (c.uv_r[1] + duv[1]);
        Some(p)
    }

    /// The uniform block's `light_faces`, four vectors per face (zeros for one left out):
    /// (u0 − u_r, v0 − v_r, 1/du, 1/dv), (width, height, slices, 1/delta),
    /// (origin x, y, z, slice 0's p_a), (u_r, v_r, D_r, r_a).
    pub fn params(&self) -> [[f32; 4]; FACE_VECS * CUBE_FACES] {
        let mut out = [[0.0; 4]; FACE_VECS * CUBE_FACES];
        for (f, face) in self.faces.iter().enumerate() {
            if let Some(c) = face {
                let [x, y, z] = c.origin.map(|o| o as f32);
                out[FACE_VECS * f] = [c.lo[0], c.lo[1], 1.0 / c.du[0], 1.0 / c.du[1]];
                out[FACE_VECS * f + 1] = [
                    c.size[0] as f32,
                    c.size[1] as f32,
                    c.slices as f32,
                    1.0 / c.delta.max(1e-30),
                ];
                out[FACE_VECS * f + 2] = [x, y, z, c.slice0];
                out[FACE_VECS * f + 3] = [c.uv_r[0], c.uv_r[1], c.d_r, c.r_a];
            }
        }
        out
    }
}

/// Packs the faces into one image: in layers along z ([`pack_layers`]), or side by side in a
/// row along x or y where that saves a third of the texels or more (a light near the box,
/// whose faces differ most in depth; short of that the layers' layout stores faster on
/// lavapipe, 96 against 106 ms for the 3.7 N³ grid of a light at (1.7, 1.4, 1.6)). A row is
/// not taken when it would be longer than 2048 texels and than the layers' longest side
/// (the common limit on a 3D image's side). Returns the image's extent.
fn pack(faces: &mut [Option<CubeFace>; CUBE_FACES]) -> [u32; 3] {
    let mut best = *faces;
    let mut extent = pack_layers(&mut best);
    let limit = extent.iter().copied().max().unwrap_or(1).max(2048);
    let texels = |e: &[u32; 3]| e.iter().map(|&x| u64::from(x)).product::<u64>();
    for axis in [0, 1] {
        let mut row = *faces;
        let mut at = 0;
        let mut e = [1, 1, 1];
        for c in row.iter_mut().flatten() {
            c.origin = [0; 3];
            c.origin[axis] = at;
            at += c.size[axis];
            e[1 - axis] = e[1 - axis].max(c.size[1 - axis]);
            e[2] = e[2].max(c.slices);
        }
        e[axis] = at.max(1);
        if e[axis] <= limit && 3 * texels(&e) <= 2 * texels(&extent) {
            (best, extent) = (row, e);
        }
    }
    *faces = best;
    extent
}

/// Packs the faces in layers along z: in order of depth (slices), then area, each goes to
/// the current layer (a slab of the image as deep as its first face) on a shelf with room,
/// or on a new shelf, or else opens a new layer. Returns the image's extent.
fn pack_layers(faces: &mut [Option<CubeFace>; CUBE_FACES]) -> [u32; 3] {
    let width = faces.iter().flatten().map(|c| c.size[0]).max().unwrap_or(1);
    let height = faces.iter().flatten().map(|c| c.size[1]).max().unwrap_or(1);
    let mut order: Vec<usize> = (0..CUBE_FACES).filter(|&f| faces[f].is_some()).collect();
    order.sort_by_key(|&f| {
        let c = faces[f]
            .as_ref()
            .map_or((0, 0), |c| (c.slices, c.size[0] * c.size[1]));
        (std::cmp::Reverse(c.0), std::cmp::Reverse(c.1), f)
    });
    // The current layer's z and depth, and its shelves: (y, height, next free x).
    let (mut z, mut depth) = (0, 0);
    let mut shelves: Vec<(u32, u32, u32)> = Vec::new();
    for f in order {
        let Some(c) = faces[f].as_mut() else { continue };
        let [w, h] = c.size;
        let shelf = shelves.iter_mut().find(|s| h <= s.1 && s.2 + w <= width);
        let at = if let Some(s) = shelf.filter(|_| depth > 0) {
            s.2 += w;
            Some([s.2 - w, s.0])
        } else {
            let top = shelves.last().map_or(0, |s| s.0 + s.1);
            (depth > 0 && top + h <= height).then(|| {
                shelves.push((top, h, w));
                [0, top]
            })
        };
        let [x, y] = at.unwrap_or_else(|| {
            z += depth;
            depth = c.slices;
            shelves = vec![(0, h, w)];
            [0, 0]
        });
        c.origin = [x, y, z];
    }
    [width, height, (z + depth).max(1)]
}

impl CubeFace {
    /// Direction of the column at continuous texel coordinates (x, y), in volume units per
    /// unit depth: component a is the face's sign.
    pub fn direction(&self, x: f32, y: f32) -> Vec3 {
        let mut dir = Vec3::ZERO;
        dir[self.axis] = self.sign;
        dir[(self.axis + 1) % 3] = self.uv_r[0] + self.lo[0] + x * self.du[0];
        dir[(self.axis + 2) % 3] = self.uv_r[1] + self.lo[1] + y * self.du[1];
        dir
    }
}

/// Applies an affine map to p.
pub fn apply(m: &Affine, p: Vec3) -> Vec3 {
    let row = |r: &[f32; 4]| r[0] * p.x + r[1] * p.y + r[2] * p.z + r[3];
    Vec3::new(row(&m[0]), row(&m[1]), row(&m[2]))
}

#[cfg(test)]
mod tests;
