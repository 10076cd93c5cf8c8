use super::*;

/// A bright field with dark discs at `(cx, cy, r)`; returns the image and each disc's pixel
/// area as drawn (the independent expectation the components are checked against).
fn discs(w: usize, h: usize, discs: &[(f64, f64, f64)]) -> (FaceImage, Vec<usize>) {
    let mut values = vec![1.0f32; w * h];
    let mut areas = vec![0; discs.len()];
    for y in 0..h {
        for x in 0..w {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            for (k, &(cx, cy, r)) in discs.iter().enumerate() {
                if (px - cx).powi(2) + (py - cy).powi(2) <= r * r {
                    values[x + w * y] = 0.1;
                    areas[k] += 1;
                }
            }
        }
    }
    (FaceImage::from_luma(w, h, values), areas)
}

fn diameter(area: usize) -> f64 {
    (4.0 * area as f64 / std::f64::consts::PI).sqrt()
}

#[test]
fn a_grid_of_equal_discs_counts_each_disc_at_its_size() {
    let k = 8;
    let cells: Vec<_> = (0..k * k)
        .map(|i| {
            (
                20.0 + 30.0 * (i % k) as f64,
                20.0 + 30.0 * (i / k) as f64,
                6.0,
            )
        })
        .collect();
    let (face, areas) = discs(250, 250, &cells);
    let s = face.measure();
    assert_eq!(s.cells, k * k);
    assert_eq!(s.cells_across, k as f64);
    let expected = diameter(areas[0]);
    assert!((s.cell_diameters.mean - expected).abs() < 1e-9, "{s:?}");
    assert!(
        s.cell_diameters.skewness.abs() < 1e-9,
        "equal cells: no skew"
    );
    assert_eq!(s.face_pixels, 250 * 250);
    let void: usize = areas.iter().sum();
    assert!((s.void_fraction - void as f64 / (250.0 * 250.0)).abs() < 1e-12);
    assert!((s.mean_cell_diameter_rel - expected / s.face_diameter).abs() < 1e-12);
}

/// Many small cells and a few large ones: the measured diameters are the drawn ones, so the
/// skew is the drawn set's, and positive.
#[test]
fn right_skewed_sizes_give_the_drawn_skew() {
    let mut cells = Vec::new();
    for i in 0..40 {
        cells.push((
            15.0 + 25.0 * (i % 10) as f64,
            15.0 + 25.0 * (i / 10) as f64,
            4.0,
        ));
    }
    for i in 0..4 {
        cells.push((30.0 + 60.0 * i as f64, 150.0, 20.0));
    }
    let (face, areas) = discs(260, 200, &cells);
    let s = face.measure();
    let drawn = SizeDist::from_diameters(areas.iter().map(|&a| diameter(a)).collect());
    assert_eq!(s.cells, 44);
    assert!(
        (s.cell_diameters.skewness - drawn.skewness).abs() < 1e-9,
        "{s:?}"
    );
    assert!(
        s.cell_diameters.skewness > 1.5,
        "{}",
        s.cell_diameters.skewness
    );
    assert!((s.cell_diameters.max - diameter(areas[40])).abs() < 1e-9);
}

/// Dark surroundings (the background of a render) and cells cut by the image's edge are not
/// the face: they are left out of its area and of the count.
#[test]
fn background_and_cells_on_the_border_are_not_counted() {
    let (w, h) = (200, 160);
    let (mut face, areas) = discs(w, h, &[(100.0, 80.0, 8.0), (60.0, 60.0, 5.0)]);
    // A dark frame 20 pixels wide around the slice, and a cell cut by the slice's edge.
    for y in 0..h {
        for x in 0..w {
            let frame = x < 20 || y < 20 || x >= w - 20 || y >= h - 20;
            let cut_cell = (x as f64 - 150.0).powi(2) + (y as f64 - 20.0).powi(2) < 64.0;
            if frame || cut_cell {
                face.values[x + w * y] = 0.0;
            }
        }
    }
    let s = face.measure();
    assert_eq!(s.cells, 2, "{s:?}");
    let slice_area = (w - 40) * (h - 40);
    assert!(
        s.face_pixels < slice_area && s.face_pixels > slice_area - 200,
        "{s:?}"
    );
    let void = (areas[0] + areas[1]) as f64;
    assert!((s.void_fraction - void / s.face_pixels as f64).abs() < 1e-12);
}

/// On a face of 90,000 pixels the smallest counted cell is 90,000 / 65,000 = 1.4 pixels:
/// single-pixel holes are not cells, two-pixel ones are.
#[test]
fn cells_below_the_minimum_area_are_void_but_not_counted() {
    let (w, h) = (300, 300);
    let mut values = vec![1.0f32; w * h];
    for k in 0..10 {
        values[30 + 25 * k + w * 100] = 0.0;
        values[30 + 25 * k + w * 200] = 0.0;
        values[31 + 25 * k + w * 200] = 0.0;
    }
    let s = FaceImage::from_luma(w, h, values).measure();
    assert_eq!(s.cells, 10, "{s:?}");
    assert!((s.void_fraction - 30.0 / 90_000.0).abs() < 1e-12);
}

/// Spheres of radius R centred on a plane cut it in discs of radius R, at the volume's
/// resolution: an oblique plane through the centre (x = y) and an axis plane both find them.
#[test]
fn a_plane_through_spherical_cells_finds_discs_of_their_radius() {
    let n = 96;
    let r = 0.06;
    let centres: Vec<[f64; 3]> = [0.25, 0.5, 0.75]
        .iter()
        .flat_map(|&t| [0.3, 0.5, 0.7].map(|z| [t, t, z]))
        .collect();
    let mut v = Volume::filled([n; 3], 1.0);
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                let p = [x, y, z].map(|i| (i as f64 + 0.5) / n as f64);
                if centres
                    .iter()
                    .any(|c| (0..3).map(|k| (p[k] - c[k]).powi(2)).sum::<f64>() < r * r)
                {
                    v.data[x + n * (y + n * z)] = 0.0;
                }
            }
        }
    }
    let oblique = FaceImage::from_plane(&v, [0.5; 3], [1.0, -1.0, 0.0]).measure();
    assert_eq!(oblique.cells, 9, "{oblique:?}");
    let d = 2.0 * r * n as f64;
    let mean = oblique.cell_diameters.mean;
    assert!(
        (mean - d).abs() < 0.12 * d,
        "mean diameter {mean}, expected {d}"
    );
    // The plane z = 0.5 cuts the three spheres at z = 0.5 through their centres.
    let axis = FaceImage::from_plane(&v, [0.5; 3], [0.0, 0.0, 1.0]).measure();
    assert_eq!(axis.cells, 3, "{axis:?}");
    assert!((axis.cell_diameters.mean - d).abs() < 0.12 * d);
    // The face is the box's section: n × n samples on z = 0.5, n × √2 n on x = y.
    let area = axis.face_pixels as f64;
    assert!((area - (n * n) as f64).abs() < 0.02 * area, "{area}");
    let area = oblique.face_pixels as f64;
    assert!(
        (area - 2f64.sqrt() * (n * n) as f64).abs() < 0.03 * area,
        "{area}"
    );
}
