//! Round growth: separation, determinism across thread counts.

use super::*;

fn pool(threads: usize) -> ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

fn cfg(separation: u32) -> GrowConfig {
    GrowConfig {
        n: 40,
        particles: 150,
        separation,
        randomness: 0.5,
        lifetimes: vec![(400, 0.3), (80, 0.7)],
        max_iterations: 100_000,
        seed: 9,
        all_neighbours: false,
        neighbours: 6,
    }
}

fn swirl(v: [usize; 3]) -> Result<Option<[f64; 3]>> {
    Ok(Some([v[1] as f64 - 20.0, 20.0 - v[0] as f64, 0.4]))
}

#[test]
fn rounds_give_the_same_zone_for_every_thread_count() {
    for s in [0, 1, 2] {
        let c = cfg(s);
        let one = grow_rounds(&c, &swirl, None, &mut |_| {}).unwrap();
        for t in [2, 3] {
            let p = pool(t);
            let many = grow_rounds(&c, &swirl, Some(&p), &mut |_| {}).unwrap();
            assert!(one.zone == many.zone, "separation {s}, {t} threads");
        }
        assert!(one.report.cells_occupied > 5000, "{:?}", one.report);
    }
}
