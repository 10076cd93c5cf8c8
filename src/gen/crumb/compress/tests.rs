//! Crust compression: the remap's shape, the identity when off, and what it does to a crumb.

use super::*;
use crate::gen::crumb::generate_against;
use crate::gen::crumb::stats::measure;
use crate::model::crumb::CrumbParams;

fn cylinder() -> Outline {
    Outline::default()
}

#[test]
fn crumb_compress_profile_is_smooth_monotone_and_fits() {
    for (g, b, t) in [
        (2.5, 0.15, 0.05),
        (4.0, 0.5, 0.0),
        (1.5, 0.05, 0.2),
        (3.0, 0.3, 0.1),
    ] {
        let p = Profile { g, b, t };
        let centre = 0.5;
        let t_eff = t.min(0.25);
        assert_eq!(p.at(0.0, centre).0, 0.0);
        assert!((p.at(centre, centre).0 - centre).abs() < 1e-12);
        // Just under the crust layer the slope is g; in the layer and outside it is 1.
        assert!(
            (p.at(t_eff + 1e-9, centre).1 - g).abs() < 1e-6,
            "{g} {b} {t}"
        );
        assert_eq!(p.at(t_eff * 0.5, centre), (t_eff * 0.5, 1.0));
        assert_eq!(p.at(-0.1, centre), (-0.1, 1.0));
        let (mut prev, mut prev_slope) = (p.at(0.0, centre), 1.0);
        for i in 1..5000 {
            let d = centre * f64::from(i) / 5000.0;
            let (s, ds) = p.at(d, centre);
            assert!(s > prev.0 && ds > 0.4, "not increasing at {d}: {s} {ds}");
            // s' is the slope of s, and continuous below the crust layer.
            let h = centre / 5000.0;
            if d > t_eff + h {
                assert!(((s - prev.0) / h - 0.5 * (ds + prev.1)).abs() < 1e-3, "{d}");
                assert!((ds - prev_slope).abs() < 0.01, "s' jumps at {d}");
            }
            prev = (s, ds);
            prev_slope = ds;
        }
        assert!(p.interior_slope(centre) < 1.0 && p.interior_slope(centre) >= 0.5);
    }
}

#[test]
fn crumb_compress_off_is_the_identity() {
    let params = CrumbParams {
        particles: 80,
        lifetimes: vec![400, 100],
        lifetime_weights: vec![0.3, 0.7],
        reference_size: 0,
        crust_compression: 1.0,
        ..CrumbParams::default()
    };
    let grown = |p: &CrumbParams, o: Outline| {
        generate_against(p, o, 40, 3, &mut |_| {})
            .map(|r| r.0)
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let off = grown(&params, cylinder());
    let no_crust = Outline {
        shape: CrustShape::None,
        ..cylinder()
    };
    let pressed_params = CrumbParams {
        crust_compression: 3.0,
        ..params.clone()
    };
    // Factor 1, or no crust to press against: the field as grown, bit for bit.
    assert_eq!(off, grown(&pressed_params, no_crust));
    assert!(off.data.iter().all(|&d| d == 0.0 || d == 1.0));
    assert_eq!(compress(off.clone(), &cylinder(), 1.0, 0.15), off);
    let pressed = grown(&pressed_params, cylinder());
    assert_ne!(pressed, off);
}

/// The default crumb at 80³, pressed against `outline` with factor `g`.
fn crumb_80(g: f64, outline: Outline) -> Volume {
    let p = CrumbParams {
        crust_compression: g,
        ..CrumbParams::default()
    };
    generate_against(&p, outline, 80, 2, &mut |_| {})
        .map(|r| r.0)
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn crumb_compress_flattens_cells_along_the_crust_and_spares_the_interior() {
    let off = measure(&crumb_80(1.0, cylinder()));
    let pressed_volume = crumb_80(2.5, cylinder());
    assert!(pressed_volume
        .data
        .iter()
        .all(|d| d.is_finite() && (0.0..=1.0).contains(d)));
    let on = measure(&pressed_volume);
    assert!(
        on.crust_flattening > off.crust_flattening + 0.1,
        "off {} on {}",
        off.crust_flattening,
        on.crust_flattening
    );
    // The interior is only expanded, so its void fraction stays roughly (at 80³ the cells
    // are a few voxels across and resampling closes the thinnest voids); the band loses
    // air, not dough.
    assert!(
        (on.porosity_interior - off.porosity_interior).abs() < 0.06,
        "off {} on {}",
        off.porosity_interior,
        on.porosity_interior
    );
    assert!(
        on.porosity < off.porosity && on.porosity > off.porosity - 0.08,
        "{on:?} {off:?}"
    );
}

#[test]
fn crumb_compress_presses_box_and_loaf_along_their_faces() {
    // A void slab parallel to a face, two voxels from the crust's inner face, comes out
    // thinner along the face's normal and as long along it.
    for outline in [
        Outline {
            shape: CrustShape::Box,
            dome: 0.4,
            thickness: 0.05,
        },
        Outline {
            shape: CrustShape::Loaf,
            dome: 0.4,
            thickness: 0.05,
        },
    ] {
        let n = 64;
        let mut v = Volume::filled([n; 3], 1.0);
        // Voids x in [5, 11) (just under the crust at x = 0), y, z in [24, 40).
        for z in 24..40 {
            for y in 24..40 {
                for x in 5..11 {
                    let i = v.index(x, y, z);
                    v.data[i] = 0.0;
                }
            }
        }
        let out = compress(v, &outline, 2.5, 0.15);
        let void = |x: usize, y: usize, z: usize| out.at(x, y, z) < 0.5;
        let xs: Vec<usize> = (0..n).filter(|&x| void(x, 32, 32)).collect();
        let along_x = xs.len();
        let mid = xs.get(along_x / 2).copied().unwrap_or(0);
        let along_y = (0..n).filter(|&y| void(mid, y, 32)).count();
        assert!(
            along_x <= 4,
            "{}: {along_x} voxels along x",
            outline.shape.name()
        );
        assert!(
            along_y >= 14,
            "{}: {along_y} voxels along y",
            outline.shape.name()
        );
        assert!(out.data.iter().all(|d| (0.0..=1.0).contains(d)));
    }
}

#[test]
fn crumb_compress_press_is_the_per_voxel_definition_bit_for_bit() {
    // `press` reuses each column's x and y samples down the column and each layer's z
    // samples across it; every voxel must still be exactly `density` of its own footprint,
    // for every shape, on a grown mask and on a float field with values between 0 and 1.
    let n = 48;
    let p = CrumbParams {
        crust_compression: 1.0,
        ..CrumbParams::default()
    };
    let grown = generate_against(&p, Outline::default(), n, 5, &mut |_| {})
        .map(|r| r.0)
        .unwrap_or_else(|e| panic!("{e}"));
    let dough = Dough {
        n,
        cells: grown.data.iter().map(|&d| u8::from(d > 0.5)).collect(),
    };
    let mut soft = grown.clone();
    for (i, d) in soft.data.iter_mut().enumerate() {
        *d = (*d * 0.8 + (i % 7) as f32 * 0.03).min(1.0);
    }
    let at = |c: usize| (c as f64 + 0.5) / n as f64;
    let mut pressed_voxels = 0;
    for shape in [CrustShape::Cylinder, CrustShape::Box, CrustShape::Loaf] {
        let outline = Outline {
            shape,
            dome: 0.4,
            thickness: 0.05,
        };
        for (g, b) in [(2.5, 0.15), (4.0, 0.3)] {
            let prof = Profile {
                g,
                b,
                t: outline.thickness,
            };
            let check = |out: &[f32], want: &dyn Fn(&Footprint) -> f32| {
                let mut pressed = 0;
                for z in 0..n {
                    for y in 0..n {
                        for x in 0..n {
                            let f = footprint(&outline, &prof, [at(x), at(y), at(z)], true);
                            pressed += usize::from(f.count > 0);
                            let o = out[x + n * (y + n * z)];
                            let w = want(&f);
                            assert!(
                                o.to_bits() == w.to_bits(),
                                "{} g {g}: ({x}, {y}, {z}) {o} != {w}",
                                shape.name()
                            );
                        }
                    }
                }
                pressed
            };
            pressed_voxels += check(&press(&dough, &outline, g, b), &|f| density(&dough, f));
            check(&press(&soft, &outline, g, b), &|f| density(&soft, f));
        }
    }
    // The footprints did press (the comparison covered more than the identity).
    assert!(pressed_voxels > n * n * n, "{pressed_voxels}");
}
