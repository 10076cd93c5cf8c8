//! Statistics of hand-built volumes with known answers.

use super::*;

/// A dough volume with void ellipsoids of semi-axes `r` at `centres`.
fn carve(n: usize, centres: &[[f64; 3]], r: [f64; 3]) -> Volume {
    let mut v = Volume::filled([n; 3], 1.0);
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                let p = [x as f64 + 0.5, y as f64 + 0.5, z as f64 + 0.5];
                let inside = centres
                    .iter()
                    .any(|c| (0..3).map(|k| ((p[k] - c[k]) / r[k]).powi(2)).sum::<f64>() <= 1.0);
                if inside {
                    let i = v.index(x, y, z);
                    v.data[i] = 0.0;
                }
            }
        }
    }
    v
}

fn eight_centres() -> Vec<[f64; 3]> {
    let mut c = Vec::new();
    for z in [16.0, 48.0] {
        for y in [16.0, 48.0] {
            for x in [16.0, 48.0] {
                c.push([x, y, z]);
            }
        }
    }
    c
}

#[test]
fn crumb_stats_of_known_spheres() {
    let r = 6.0;
    let s = measure(&carve(64, &eight_centres(), [r; 3]));
    let expected_porosity = 8.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r / 64f64.powi(3);
    assert!((s.porosity / expected_porosity - 1.0).abs() < 0.05, "{s:?}");
    assert_eq!(s.cells_3d.count, 8);
    assert!((s.cells_3d.mean - 2.0 * r).abs() < 0.3, "{s:?}");
    // Slices z = 16 and 48 cut four discs of radius 6 each; z = 32 misses every sphere.
    assert_eq!(s.cells_2d.count, 8);
    assert!((s.cells_2d.mean - 2.0 * r).abs() < 0.5, "{s:?}");
    assert!((s.anisotropy - 1.0).abs() < 0.05, "{s:?}");
    // Along a line through two spheres the wall between them is 32 − 2·(half chord) long,
    // between 20 (through the centres) and 32.
    assert!(s.wall_thickness > 20.0 && s.wall_thickness < 32.0, "{s:?}");
    // The interior box [16, 48)³ holds one octant of each sphere: one sphere in an eighth
    // of the volume, the same fraction as the whole grid.
    let interior = expected_porosity;
    assert!((s.porosity_interior / interior - 1.0).abs() < 0.1, "{s:?}");
}

#[test]
fn crumb_stats_anisotropy_finds_the_long_axis() {
    let s = measure(&carve(64, &eight_centres(), [4.0, 9.0, 4.0]));
    assert_eq!(s.elongated_axis, "y");
    assert!(s.anisotropy > 1.8 && s.anisotropy < 2.6, "{s:?}");
    assert_eq!(s.cells_3d.count, 8);
}

#[test]
fn crumb_stats_box_dimension_of_a_line_is_one() {
    // Void below the plane y = 20: the boundary on every slice is a straight line.
    let mut v = Volume::filled([64; 3], 1.0);
    for z in 0..64 {
        for y in 0..20 {
            for x in 0..64 {
                let i = v.index(x, y, z);
                v.data[i] = 0.0;
            }
        }
    }
    let s = measure(&v);
    assert!((s.box_dimension - 1.0).abs() < 0.05, "{s:?}");
    assert_eq!(s.cells_3d.count, 1);
}

#[test]
fn crumb_stats_right_skew_of_sizes() {
    let d = SizeDist::from_diameters(vec![1.0, 1.0, 1.0, 2.0, 2.0, 3.0, 10.0]);
    assert!(
        d.skewness > 1.0 && d.median == 2.0 && d.max == 10.0,
        "{d:?}"
    );
    let sym = SizeDist::from_diameters(vec![1.0, 2.0, 3.0]);
    assert!(sym.skewness.abs() < 1e-12);
}

/// Voids centred on the ring r = 0.39 around the z axis (128³), with semi-axes `radial`
/// along the radius and `along` along the tangent and z.
fn ring_of_voids(radial: f64, along: f64) -> Volume {
    let n = 128usize;
    let mut centres = Vec::new();
    for z in [20.0, 64.0, 108.0] {
        for k in 0..24 {
            let th = f64::from(k) * std::f64::consts::TAU / 24.0 + 0.1;
            let r = 0.39 * n as f64;
            centres.push([64.0 + r * th.cos(), 64.0 + r * th.sin(), z, th]);
        }
    }
    voids_at([n; 3], &centres, [radial, along, along])
}

/// Dough of `dims` with an ellipsoidal void around each centre [x, y, z, θ]: semi-axes
/// `axes` = [along the radius at angle θ, along the tangent, along z].
fn voids_at(dims: [usize; 3], centres: &[[f64; 4]], axes: [f64; 3]) -> Volume {
    let mut v = Volume::filled(dims, 1.0);
    for z in 0..dims[2] {
        for y in 0..dims[1] {
            for x in 0..dims[0] {
                let p = [x as f64 + 0.5, y as f64 + 0.5, z as f64 + 0.5];
                let inside = centres.iter().any(|c| {
                    let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
                    let (cs, sn) = (c[3].cos(), c[3].sin());
                    let (rad, tan) = (d[0] * cs + d[1] * sn, -d[0] * sn + d[1] * cs);
                    (rad / axes[0]).powi(2) + (tan / axes[1]).powi(2) + (d[2] / axes[2]).powi(2)
                        <= 1.0
                });
                if inside {
                    let i = v.index(x, y, z);
                    v.data[i] = 0.0;
                }
            }
        }
    }
    v
}

#[test]
fn crumb_stats_crust_flattening_sees_flat_cells_and_not_round_ones() {
    let round = measure(&ring_of_voids(5.0, 5.0)).crust_flattening;
    let flat = measure(&ring_of_voids(3.0, 7.0)).crust_flattening;
    let tall = measure(&ring_of_voids(7.0, 3.0)).crust_flattening;
    assert!((round - 1.0).abs() < 0.05, "round voids: {round}");
    assert!(flat > 1.3, "voids flattened along the crust: {flat}");
    assert!(tall < 0.8, "voids stretched along the radius: {tall}");
}

/// Voids of semi-axes `radial` along the radius and `along` along the tangent (3 along z)
/// every 10 voxels on the ring r = 100 of a 256 × 256 × 8 slab: cells of a few voxels in a
/// large grid, as in a thin-walled crumb at 512³.
fn ring_of_small_voids(radial: f64, along: f64) -> Volume {
    let r = 100.0;
    let count = (std::f64::consts::TAU * r / 10.0) as usize;
    let centres: Vec<[f64; 4]> = (0..count)
        .map(|k| {
            let th = k as f64 * std::f64::consts::TAU / count as f64 + 0.05;
            [128.0 + r * th.cos(), 128.0 + r * th.sin(), 4.0, th]
        })
        .collect();
    voids_at([256, 256, 8], &centres, [radial, along, 3.0])
}

#[test]
fn crumb_stats_crust_flattening_sees_cells_of_a_few_voxels_in_a_large_grid() {
    // A step of N/64 (4 voxels here) would leave these cells both ways and read about 1 or
    // nothing; half a mean void chord stays inside along the crust and leaves along the radius.
    let flat = measure(&ring_of_small_voids(1.5, 3.5)).crust_flattening;
    let round = measure(&ring_of_small_voids(2.5, 2.5)).crust_flattening;
    assert!(flat > 1.5, "small voids flattened along the crust: {flat}");
    assert!((round - 1.0).abs() < 0.1, "small round voids: {round}");
}
