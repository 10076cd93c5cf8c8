//! What miga reads from an OpenVDB file itself, before handing it to `vdb-rs`: the magic
//! number and format version (vdb-rs panics on old versions and does not check the magic), and
//! per grid the transform (vdb-rs panics on maps it does not know) and the background value
//! (vdb-rs drops it). Layout from OpenVDB's `io/File.cc`, `Grid.cc`, `math/Maps.h` and
//! `tree/RootNode.h`: at a grid's position come its compression flags (u32), its metadata, its
//! transform (the map's type name, then its doubles) and the tree, which opens with the buffer
//! count (u32) and the root's background value.

use std::io::{Read, Seek, SeekFrom};

/// OpenVDB's magic number, the file's first 8 bytes (little endian).
const MAGIC: u64 = 0x5644_4220;
/// The oldest format miga reads: per-grid compression and node-mask compression (OpenVDB 3).
pub(super) const MIN_VERSION: u32 = 222;
/// Longest name (grid, metadata key or type, map type) miga accepts while scanning.
const MAX_NAME: u32 = 1 << 16;

/// The map from index space to world space: world = index · scale + translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// World size of one voxel along x, y, z.
    pub scale: [f64; 3],
    /// World position of index (0, 0, 0).
    pub translation: [f64; 3],
}

/// A grid's transform and background, read from the file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct GridHeader {
    pub transform: Transform,
    pub background: f32,
}

/// Checks the magic number and returns the format version.
pub(super) fn file_version(r: &mut impl Read) -> Result<u32, String> {
    let mut head = [0u8; 12];
    r.read_exact(&mut head)
        .map_err(|_| "shorter than an OpenVDB header (12 bytes)".to_string())?;
    let magic = u64::from_le_bytes(head[0..8].try_into().unwrap_or_default());
    if magic != MAGIC {
        return Err("missing the OpenVDB magic number at the start (not a .vdb file)".into());
    }
    let version = u32::from_le_bytes(head[8..12].try_into().unwrap_or_default());
    if version < MIN_VERSION {
        return Err(format!(
            "file format version {version} is older than OpenVDB 3 ({MIN_VERSION}); \
             re-save the file with a current OpenVDB (Houdini, Blender, vdb_tool)"
        ));
    }
    Ok(version)
}

/// Reads the transform and background of the float grid stored at `grid_pos`.
pub(super) fn grid_header(r: &mut (impl Read + Seek), grid_pos: u64) -> Result<GridHeader, String> {
    let io = |e: std::io::Error| format!("truncated grid header ({e})");
    r.seek(SeekFrom::Start(grid_pos)).map_err(io)?;
    u32_le(r).map_err(io)?; // compression flags
    skip_metadata(r)?;
    let transform = transform(r)?;
    let buffers = u32_le(r).map_err(io)?;
    if buffers != 1 {
        return Err(format!(
            "a tree with {buffers} buffers (miga reads single-buffer trees)"
        ));
    }
    let background = f32::from_bits(u32_le(r).map_err(io)?);
    Ok(GridHeader {
        transform,
        background,
    })
}

/// Reads a map, accepting the axis-aligned ones (a scale, then maybe a translation).
fn transform(r: &mut impl Read) -> Result<Transform, String> {
    let io = |e: std::io::Error| format!("truncated transform ({e})");
    let name = name(r)?;
    let translation = match name.as_str() {
        "UniformScaleMap" => [0.0; 3],
        "UniformScaleTranslateMap" | "ScaleTranslateMap" => dvec3(r).map_err(io)?,
        other => {
            return Err(format!(
                "its transform is a {other}; miga reads axis-aligned grids (UniformScaleMap, \
                 UniformScaleTranslateMap, ScaleTranslateMap): resample the grid to an \
                 axis-aligned transform"
            ))
        }
    };
    let scale = dvec3(r).map_err(io)?;
    // The map's derived vectors follow (voxel size, inverse scale, its square, half inverse).
    for _ in 0..4 {
        dvec3(r).map_err(io)?;
    }
    if !scale.iter().all(|s| s.is_finite() && *s > 0.0)
        || !translation.iter().all(|t| t.is_finite())
    {
        return Err(format!(
            "its transform has voxel size {scale:?} and translation {translation:?}; \
             miga needs positive, finite voxel sizes"
        ));
    }
    Ok(Transform { scale, translation })
}

/// Skips a metadata block: a count, then per entry a name, a type name and sized bytes.
fn skip_metadata(r: &mut (impl Read + Seek)) -> Result<(), String> {
    let io = |e: std::io::Error| format!("truncated grid metadata ({e})");
    let count = u32_le(r).map_err(io)?;
    for _ in 0..count {
        name(r)?;
        name(r)?;
        let len = u32_le(r).map_err(io)?;
        r.seek(SeekFrom::Current(i64::from(len))).map_err(io)?;
    }
    Ok(())
}

/// A length-prefixed string.
fn name(r: &mut impl Read) -> Result<String, String> {
    let io = |e: std::io::Error| format!("truncated name ({e})");
    let len = u32_le(r).map_err(io)?;
    if len > MAX_NAME {
        return Err(format!("a name of {len} bytes (corrupt file?)"));
    }
    let mut bytes = vec![0u8; len as usize];
    r.read_exact(&mut bytes).map_err(io)?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

fn u32_le(r: &mut impl Read) -> std::io::Result<u32> {
    let mut b = [0u8; 4];
    r.read_exact(&mut b)?;
    Ok(u32::from_le_bytes(b))
}

fn dvec3(r: &mut impl Read) -> std::io::Result<[f64; 3]> {
    let mut v = [0f64; 3];
    for x in &mut v {
        let mut b = [0u8; 8];
        r.read_exact(&mut b)?;
        *x = f64::from_le_bytes(b);
    }
    Ok(v)
}
