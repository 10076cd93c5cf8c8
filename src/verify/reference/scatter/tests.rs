use super::*;
use std::f64::consts::PI;

/// 2π ∫ f(μ) dμ over [−1, 1] by the midpoint rule in the variable u = ln(1 + g² − 2gμ)
/// spacing would be kinder to strong peaks; a fine uniform grid suffices for |g| ≤ 0.95.
fn sphere_integral(f: impl Fn(f64) -> f64) -> f64 {
    let n = 400_000;
    let h = 2.0 / n as f64;
    (0..n)
        .map(|i| 2.0 * PI * f(-1.0 + (i as f64 + 0.5) * h) * h)
        .sum()
}

#[test]
fn hg_integrates_to_one_and_its_mean_cosine_is_g() {
    for g in [-0.95, -0.3, 0.0, 0.5, 0.8, 0.95] {
        let total = sphere_integral(|mu| phase_hg(mu, g));
        assert!((total - 1.0).abs() < 1e-6, "g = {g}: ∫ p dω = {total}");
        // The first moment of Henyey–Greenstein is g itself (its defining property).
        let mean = sphere_integral(|mu| mu * phase_hg(mu, g));
        assert!((mean - g).abs() < 1e-6, "g = {g}: ∫ μ p dω = {mean}");
    }
}

#[test]
fn hg_matches_its_closed_form_at_the_poles_and_is_isotropic_at_zero() {
    for g in [-0.7, 0.25, 0.9] {
        let forward = (1.0 + g) / (4.0 * PI * (1.0 - g) * (1.0 - g));
        let backward = (1.0 - g) / (4.0 * PI * (1.0 + g) * (1.0 + g));
        assert!((phase_hg(1.0, g) - forward).abs() < 1e-12 * forward);
        assert!((phase_hg(-1.0, g) - backward).abs() < 1e-12 * forward);
        // g > 0 scatters forward (μ = 1 is the direction light already travelled).
        assert_eq!(phase_hg(1.0, g) > phase_hg(-1.0, g), g > 0.0);
    }
    for mu in [-1.0, -0.2, 0.6, 1.0] {
        assert_eq!(phase_hg(mu, 0.0), 1.0 / (4.0 * PI));
    }
}

#[test]
fn fibonacci_directions_are_unit_and_cover_the_sphere_evenly() {
    for n in [8u32, 16, 64] {
        let dirs: Vec<V3> = (0..n).map(|j| fibonacci(j, n)).collect();
        let mut centroid = [0.0; 3];
        let mut zz = 0.0;
        for d in &dirs {
            assert!((super::super::dot(*d, *d) - 1.0).abs() < 1e-12);
            centroid = add(centroid, scale(*d, 1.0 / f64::from(n)));
            zz += d[2] * d[2] / f64::from(n);
        }
        // An even cover has its centroid near 0 and ⟨z²⟩ near 1/3, within O(1/n).
        let c = super::super::dot(centroid, centroid).sqrt();
        assert!(c < 2.0 / f64::from(n), "n = {n}: centroid {c}");
        assert!(
            (zz - 1.0 / 3.0).abs() < 1.0 / f64::from(n),
            "n = {n}: ⟨z²⟩ = {zz}"
        );
    }
}

/// The P1 weight against the exact phase integral: radiance arriving from ω as
/// L(ω) = a + b ω·e (light travelling −ω), its mean Ψ and first moment M taken on the
/// Fibonacci set as the passes take them, and the light it sends on in travel direction −w,
/// ∫ 4π p_HG(ω·w) L(ω) dω / 4π = a + g b e·w exactly (HG's first Legendre coefficient is g).
#[test]
fn p1_gain_is_the_phase_integral_of_a_linear_radiance() {
    let n = 256;
    let e = super::super::norm([0.3, -0.5, 0.8]);
    for (a, b) in [(1.0, 0.6), (0.5, -0.45), (2.0, 0.0)] {
        let lum = |w: V3| a + b * super::super::dot(w, e);
        let mut psi = 0.0;
        let mut m = [0.0; 3];
        for j in 0..n {
            let w = fibonacci(j, n);
            psi += lum(w) / f64::from(n);
            m = add(m, scale(w, lum(w) / f64::from(n)));
        }
        for g in [-0.6, 0.0, 0.3, 0.8] {
            for w in [e, scale(e, -1.0), super::super::norm([1.0, 0.2, 0.1])] {
                let got = psi * last_event_gain([psi; 3], m, None, w, g);
                let exact = a + g * b * super::super::dot(e, w);
                assert!(
                    (got - exact).abs() < 0.01 * a,
                    "a {a}, b {b}, g {g}, w {w:?}: {got} against {exact}"
                );
            }
        }
    }
    // Never negative, whatever the moment: a beam straight away from w at g = 0.9.
    assert_eq!(
        last_event_gain([1.0; 3], [-1.0, 0.0, 0.0], None, [1.0, 0.0, 0.0], 0.9),
        0.0
    );
}

/// The P2 weight against the exact phase integral: L(ω) = a + b ω·e + c ((ω·u)² − 1/3), its
/// mean, first moment and quadrupole (1/n) Σ_j (ω_j ω_jᵀ − I/3) L_j taken on the Fibonacci set
/// as the passes take them. HG's Legendre coefficients are gˡ, so what it sends on in travel
/// direction −w is a + g b e·w + g² c ((w·u)² − 1/3) exactly; P1 alone misses the last term.
#[test]
fn p2_gain_is_the_phase_integral_of_a_quadratic_radiance() {
    let n = 512;
    let e = super::super::norm([0.3, -0.5, 0.8]);
    let u = super::super::norm([-0.7, 0.1, 0.4]);
    let dot = super::super::dot;
    for (a, b, c) in [(1.0, 0.6, 0.9), (0.5, -0.45, -0.6), (2.0, 0.0, 1.5)] {
        let lum = |w: V3| a + b * dot(w, e) + c * (dot(w, u).powi(2) - 1.0 / 3.0);
        let (mut psi, mut m, mut diag, mut off) = (0.0, [0.0; 3], [0.0; 3], [0.0; 3]);
        for j in 0..n {
            let w = fibonacci(j, n);
            let l = lum(w) / f64::from(n);
            psi += l;
            m = add(m, scale(w, l));
            diag = add(diag, std::array::from_fn(|k| (w[k] * w[k] - 1.0 / 3.0) * l));
            off = add(off, scale([w[0] * w[1], w[0] * w[2], w[1] * w[2]], l));
        }
        for g in [-0.6, 0.3, 0.5, 0.8] {
            for w in [e, u, scale(u, -1.0), super::super::norm([1.0, 0.2, 0.1])] {
                let exact = a + g * b * dot(e, w) + g * g * c * (dot(w, u).powi(2) - 1.0 / 3.0);
                let p2 = psi * last_event_gain([psi; 3], m, Some((diag, off)), w, g);
                assert!(
                    (p2 - exact).abs() < 0.01 * a,
                    "a {a}, b {b}, c {c}, g {g}, w {w:?}: {p2} against {exact}"
                );
                // The l = 2 term is what P1 leaves out.
                let p1 = psi * last_event_gain([psi; 3], m, None, w, g);
                let missing = g * g * c * (dot(w, u).powi(2) - 1.0 / 3.0);
                assert!(
                    (p1 - (exact - missing)).abs() < 0.01 * a,
                    "P1 at g {g}: {p1} against {}",
                    exact - missing
                );
            }
        }
    }
}
