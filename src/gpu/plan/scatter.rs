//! The plan's part for light inside the crumb: the occlusion and multiple-scattering passes,
//! their volumes, and why a scene leaves them out.

use super::{PlannedPass, PlannedResource};
use crate::gpu::passes::params::{multiple_left_out, Features};
use crate::model::scene::{ScatterMethod, Scene};

/// The two passes (in the order they run, before the march), their volumes, and what was
/// left out; appended to the plan by [`super::Plan::of`].
pub(super) fn plan(
    scene: &Scene,
    f: &Features,
    passes: &mut Vec<PlannedPass>,
    resources: &mut Vec<PlannedResource>,
    left_out: &mut Vec<String>,
) {
    let r = &scene.render;
    let (on, dirs) = (f.needs_occlusion(), r.scatter_dirs);
    passes.push(PlannedPass {
        name: "occlusion",
        runs: on,
        why: if on {
            format!(
                "the sky's visibility: mean transmittance over {dirs} directions per voxel of \
                 {}³ (skipped when the cached volume still matches)",
                r.occlusion_res
            )
        } else {
            "no sky".into()
        },
    });
    if on {
        resources.push(PlannedResource {
            name: "occlusion volume",
            size: format!("{}^3", r.occlusion_res),
            format: "r16f",
            bytes: 2 * u64::from(r.occlusion_res).pow(3),
        });
    } else {
        left_out
            .push("occlusion pass and volume: the scene has no sky ([sky] radiance = 0)".into());
    }
    let why_not = multiple_left_out(scene);
    passes.push(PlannedPass {
        name: "scatter",
        runs: why_not.is_none(),
        why: match (why_not, r.scatter_method) {
            (Some(why), _) => why.to_string(),
            (None, ScatterMethod::Octaves) => {
                format!(
                    "orders >= 2 by octaves from the light volume, {}³",
                    r.scatter_res
                )
            }
            (None, ScatterMethod::Transfer) => format!(
                "orders 2..{} propagated over {dirs} directions per voxel of {}³, then the \
                 transfer's geometric tail (skipped when the cached volume still matches)",
                r.scatter_orders, r.scatter_res
            ),
        },
    });
    match why_not {
        Some(why) => left_out.push(format!("multiple-scattering pass and volumes: {why}")),
        None => resources.push(PlannedResource {
            name: "multiple-scattering volumes",
            size: format!("4 x {}^3", r.scatter_res),
            format: "rgba16f",
            bytes: 4 * 8 * u64::from(r.scatter_res).pow(3),
        }),
    }
}
