use super::*;

fn no_crust() -> Crust {
    Crust {
        shape: CrustShape::None,
        thickness: 0.0,
        density: 1.0,
        ..Crust::default()
    }
}

#[test]
fn a_single_voxel_marks_its_brick_and_the_neighbours_its_apron_reaches() {
    let mut v = Volume::filled([32, 32, 32], 0.0);
    let i = v.index(8, 20, 31);
    v.data[i] = 0.5;
    let o = build(&v, &no_crust());
    assert_eq!(o.bricks, [4, 4, 4]);
    let occupied: Vec<[usize; 3]> = (0..64)
        .filter(|&k| o.flags[k] == 1)
        .map(|k| [k % 4, (k / 4) % 4, k / 16])
        .collect();
    // Voxel 8 is the first of brick 1 and the apron of brick 0 in x; 20 sits inside brick 2 in y.
    assert_eq!(occupied, vec![[0, 2, 3], [1, 2, 3]]);
}

#[test]
fn empty_bricks_really_are_empty_under_trilinear_sampling() {
    // Brute force: sample densely and check no non-zero sample lands in an empty brick.
    let mut v = Volume::filled([16, 16, 16], 0.0);
    for (x, y, z) in [(3, 3, 3), (7, 12, 0), (15, 15, 15)] {
        let i = v.index(x, y, z);
        v.data[i] = 1.0;
    }
    let o = build(&v, &no_crust());
    let trilinear = |p: [f64; 3]| {
        let u = p.map(|c| c * 16.0 - 0.5);
        let mut s = 0.0;
        for corner in 0..8 {
            let mut w = 1.0;
            let mut idx = [0usize; 3];
            for a in 0..3 {
                let f = u[a].floor();
                let bit = (corner >> a) & 1;
                let frac = u[a] - f;
                w *= if bit == 1 { frac } else { 1.0 - frac };
                idx[a] = ((f as i64 + bit as i64).clamp(0, 15)) as usize;
            }
            s += w * f64::from(v.at(idx[0], idx[1], idx[2]));
        }
        s
    };
    let steps = 97;
    for k in 0..steps * steps * steps {
        let p = [k % steps, (k / steps) % steps, k / (steps * steps)]
            .map(|c| (c as f64 + 0.5) / steps as f64);
        let b = p.map(|c| ((c * 16.0) as usize / BRICK).min(1));
        if o.flags[b[0] + 2 * (b[1] + 2 * b[2])] == 0 {
            assert_eq!(
                trilinear(p),
                0.0,
                "non-zero density at {p:?} in an empty brick"
            );
        }
    }
    assert!(o.empty_fraction() > 0.0);
}

#[test]
fn crust_regions_are_occupied_even_where_density_is_zero() {
    let v = Volume::filled([64, 64, 64], 0.0);
    let cyl = Crust {
        shape: CrustShape::Cylinder,
        thickness: 0.05,
        density: 1.0,
        ..Crust::default()
    };
    let o = build(&v, &cyl);
    // Brick (0, 3, z) reaches x = 0, y in [0.375, 0.5]: inside the crust shell. The centre brick does not.
    assert_eq!(o.flags[3 * 8], 1);
    assert_eq!(o.flags[3 + 8 * 3], 0);
    let boxed = build(
        &v,
        &Crust {
            shape: CrustShape::Box,
            thickness: 0.01,
            density: 1.0,
            ..Crust::default()
        },
    );
    assert_eq!(boxed.flags[0], 1);
    assert_eq!(boxed.flags[3 + 8 * (3 + 8 * 3)], 0);
    assert_eq!(build(&v, &no_crust()).empty_fraction(), 1.0);
}

#[test]
fn loaf_bricks_are_occupied_wherever_the_crust_reaches() {
    // Brute force against the depth function: every sample in the crust shell of the
    // loaf must lie in an occupied brick.
    let v = Volume::filled([32, 32, 32], 0.0);
    let loaf = Crust {
        shape: CrustShape::Loaf,
        thickness: 0.04,
        density: 1.0,
        browning: 0.0,
        dome: 0.35,
    };
    let o = build(&v, &loaf);
    let steps = 61;
    let mut shell = 0;
    for k in 0..steps * steps * steps {
        let p = [k % steps, (k / steps) % steps, k / (steps * steps)]
            .map(|c| (c as f64 + 0.5) / steps as f64);
        let d = crate::model::shape::crust_depth(CrustShape::Loaf, 0.35, p);
        if (0.0..0.04).contains(&d) {
            shell += 1;
            let b = p.map(|c| ((c * 32.0) as usize / BRICK).min(3));
            assert_eq!(o.flags[b[0] + 4 * (b[1] + 4 * b[2])], 1, "{p:?}");
        }
    }
    assert!(shell > 1000);
    // The loaf's core is skipped.
    assert_eq!(o.flags[1 + 4 + 16], 0, "brick (1, 1, 1)");
}

#[test]
fn the_density_bricks_and_a_crust_rebuild_the_occupancy_for_any_crust() {
    // What the renderer keeps instead of the volume must rebuild `build` exactly.
    let mut v = Volume::filled([40, 24, 17], 0.0);
    for i in (0..v.data.len()).step_by(977) {
        v.data[i] = 0.5;
    }
    let density = density_bricks(&v);
    let none = Crust {
        shape: CrustShape::None,
        ..Crust::default()
    };
    assert_eq!(density, build(&v, &none));
    for shape in [CrustShape::Cylinder, CrustShape::Box, CrustShape::Loaf] {
        let crust = Crust {
            shape,
            ..Crust::default()
        };
        let rebuilt = with_crust(&density, v.dims, &crust);
        assert_eq!(rebuilt, build(&v, &crust), "{shape:?}");
        assert!(
            rebuilt.empty_fraction() < density.empty_fraction(),
            "{shape:?}"
        );
    }
}
