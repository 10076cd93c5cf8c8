//! The dense density grid every layer passes around: generated, read from a file, uploaded,
//! measured. Its file formats live in [`crate::io`].

/// A single-channel density grid, x fastest.
#[derive(Clone, Debug, PartialEq)]
pub struct Volume {
    /// Resolution along x, y, z.
    pub dims: [usize; 3],
    /// Densities, `dims[0] * dims[1] * dims[2]` values, x fastest.
    pub data: Vec<f32>,
    /// Bounding box: min x, y, z then max x, y, z (world units of the file's origin).
    pub bbox: [f32; 6],
}

impl Volume {
    /// The `volume.center` and `volume.extent` that place the grid where its file's box
    /// (`bbox`: min x, y, z, then max) puts it.
    pub fn center_extent(&self) -> ([f32; 3], [f32; 3]) {
        let b = self.bbox;
        let center = [0, 1, 2].map(|a| 0.5 * (b[a] + b[a + 3]));
        let extent = [0, 1, 2].map(|a| b[a + 3] - b[a]);
        (center, extent)
    }

    /// A volume of `dims` filled with `value`, in the unit box.
    pub fn filled(dims: [usize; 3], value: f32) -> Self {
        Volume {
            dims,
            data: vec![value; dims[0] * dims[1] * dims[2]],
            bbox: [0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        }
    }

    /// Number of voxels.
    pub fn len(&self) -> usize {
        self.data.len()
    }

    /// True when the volume holds no voxel.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Linear index of voxel (x, y, z).
    pub fn index(&self, x: usize, y: usize, z: usize) -> usize {
        x + self.dims[0] * (y + self.dims[1] * z)
    }

    /// Density at voxel (x, y, z).
    pub fn at(&self, x: usize, y: usize, z: usize) -> f32 {
        self.data[self.index(x, y, z)]
    }
}
