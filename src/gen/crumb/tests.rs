//! Generator tests: determinism, separation, and how parameters move the statistics.

use super::grow::{grow, GrowConfig, OCCUPIED};
use super::stats::measure;
use super::*;

/// Small, fast parameters on a 32³ grid without size scaling.
fn small() -> CrumbParams {
    CrumbParams {
        particles: 60,
        lifetimes: vec![300, 80],
        lifetime_weights: vec![0.3, 0.7],
        reference_size: 0,
        ..CrumbParams::default()
    }
}

fn gen(p: &CrumbParams, n: usize, seed: u64) -> Volume {
    generate(p, n, seed, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn crumb_generate_is_deterministic_and_binary_as_grown() {
    let p = small();
    let (a, b, c) = (gen(&p, 32, 7), gen(&p, 32, 7), gen(&p, 32, 8));
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert!(a.data.iter().all(|&d| (0.0..=1.0).contains(&d)));
    assert_eq!(a.dims, [32; 3]);
    let off = CrumbParams {
        crust_compression: 1.0,
        ..p
    };
    assert!(gen(&off, 32, 7).data.iter().all(|&d| d == 0.0 || d == 1.0));
}

#[test]
fn crumb_separation_is_honoured_by_every_pair_of_particles() {
    for (sep, flow, neighbours) in [
        (0, "none", 26),
        (1, "paper", 6),
        (2, "lorenz", 26),
        (3, "cycles", 6),
    ] {
        let cfg = GrowConfig {
            n: 32,
            particles: 80,
            separation: sep,
            randomness: 0.5,
            lifetimes: vec![(200, 1.0)],
            max_iterations: 10_000,
            seed: 3,
            all_neighbours: flow == "none",
            neighbours,
        };
        let mut dir = |v: [usize; 3]| {
            let d = [v[1] as f64 - 16.0, 16.0 - v[0] as f64, 0.3];
            Ok(super::grow::toward(&d, neighbours))
        };
        let g = grow(&cfg, &mut dir, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
        let n = 32i64;
        let owner = |x: i64, y: i64, z: i64| {
            let v = g.zone[(x + n * (y + n * z)) as usize];
            (v & OCCUPIED != 0).then_some(v & !OCCUPIED)
        };
        let s = i64::from(sep);
        let mut checked = 0;
        for z in 0..n {
            for y in 0..n {
                for x in 0..n {
                    let Some(me) = owner(x, y, z) else { continue };
                    checked += 1;
                    for dz in -s..=s {
                        for dy in -s..=s {
                            for dx in -s..=s {
                                let (a, b, c) = (x + dx, y + dy, z + dz);
                                if a < 0 || b < 0 || c < 0 || a >= n || b >= n || c >= n {
                                    continue;
                                }
                                let o = owner(a, b, c);
                                assert!(
                                    o.is_none() || o == Some(me),
                                    "sep {sep}: {me} meets {o:?}"
                                );
                            }
                        }
                    }
                }
            }
        }
        assert!(checked > 1000, "sep {sep}: only {checked} cells grew");
    }
}

#[test]
fn crumb_porosity_grows_with_particles_and_lifetime() {
    let base = small();
    let por = |p: &CrumbParams| measure(&gen(p, 32, 5)).porosity;
    let few = por(&CrumbParams {
        particles: 20,
        ..base.clone()
    });
    let many = por(&CrumbParams {
        particles: 80,
        ..base.clone()
    });
    let short = por(&CrumbParams {
        lifetimes: vec![60, 20],
        ..base.clone()
    });
    let long = por(&CrumbParams {
        lifetimes: vec![600, 160],
        ..base.clone()
    });
    assert!(many > few * 2.0, "{few} {many}");
    assert!(long > short * 2.0, "{short} {long}");
}

#[test]
fn crumb_randomness_zero_follows_a_planar_flow() {
    // "paper" has z' = 0: with randomness 0 bubbles only grow in x–y planes, so void chords
    // along z are much shorter than along x and y; randomness 1 makes them round again.
    let p = |r: f64| CrumbParams {
        randomness: r,
        flow: "paper".into(),
        particles: 40,
        ..small()
    };
    let s0 = measure(&gen(&p(0.0), 32, 2));
    let s1 = measure(&gen(&p(1.0), 32, 2));
    assert_eq!(s0.flattened_axis, "z", "{s0:?}");
    assert!(
        s0.anisotropy > 1.5 && s0.anisotropy > s1.anisotropy + 0.5,
        "{s0:?} {s1:?}"
    );
    assert!(s1.anisotropy < 1.3, "{s1:?}");
}

#[test]
fn crumb_larger_separation_thickens_walls() {
    let w = |sep: i64| {
        measure(&gen(
            &CrumbParams {
                separation: sep,
                particles: 80,
                ..small()
            },
            32,
            4,
        ))
        .wall_thickness
    };
    let (w1, w3) = (w(1), w(3));
    assert!(w3 > w1 + 1.0, "{w1} {w3}");
}

#[test]
fn crumb_default_is_white_bread() {
    // At 64³ (a quarter of the default's cells, scaled) the crumb is mostly dough with
    // right-skewed cell sizes.
    let s = measure(&gen(&CrumbParams::default(), 64, 1));
    assert!(
        (0.25..0.5).contains(&s.porosity) && s.slice_porosity < 0.5,
        "{s:?}"
    );
    assert!(s.cells_3d.skewness > 0.3 && s.cells_3d.count > 500, "{s:?}");
}

#[test]
fn crumb_stiff_flow_with_rk4_is_an_error_naming_flow_solver_and_step() {
    let p = CrumbParams {
        flow: "lorenz".into(),
        solver: "rk4".into(),
        dt: 0.5,
        ..small()
    };
    let err = generate(&p, 16, 1, &mut |_| {})
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    for word in ["lorenz", "rk4", "0.5", "implicit"] {
        assert!(err.contains(word), "{err}");
    }
    let auto = CrumbParams {
        solver: "auto".into(),
        ..p
    };
    let (v, report) =
        generate_with_report(&auto, 16, 1, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.solver, "implicit");
    assert!(v.data.iter().all(|d| d.is_finite()));
}

#[test]
fn crumb_every_solver_and_flow_generates() {
    for flow in flows::FLOW_NAMES {
        for solver in ["rk4", "adaptive", "implicit"] {
            let p = CrumbParams {
                flow: flow.into(),
                solver: solver.into(),
                dt: 0.02,
                ..small()
            };
            let v = gen(&p, 16, 9);
            let void = v.data.iter().filter(|&&d| d == 0.0).count();
            assert!(void > 100, "{flow}/{solver}: {void}");
        }
    }
}

#[test]
fn crumb_bad_parameters_name_key_and_range() {
    let cases: Vec<(CrumbParams, &str, &str)> = vec![
        (
            CrumbParams {
                randomness: 1.5,
                ..small()
            },
            "crumb.randomness",
            "[0, 1]",
        ),
        (
            CrumbParams {
                flow: "spiral".into(),
                ..small()
            },
            "crumb.flow",
            "\"cycles\"",
        ),
        (
            CrumbParams {
                solver: "euler".into(),
                ..small()
            },
            "crumb.solver",
            "\"implicit\"",
        ),
        (CrumbParams { dt: 0.0, ..small() }, "crumb.dt", "(0, 1000]"),
        (
            CrumbParams {
                rtol: -1.0,
                ..small()
            },
            "crumb.rtol",
            "(0, 1]",
        ),
        (
            CrumbParams {
                atol: 0.0,
                ..small()
            },
            "crumb.atol",
            "(0, 1000]",
        ),
        (
            CrumbParams {
                particles: 0,
                ..small()
            },
            "crumb.particles",
            "[1,",
        ),
        (
            CrumbParams {
                separation: 99,
                ..small()
            },
            "crumb.separation",
            "[0, 16]",
        ),
        (
            CrumbParams {
                lifetime_weights: vec![1.0],
                ..small()
            },
            "crumb.lifetime_weights",
            "one weight",
        ),
        (
            CrumbParams {
                crust_compression: 0.9,
                ..small()
            },
            "crumb.crust_compression",
            "[1, 4]",
        ),
        (
            CrumbParams {
                crust_compression: f64::NAN,
                ..small()
            },
            "crumb.crust_compression",
            "[1, 4]",
        ),
        (
            CrumbParams {
                crust_band: 0.0,
                ..small()
            },
            "crumb.crust_band",
            "(0, 0.5]",
        ),
        (
            CrumbParams {
                crust_band: 0.7,
                ..small()
            },
            "crumb.crust_band",
            "(0, 0.5]",
        ),
        (
            CrumbParams {
                flow_scale: Some([1.0, 0.0, 1.0]),
                ..small()
            },
            "crumb.flow_scale[1]",
            "non-zero",
        ),
    ];
    for (p, key, allowed) in cases {
        let e = p
            .validate()
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains(key) && e.contains(allowed), "{key}: {e}");
    }
    let e = generate(&small(), 0, 1, &mut |_| {})
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(e.contains("volume.size") && e.contains("[1, 1024]"), "{e}");
}

#[test]
fn crumb_scaling_keeps_particles_above_the_cell_floor_and_cell_sizes_below_it() {
    let p = CrumbParams {
        particles: 40_000,
        separation: 1,
        lifetimes: vec![8000, 160],
        lifetime_weights: vec![0.5, 0.5],
        reference_size: 512,
        cell_floor_size: 256,
        ..CrumbParams::default()
    };
    let at = |n: usize| scaled_config(&p, n, 1, Flow::Cycles);
    // At and above the floor: a physical bread, cells scale with the grid.
    for (n, life, sep) in [
        (512, [8000, 160], 1),
        (1024, [64_000, 1280], 2),
        (256, [1000, 20], 1),
    ] {
        let c = at(n);
        assert_eq!(c.particles, 40_000, "{n}");
        assert_eq!(
            c.lifetimes.iter().map(|l| l.0).collect::<Vec<_>>(),
            life,
            "{n}"
        );
        assert_eq!(c.separation, sep, "{n}");
    }
    // Below it: the floor's cells in voxels, particles by the volume ratio.
    for (n, particles) in [(128, 5000), (64, 625)] {
        let c = at(n);
        assert_eq!(c.particles, particles, "{n}");
        assert_eq!(c.lifetimes, at(256).lifetimes, "{n}");
        assert_eq!(c.separation, 1, "{n}");
    }
    // No floor: particles stay at every size, as before.
    let free = CrumbParams {
        cell_floor_size: 0,
        ..p
    };
    assert_eq!(scaled_config(&free, 64, 1, Flow::Cycles).particles, 40_000);
    assert_eq!(scaled_config(&free, 64, 1, Flow::Cycles).lifetimes[1].0, 1);
}
