//! The plan derived from a scene: which passes run, which shader features are compiled in,
//! which resources are allocated (and how large), and what was left out and why.
//! Plain Rust, no Vulkan: `miga render --explain` prints it, `--json` includes it.

use crate::gpu::occupancy::BRICK;
use crate::gpu::passes::params::Features;
use crate::model::scene::{CrustShape, DensityFormat, LightKind, LightMethod, Scene, ShadowMode};
use serde::Serialize;

/// One pass and whether it runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlannedPass {
    pub name: &'static str,
    pub runs: bool,
    pub why: String,
}

/// One shader feature (a specialization constant) and its value.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlannedFeature {
    pub name: &'static str,
    pub value: String,
    pub compiled_in: bool,
}

/// One device resource.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlannedResource {
    pub name: &'static str,
    pub size: String,
    pub format: &'static str,
    pub bytes: u64,
}

/// Everything a render of a scene does and does not do.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    pub passes: Vec<PlannedPass>,
    pub features: Vec<PlannedFeature>,
    pub resources: Vec<PlannedResource>,
    pub left_out: Vec<String>,
    /// What was fitted to the volume and the device (scaled steps and light volume, the
    /// density format chosen), set by [`scale::fit`] and the density format's resolution.
    pub fitted: Vec<String>,
}

impl Plan {
    /// The plan for rendering `scene` with a volume of `dims` voxels.
    pub fn of(scene: &Scene, dims: [usize; 3]) -> Plan {
        let f = Features::of(scene);
        let mut left_out = Vec::new();
        let light_why = match (scene.light.kind, scene.render.shadows) {
            (LightKind::None, _) => {
                left_out.push(
                    "light pass and light volume: the scene has no light ([light] kind = \"none\")"
                        .into(),
                );
                "no light".to_string()
            }
            (_, ShadowMode::None) => {
                left_out.push("light pass and light volume: shadows = \"none\" (T_L = 1)".into());
                "shadows = none".to_string()
            }
            (_, ShadowMode::Naive) => {
                left_out.push(
                    "light pass and light volume: naive shadows march toward the light per sample"
                        .into(),
                );
                "naive shadow rays instead".to_string()
            }
            (_, ShadowMode::Precomputed) => {
                let how = match scene.light_method() {
                    LightMethod::Sweep => "the sweep, slice by slice",
                    LightMethod::Auto | LightMethod::March => "the per-voxel march",
                    LightMethod::Shear => "the shear, one thread per light ray",
                };
                format!(
                    "precomputed shadows by {how} (skipped when the cached light volume still matches)"
                )
            }
        };
        // The profiler's name for the pass that fills the light volume.
        let light_pass = crate::gpu::passes::light_pass_name(scene.light_method());
        let mut passes = vec![PlannedPass {
            name: light_pass,
            runs: f.needs_light_volume(),
            why: light_why,
        }];
        let mut resources = resources(scene, dims, &f);
        scatter::plan(scene, &f, &mut passes, &mut resources, &mut left_out);
        passes.push(PlannedPass {
            name: "march",
            runs: true,
            why: "primary rays into the frame".into(),
        });
        let features = features(scene, &f, &mut left_out);
        Plan {
            passes,
            features,
            resources,
            left_out,
            fitted: Vec::new(),
        }
    }

    /// The plan as a few aligned lines for a person.
    pub fn to_text(&self) -> String {
        let mut out = String::from("passes:\n");
        for p in &self.passes {
            let state = if p.runs { "runs" } else { "left out" };
            out += &format!("  {:<18} {:<9} {}\n", p.name, state, p.why);
        }
        out += "shader features (specialization constants):\n";
        for f in &self.features {
            let state = if f.compiled_in {
                "compiled in"
            } else {
                "compiled out"
            };
            out += &format!("  {:<18} {:<13} {}\n", f.name, state, f.value);
        }
        out += "resources:\n";
        for r in &self.resources {
            out += &format!(
                "  {:<18} {:<16} {:<8} {:>10}\n",
                r.name,
                r.size,
                r.format,
                human_bytes(r.bytes)
            );
        }
        let total: u64 = self.resources.iter().map(|r| r.bytes).sum();
        out += &format!(
            "  {:<18} {:<16} {:<8} {:>10}\n",
            "total",
            "",
            "",
            human_bytes(total)
        );
        if !self.left_out.is_empty() {
            out += "left out:\n";
            for l in &self.left_out {
                out += &format!("  - {l}\n");
            }
        }
        if !self.fitted.is_empty() {
            out += "fitted to the volume and device:\n";
            for l in &self.fitted {
                out += &format!("  - {l}\n");
            }
        }
        out
    }
}

fn features(scene: &Scene, f: &Features, left_out: &mut Vec<String>) -> Vec<PlannedFeature> {
    let feature = |name, compiled_in, value: String| PlannedFeature {
        name,
        value,
        compiled_in,
    };
    let shadows = ["none", "precomputed", "naive"][f.shadow_mode as usize];
    let light = ["none", "directional", "point"][f.light_kind as usize];
    let crust = scene.crust.shape.name();
    if f.crust_shape == 0 {
        left_out.push("crust code: [crust] shape = \"none\"".into());
    }
    if f.num_cuts == 0 {
        left_out.push("cut code and cut clipping: no [[cut]] tables".into());
    }
    if f.num_bites == 0 {
        left_out.push("bite code: no [[bite]] tables".into());
    }
    if !f.slices {
        left_out.push("slice-gap code: [slices] count < 2".into());
    }
    if !f.specular {
        left_out.push("specular term: material.specular = 0 or no light".into());
    }
    if !f.backlight {
        left_out.push("backlight: the background is black".into());
    }
    if !f.skip_empty {
        left_out.push("empty-space skipping: render.empty_space_skipping = false".into());
    }
    if !f.clip {
        left_out
            .push("ray clipping to cuts and crust outline: render.clip_to_material = false".into());
    }
    vec![
        feature("shadows", f.shadow_mode != 0, shadows.into()),
        feature(
            "light",
            f.light_kind != 0,
            if f.cube_grid {
                format!("{light}, its light volume on a cube grid around it")
            } else {
                light.into()
            },
        ),
        feature("crust", f.crust_shape != 0, crust_value(scene, crust)),
        feature("cuts", f.num_cuts != 0, f.num_cuts.to_string()),
        feature("bites", f.num_bites != 0, f.num_bites.to_string()),
        feature(
            "slices",
            f.slices,
            format!("{} slices, gap {}", scene.slices.count, scene.slices.gap),
        ),
        feature(
            "specular",
            f.specular,
            format!("material.specular = {}", scene.material.specular),
        ),
        feature(
            "backlight",
            f.backlight,
            format!("background = {:?}", scene.image.background),
        ),
        feature(
            "empty skipping",
            f.skip_empty,
            format!("bricks of {BRICK}^3 voxels"),
        ),
        feature(
            "ray clipping",
            f.clip,
            "rays start and end where material can be".into(),
        ),
    ]
}

/// The crust shape, and its browning and colour gradient when it has one.
fn crust_value(scene: &Scene, shape: &str) -> String {
    let c = &scene.crust;
    match c.shape {
        CrustShape::None => shape.into(),
        _ => format!(
            "{shape}, thickness {}, browning {} ({} gradient){}",
            c.thickness,
            c.browning,
            scene.material.gradient.name(),
            if c.shape == CrustShape::Loaf {
                format!(", dome {}", c.dome)
            } else {
                String::new()
            }
        ),
    }
}

fn resources(scene: &Scene, dims: [usize; 3], f: &Features) -> Vec<PlannedResource> {
    let voxels = (dims[0] * dims[1] * dims[2]) as u64;
    let bricks: u64 = dims.iter().map(|&d| d.div_ceil(BRICK) as u64).product();
    let (w, h) = (u64::from(scene.image.width), u64::from(scene.image.height));
    let density = scene.render.density_format;
    let mut out = vec![PlannedResource {
        name: "density",
        size: format!("{}x{}x{}", dims[0], dims[1], dims[2]),
        format: density_label(density),
        bytes: density.texel_bytes() * voxels,
    }];
    if f.needs_light_volume() {
        // light_res³, or the shear's sheared or cube grid (wider across the light).
        let e = crate::gpu::passes::params::LightGrid::of(scene).extent();
        let n = scene.render.light_res;
        let lf = scene.render.light_format;
        let (format, texel) = (lf.name(), lf.texel_bytes());
        out.push(PlannedResource {
            name: "light volume",
            size: if e == [n; 3] {
                format!("{n}^3")
            } else {
                format!("{}x{}x{}", e[0], e[1], e[2])
            },
            format,
            bytes: texel * e.iter().map(|&d| u64::from(d)).product::<u64>(),
        });
    } else {
        // The march's descriptor layout has a light-volume slot; a 1-voxel image fills it.
        out.push(PlannedResource {
            name: "light placeholder",
            size: "1^3".into(),
            format: "r16f",
            bytes: 2,
        });
    }
    out.push(PlannedResource {
        name: "occupancy",
        size: format!("{bricks} bricks"),
        format: "u32",
        bytes: 4 * bricks,
    });
    out.push(PlannedResource {
        name: "frame",
        size: format!("{w}x{h}"),
        format: "rgba32f",
        bytes: 16 * w * h,
    });
    out.push(PlannedResource {
        name: "frame readback",
        size: format!("{w}x{h}"),
        format: "rgba32f",
        bytes: 16 * w * h,
    });
    out
}

/// The density resource's format as the resource table names formats (`auto` not yet
/// resolved counts f32's bytes).
fn density_label(f: DensityFormat) -> &'static str {
    match f {
        DensityFormat::Auto => "auto",
        DensityFormat::R8 => "r8",
        DensityFormat::R16 => "r16",
        DensityFormat::R16f => "r16f",
        DensityFormat::F32 => "r32f",
    }
}

fn human_bytes(b: u64) -> String {
    if b >= 1 << 30 {
        format!("{:.2} GiB", b as f64 / (1u64 << 30) as f64)
    } else if b >= 1 << 20 {
        format!("{:.1} MiB", b as f64 / (1u64 << 20) as f64)
    } else if b >= 1 << 10 {
        format!("{:.1} KiB", b as f64 / 1024.0)
    } else {
        format!("{b} B")
    }
}

pub mod limits;
pub mod scale;
mod scatter;
#[cfg(test)]
mod tests;
