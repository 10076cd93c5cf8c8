//! The density grid as the reference sees it: trilinear interpolation with clamp to edge
//! (GL convention: texel i's centre at (i + 0.5) / n), a 3D-DDA that lists where a straight
//! line crosses the lattice of voxel centres, and the exact quadrature and root finding that
//! work because the field is a cubic polynomial along a line within one cell.

/// A read-only view of a density grid (x fastest, then y, then z).
#[derive(Clone, Copy)]
pub struct Grid<'a> {
    pub n: [usize; 3],
    pub data: &'a [f32],
}

/// 2-point Gauss–Legendre nodes on [-1, 1] (weights 1): exact for cubics.
const GL2: f64 = 0.577_350_269_189_625_8;

impl Grid<'_> {
    /// Trilinear density at volume-space point p, clamped to the edge texels outside the
    /// lattice of voxel centres.
    pub fn density(&self, p: [f64; 3]) -> f64 {
        let mut i0 = [0usize; 3];
        let mut i1 = [0usize; 3];
        let mut f = [0.0f64; 3];
        for a in 0..3 {
            let n = self.n[a];
            let u = (p[a] * n as f64 - 0.5).clamp(0.0, (n - 1) as f64);
            let lo = (u.floor() as usize).min(n - 1);
            i0[a] = lo;
            i1[a] = (lo + 1).min(n - 1);
            f[a] = u - lo as f64;
        }
        let at = |x: usize, y: usize, z: usize| {
            f64::from(self.data[x + self.n[0] * (y + self.n[1] * z)])
        };
        let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
        let c00 = lerp(at(i0[0], i0[1], i0[2]), at(i1[0], i0[1], i0[2]), f[0]);
        let c10 = lerp(at(i0[0], i1[1], i0[2]), at(i1[0], i1[1], i0[2]), f[0]);
        let c01 = lerp(at(i0[0], i0[1], i1[2]), at(i1[0], i0[1], i1[2]), f[0]);
        let c11 = lerp(at(i0[0], i1[1], i1[2]), at(i1[0], i1[1], i1[2]), f[0]);
        lerp(lerp(c00, c10, f[1]), lerp(c01, c11, f[1]), f[2])
    }

    /// Appends, in increasing order, every t in (t0, t1) where o + t d (volume space) crosses
    /// a lattice plane u_a = m · spacing (u_a = p_a · n_a − 0.5 in voxel units) inside the
    /// clamped range: the planes between which the field is one cubic along the line.
    /// `half` halves the spacing (the specular gradient samples at ± half a voxel, so its
    /// kinks sit on the half-integers). A 3D-DDA: per axis the next plane, stepping the axis crossed first.
    pub fn crossings(&self, o: [f64; 3], d: [f64; 3], t0: f64, t1: f64, half: bool) -> Vec<f64> {
        let s = if half { 0.5 } else { 1.0 };
        let mut next = [f64::INFINITY; 3];
        let mut plane = [0.0f64; 3];
        let mut dir = [0.0f64; 3];
        for a in 0..3 {
            let n = self.n[a] as f64;
            let du = d[a] * n;
            if du == 0.0 {
                continue;
            }
            let u = (o[a] + t0 * d[a]) * n - 0.5;
            let m = if du > 0.0 {
                (u / s).floor() + 1.0
            } else {
                (u / s).ceil() - 1.0
            };
            plane[a] = m * s;
            dir[a] = du.signum() * s;
            next[a] = ((plane[a] + 0.5) / n - o[a]) / d[a];
        }
        let mut out = Vec::new();
        loop {
            let a = if next[0] <= next[1] && next[0] <= next[2] {
                0
            } else if next[1] <= next[2] {
                1
            } else {
                2
            };
            let t = next[a];
            if t >= t1 || t.is_nan() {
                break;
            }
            // Beyond the outer centres the field is clamped: constant along that axis.
            let top = (self.n[a] - 1) as f64 + if half { 0.5 } else { 0.0 };
            let bottom = if half { -0.5 } else { 0.0 };
            if t > t0 && plane[a] >= bottom - 1e-9 && plane[a] <= top + 1e-9 {
                out.push(t);
            }
            plane[a] += dir[a];
            next[a] = ((plane[a] + 0.5) / self.n[a] as f64 - o[a]) / d[a];
        }
        out
    }
}

/// Exact integral over [a, b] of a function that is a cubic polynomial there.
pub fn gauss2(a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
    let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
    r * (f(m - r * GL2) + f(m + r * GL2))
}

/// Roots in (a, b) of g, a cubic polynomial there, in increasing order.
pub fn cubic_roots(a: f64, b: f64, g: impl Fn(f64) -> f64) -> Vec<f64> {
    // Monomial coefficients in s = (t - a) / (b - a) from four samples (exact for a cubic).
    let y = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0].map(|s| g(a + s * (b - a)));
    let c0 = y[0];
    let c1 = (-11.0 * y[0] + 18.0 * y[1] - 9.0 * y[2] + 2.0 * y[3]) / 2.0;
    let c2 = (18.0 * y[0] - 45.0 * y[1] + 36.0 * y[2] - 9.0 * y[3]) / 2.0;
    let c3 = (-9.0 * y[0] + 27.0 * y[1] - 27.0 * y[2] + 9.0 * y[3]) / 2.0;
    let p = |s: f64| ((c3 * s + c2) * s + c1) * s + c0;
    // Split [0, 1] where the derivative vanishes, then bisect every sign change.
    let mut cuts = vec![0.0];
    let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, c1);
    if qa.abs() > 1e-300 {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc > 0.0 {
            let r = disc.sqrt();
            let mut s = [(-qb - r) / (2.0 * qa), (-qb + r) / (2.0 * qa)];
            s.sort_by(f64::total_cmp);
            cuts.extend(s.iter().filter(|&&x| x > 0.0 && x < 1.0));
        }
    } else if qb.abs() > 1e-300 {
        let s = -qc / qb;
        if s > 0.0 && s < 1.0 {
            cuts.push(s);
        }
    }
    cuts.push(1.0);
    let mut roots = Vec::new();
    for w in cuts.windows(2) {
        let (mut lo, mut hi) = (w[0], w[1]);
        let (plo, phi) = (p(lo), p(hi));
        if plo == 0.0 || phi == 0.0 || plo.signum() == phi.signum() {
            continue;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if p(mid).signum() == plo.signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        roots.push(a + 0.5 * (lo + hi) * (b - a));
    }
    roots
}
