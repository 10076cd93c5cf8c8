//! The uniform block every pass reads (`Params` in shaders/common/params.glsl) and the
//! specialization constants, derived from a scene. Pure conversion, no device calls.

use crate::gpu::light_grid::{CubeFrame, ShearFrame, CUBE_FACES, FACE_VECS, IDENTITY};
use crate::model::color::gradient;
use crate::model::scene::{
    CrustShape, LightFormat, LightKind, LightMethod, ScatterMethod, Scattering, Scene, ShadowMode,
    MAX_CUTS,
};
use crate::model::shape::MAX_BITES;
use glam::Vec3;

use super::abi::spec_id;
pub use super::abi::GpuParams;

/// Feature switches compiled into the shaders as specialization constants (the table in
/// shaders/abi.rs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Features {
    pub shadow_mode: u32,
    pub light_kind: u32,
    pub crust_shape: u32,
    pub num_cuts: u32,
    pub specular: bool,
    pub skip_empty: bool,
    /// Rays clipped to where material can be (the default), or marched across the whole box.
    pub clip: bool,
    /// A non-black background seen through the volume.
    pub backlight: bool,
    /// Count samples per row into a counters buffer (set by the renderer, not the scene).
    pub count_samples: bool,
    pub num_bites: u32,
    pub slices: bool,
    /// The light volume is a point light's cube grid (the shear), not a box-aligned one.
    pub cube_grid: bool,
    /// Henyey–Greenstein phase (g ≠ 0 and a light); isotropic otherwise.
    pub phase_hg: bool,
    /// The march adds the multiple-scattering volume.
    pub multiple: bool,
    /// A sky seen through the occlusion volume.
    pub sky: bool,
    /// The multiple-scattering pass uses the octaves instead of the transfer.
    pub octaves: bool,
}

impl Features {
    /// What `scene` needs compiled in.
    pub fn of(scene: &Scene) -> Self {
        let light_kind = match scene.light.kind {
            LightKind::None => 0,
            LightKind::Directional => 1,
            LightKind::Point => 2,
        };
        let shadow_mode = match (scene.light.kind, scene.render.shadows) {
            (LightKind::None, _) | (_, ShadowMode::None) => 0,
            (_, ShadowMode::Precomputed) => 1,
            (_, ShadowMode::Naive) => 2,
        };
        Features {
            shadow_mode,
            light_kind,
            crust_shape: match scene.crust.shape {
                CrustShape::None => 0,
                CrustShape::Cylinder => 1,
                CrustShape::Box => 2,
                CrustShape::Loaf => 3,
            },
            num_cuts: scene.cut.len() as u32,
            specular: scene.material.specular > 0.0 && light_kind != 0,
            skip_empty: scene.render.empty_space_skipping,
            clip: scene.render.clip_to_material,
            backlight: scene.image.background.iter().any(|&c| c > 0.0),
            count_samples: false,
            num_bites: scene.bite.len() as u32,
            slices: scene.slices.active(),
            cube_grid: matches!(LightGrid::of(scene), LightGrid::Cube(_)),
            phase_hg: scene.material.phase_g != 0.0 && light_kind != 0,
            multiple: needs_multiple(scene),
            sky: scene.sky.active(),
            octaves: needs_multiple(scene) && scene.render.scatter_method == ScatterMethod::Octaves,
        }
    }

    /// The values of the specialization constants, by `constant_id` ([`spec_id`]).
    pub fn constants(&self) -> [u32; spec_id::COUNT] {
        let mut c = [0; spec_id::COUNT];
        c[spec_id::SHADOW_MODE] = self.shadow_mode;
        c[spec_id::LIGHT_KIND] = self.light_kind;
        c[spec_id::CRUST_SHAPE] = self.crust_shape;
        c[spec_id::NUM_CUTS] = self.num_cuts;
        c[spec_id::SPECULAR] = self.specular.into();
        c[spec_id::SKIP_EMPTY] = self.skip_empty.into();
        c[spec_id::COUNT_SAMPLES] = self.count_samples.into();
        c[spec_id::BACKLIGHT] = self.backlight.into();
        c[spec_id::NUM_BITES] = self.num_bites;
        c[spec_id::SLICES] = self.slices.into();
        c[spec_id::CLIP_TO_MATERIAL] = self.clip.into();
        c[spec_id::CUBE_GRID] = self.cube_grid.into();
        c[spec_id::PHASE_HG] = self.phase_hg.into();
        c[spec_id::MULTIPLE] = self.multiple.into();
        c[spec_id::SKY] = self.sky.into();
        c[spec_id::OCTAVES] = self.octaves.into();
        c
    }

    /// True when the occlusion pass must fill an occlusion volume.
    pub fn needs_occlusion(&self) -> bool {
        self.sky
    }

    /// True when a light pass must fill a light volume.
    pub fn needs_light_volume(&self) -> bool {
        self.shadow_mode == 1
    }
}

/// Why `scene` runs no multiple-scattering pass, or `None` when it runs one: it asks for
/// single scattering, its albedo is (nearly) 0, or nothing lights it.
pub fn multiple_left_out(scene: &Scene) -> Option<&'static str> {
    let m = &scene.material;
    let top = |c: [f32; 3]| c.iter().fold(0.0f32, |a, &b| a.max(b));
    let crust_seen = scene.crust.shape != CrustShape::None;
    let albedo =
        m.diffuse * top(m.crumb_color).max(if crust_seen { top(m.crust_color) } else { 0.0 });
    let lit = (scene.light.kind != LightKind::None
        && scene.light.intensity > 0.0
        && scene.light.color.iter().any(|&c| c > 0.0))
        || scene.sky.active();
    if scene.render.scattering == Scattering::Single {
        Some("render.scattering = \"single\"")
    } else if albedo < 1e-3 {
        Some("albedo (colour · diffuse) ≈ 0: nothing scatters")
    } else if !lit {
        Some("no light and no sky")
    } else {
        None
    }
}

/// True when the march adds the multiple-scattering volume.
pub fn needs_multiple(scene: &Scene) -> bool {
    multiple_left_out(scene).is_none()
}

/// Everything the light volume depends on. A render whose key equals the cached volume's
/// key skips the light pass: camera, image size, colours, ambient/diffuse/specular, light
/// colour and intensity, primary steps and empty-space skipping are not part of it.
#[derive(Clone, Debug, PartialEq)]
pub struct LightKey {
    kind: LightKind,
    /// Unit direction toward a directional light, or the position of a point light.
    light: [f32; 3],
    extinction: f32,
    center: [f32; 3],
    extent: [f32; 3],
    crust: (CrustShape, f32, f32),
    /// Loaf dome height (0 for other shapes, which do not use it).
    dome: f32,
    cuts: Vec<[f32; 4]>,
    bites: Vec<[f32; 6]>,
    /// Slice count (0 when inactive), normal and gap.
    slices: (u32, [f32; 3], f32),
    shadow_steps: u32,
    light_res: u32,
    light_format: LightFormat,
    light_method: LightMethod,
    clip: bool,
}

impl LightKey {
    /// How the light volume is filled.
    pub fn method(&self) -> LightMethod {
        self.light_method
    }

    /// The key of `scene`'s light volume.
    pub fn of(scene: &Scene) -> Self {
        let l = &scene.light;
        let light = match l.kind {
            LightKind::Point => l.position,
            LightKind::Directional => toward_light(l).to_array(),
            LightKind::None => [0.0; 3],
        };
        let r = &scene.render;
        LightKey {
            kind: l.kind,
            light,
            extinction: scene.material.extinction,
            center: scene.volume.center,
            extent: scene.volume.extent,
            crust: (
                scene.crust.shape,
                scene.crust.thickness,
                scene.crust.density,
            ),
            cuts: scene
                .cut
                .iter()
                .map(|c| [c.normal[0], c.normal[1], c.normal[2], c.offset])
                .collect(),
            dome: if scene.crust.shape == CrustShape::Loaf {
                scene.crust.dome
            } else {
                0.0
            },
            bites: scene
                .bite
                .iter()
                .map(|b| {
                    let (c, r) = (b.center, b.radii);
                    [c[0], c[1], c[2], r[0], r[1], r[2]]
                })
                .collect(),
            slices: if scene.slices.active() {
                let s = &scene.slices;
                (s.count, s.normal, s.gap)
            } else {
                (0, [0.0; 3], 0.0)
            },
            shadow_steps: r.shadow_steps,
            light_res: r.light_res,
            light_format: r.light_format,
            light_method: scene.light_method(),
            clip: r.clip_to_material,
        }
    }
}

/// Unit camera basis (right, up, forward) for a scene's camera.
pub fn camera_basis(scene: &Scene) -> (Vec3, Vec3, Vec3) {
    let c = &scene.camera;
    let fwd = (Vec3::from(c.target) - Vec3::from(c.position)).normalize();
    let right = fwd.cross(Vec3::from(c.up)).normalize();
    let up = right.cross(fwd);
    (right, up, fwd)
}

/// World length of the volume box's diagonal, which `steps` and `shadow_steps` divide.
pub fn box_diagonal(scene: &Scene) -> f32 {
    Vec3::from(scene.volume.extent).length()
}

/// Builds the uniform block for `scene`.
pub fn gpu_params(scene: &Scene) -> GpuParams {
    let (right, up, fwd) = camera_basis(scene);
    let c3 = |c: [f32; 3], w: f32| [c[0], c[1], c[2], w];
    let extent = Vec3::from(scene.volume.extent);
    let vol_min = Vec3::from(scene.volume.center) - 0.5 * extent;
    let diag = box_diagonal(scene);
    let r = &scene.render;
    let m = &scene.material;
    let l = &scene.light;
    let light_rgb = if l.kind == LightKind::None {
        [0.0; 3]
    } else {
        l.color.map(|c| c * l.intensity)
    };
    let tau_cap = match r.light_format {
        LightFormat::R16f => 65504.0,
        LightFormat::R32f => 1.0e30,
    };
    let mut cuts = [[0.0; 4]; MAX_CUTS];
    for (dst, cut) in cuts.iter_mut().zip(&scene.cut) {
        *dst = c3(cut.normal, cut.offset);
    }
    let mut bites = [[0.0; 4]; 2 * MAX_BITES];
    for (i, b) in scene.bite.iter().enumerate() {
        bites[2 * i] = c3(b.center, 0.0);
        bites[2 * i + 1] = c3(b.radii.map(|r| 1.0 / r), 0.0);
    }
    let (slice_n, slice_lo, slice_len) = scene.slices.frame();
    let ramp = gradient(m.crumb_color, m.crust_color, m.gradient);
    let aspect = scene.image.width as f32 / scene.image.height as f32;
    let grid = LightGrid::of(scene);
    let (map, unmap) = match &grid {
        LightGrid::Sheared(f) => (f.map, f.unmap),
        _ => (IDENTITY, IDENTITY),
    };
    let (faces, columns) = match &grid {
        LightGrid::Cube(c) => (c.params(), c.column_table()),
        _ => ([[0.0; 4]; FACE_VECS * CUBE_FACES], [[0; 4]; 4]),
    };
    GpuParams {
        cam_pos: scene.camera.position,
        tan_half_fov: (0.5 * scene.camera.fov_deg.to_radians()).tan(),
        cam_right: right.to_array(),
        aspect,
        cam_up: up.to_array(),
        cam_fwd: fwd.to_array(),
        vol_min: vol_min.to_array(),
        extinction: m.extinction,
        vol_size: extent.to_array(),
        primary_step: diag / r.steps as f32,
        background: scene.image.background,
        min_transmittance: r.min_transmittance,
        crumb_color: m.crumb_color,
        ambient: m.ambient,
        crust_color: m.crust_color,
        diffuse: m.diffuse,
        light_dir: toward_light(l).to_array(),
        specular: m.specular,
        light_pos: l.position,
        crust_thickness: scene.crust.thickness,
        light_color: light_rgb,
        crust_density: scene.crust.density,
        shadow_step: diag / r.shadow_steps as f32,
        tau_cap,
        width: scene.image.width,
        height: scene.image.height,
        light_res: r.light_res,
        brick: crate::gpu::occupancy::BRICK as u32,
        cuts,
        browning: scene.crust.browning,
        dome: scene.crust.dome,
        slice_normal: slice_n,
        slice_count: scene.slices.count as f32,
        slice_lo,
        slice_len,
        slice_gap: scene.slices.gap,
        bites,
        gradient: ramp.map(|c| c3(c, 0.0)),
        light_map: map,
        light_unmap: unmap,
        light_faces: faces,
        light_columns: columns,
        phase_g: m.phase_g,
        scatter_step: diag / r.scatter_steps as f32,
        sky: scene.sky.radiance,
        scatter_res: r.scatter_res,
        scatter_dirs: r.scatter_dirs,
        occlusion_res: r.occlusion_res,
        ..GpuParams::default()
    }
}

/// The grid of a scene's light volume: light_res³ voxel centres (the march and the sweep),
/// or the shear's grid, sheared along a directional light or a cube around a point light.
#[derive(Clone, Debug, PartialEq)]
pub enum LightGrid {
    Voxels(u32),
    Sheared(ShearFrame),
    Cube(Box<CubeFrame>),
}

impl LightGrid {
    /// The grid `scene`'s light pass fills (light_res³ also when it has no light pass).
    pub fn of(scene: &Scene) -> Self {
        let l = &scene.light;
        let r = &scene.render;
        let n = r.light_res;
        if r.shadows != ShadowMode::Precomputed || scene.light_method() != LightMethod::Shear {
            return LightGrid::Voxels(n);
        }
        let extent = Vec3::from(scene.volume.extent);
        let grid = match l.kind {
            LightKind::Directional => {
                ShearFrame::new(toward_light(l), extent, n).map(LightGrid::Sheared)
            }
            LightKind::Point => {
                let vol_min = Vec3::from(scene.volume.center) - 0.5 * extent;
                CubeFrame::new((Vec3::from(l.position) - vol_min) / extent, n)
                    .map(|c| LightGrid::Cube(Box::new(c)))
            }
            LightKind::None => None,
        };
        grid.unwrap_or(LightGrid::Voxels(n))
    }

    /// Texels of the light volume's image along each axis.
    pub fn extent(&self) -> [u32; 3] {
        match self {
            LightGrid::Voxels(n) => [*n; 3],
            LightGrid::Sheared(f) => f.extent,
            LightGrid::Cube(c) => c.extent,
        }
    }

    /// Texels the light pass writes (for a cube grid, its faces without the packing's
    /// padding).
    pub fn texels_written(&self) -> u64 {
        match self {
            LightGrid::Cube(c) => c.face_texels(),
            _ => self.extent().iter().map(|&e| u64::from(e)).product(),
        }
    }

    /// Threads (x, y) of the shear's light pass, one per column: the sheared grid's columns,
    /// or the cube grid's dispatch of tiles ([`CubeFrame::dispatch`]); unused by the other
    /// methods.
    pub fn columns(&self) -> [u32; 2] {
        match self {
            LightGrid::Cube(c) => c.dispatch(),
            _ => {
                let [x, y, _] = self.extent();
                [x, y]
            }
        }
    }
}

/// Unit vector toward a directional light (against the way its light travels); zero when
/// the direction is.
fn toward_light(l: &crate::model::scene::Light) -> Vec3 {
    -Vec3::from(l.direction).normalize_or_zero()
}

#[cfg(test)]
mod tests;
