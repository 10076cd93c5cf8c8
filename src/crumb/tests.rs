//! Generator tests: determinism, separation, and how parameters move the statistics.

use super::*;

#[test]
fn crumb_debug_single() {
    let p = CrumbParams {
        particles: 1,
        randomness: 0.0,
        lifetimes: vec![40],
        lifetime_weights: vec![1.0],
        reference_size: 0,
        ..CrumbParams::default()
    };
    let v = generate(&p, 32, 3, &mut |_| {}).unwrap();
    for z in 0..32 {
        for y in 0..32 {
            for x in 0..32 {
                if v.at(x, y, z) < 0.5 {
                    eprintln!("{x} {y} {z}");
                }
            }
        }
    }
    panic!();
}
