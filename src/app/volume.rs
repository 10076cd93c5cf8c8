//! A scene's density volume made from its parameters, for programs and tests that want the
//! scene's crumb or noise without the command line's progress and files.

use crate::error::{Error, Result};
use crate::model::scene::{Scene, VolumeSource};
use crate::model::volume::Volume;

/// The density volume of `scene` at `size`³ voxels, grown (`[crumb]`) or computed
/// (`[noise]`); a scene that reads a `.vol` file has no volume to make.
pub fn make_volume(scene: &Scene, size: usize) -> Result<Volume> {
    match scene.volume.source {
        VolumeSource::Crumb => {
            let outline = crate::gen::crumb::Outline::of(&scene.crust);
            let seed = scene.volume.seed;
            crate::gen::crumb::generate_against(&scene.crumb, outline, size, seed, &mut |_| {})
                .map(|(v, _)| v)
        }
        VolumeSource::Noise => crate::gen::noise::generate(&scene.noise, size, scene.volume.seed),
        VolumeSource::File | VolumeSource::Vdb => Err(Error::invalid(
            "volume.source",
            format!("\"{:?}\"", scene.volume.source).to_lowercase(),
            "\"crumb\" or \"noise\" to make a volume (a file is read, not made)",
        )),
    }
}
