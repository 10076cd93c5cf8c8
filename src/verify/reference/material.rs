//! The material as the reference sees it: cuts, bites, slice gaps, the crust outline's depth,
//! the crust's density and browning, and the albedo gradient, in f64 and written apart from
//! src/model/shape.rs and the shaders (shaders/common/model.glsl `material_density` is what it
//! must agree with).
//!
//! The crust depth is a minimum of linear pieces dot(n, p) + c and at most one curved piece
//! about the z axis (the cylinder, the loaf's dome): the offset-ellipse depth, the d with
//! (x' / (a − d))² + (y' / (b − d))² = 1, solved here by Newton's method from above (E²
//! is convex and rising in d, so the iterates fall monotonically onto the root). Its level
//! sets are planes and elliptic cylinders of semi-axes (a − d, b − d), so every surface where
//! the density, the crust flag or the browning's formula changes (depth 0, the thickness, the
//! browning's kinks; bites and slice gaps) is a plane, an ellipsoid or an elliptic cylinder,
//! and its crossings with a ray are roots of linear or quadratic equations. Where the depth's
//! minimum switches from one piece to another (a kink of the browning) is a plane between two
//! linear pieces and, between a linear piece and the curved one, the roots of a quartic in
//! the ray's t (substitute d = dot(n, p) + c into the equation above, cleared of
//! denominators). [`Material::breaks`] lists all of these as exact break points.

use super::{add, dot, scale, Grid, V3};
use crate::model::color::GRADIENT_LEN;
use crate::model::scene::{CrustShape, Scene};

/// A linear piece of the crust depth: dot(n, p) + c.
#[derive(Clone, Copy, Debug)]
struct Lin {
    n: V3,
    c: f64,
}

/// The curved piece of the crust depth: the offset-ellipse depth about `center` with
/// semi-axes `semi` (see the module's doc), in effect where y > `above` (−∞ for the
/// cylinder).
#[derive(Clone, Copy, Debug)]
struct Round {
    center: [f64; 2],
    semi: [f64; 2],
    above: f64,
}

/// The gaps between slices: slabs |dot(n, p) − (lo + k len / count)| < half for
/// k = 1 … count − 1, with `half` = min(gap / 2, len / (2 count)) (the GPU rounds u to the
/// nearest k, so a gap never reaches past half a slice).
#[derive(Clone, Copy, Debug)]
struct Gaps {
    n: V3,
    lo: f64,
    len: f64,
    count: f64,
    gap: f64,
}

/// The material at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Density (σ = k · density): 0 outside the outline or cut away, max(ρ, crust density)
    /// in the crust, ρ in the crumb.
    pub density: f64,
    /// Within the crust's thickness of the outline.
    pub crust: bool,
    /// 1 in the crust, falling to 0 over the browning depth into the crumb (the GPU's
    /// `crust` value, which picks the albedo).
    pub browning: f64,
}

const AIR: Sample = Sample {
    density: 0.0,
    crust: false,
    browning: 0.0,
};

/// The scene's material in f64.
pub(super) struct Material {
    pub(super) cuts: Vec<(V3, f64)>,
    bites: Vec<(V3, V3)>,
    gaps: Option<Gaps>,
    pub(super) shape: CrustShape,
    lins: Vec<Lin>,
    round: Option<Round>,
    thickness: f64,
    pub(super) crust_density: f64,
    browning: f64,
    gradient: [V3; GRADIENT_LEN],
}

fn lin(n: V3, c: f64) -> Lin {
    Lin { n, c }
}

impl Material {
    pub(super) fn new(scene: &Scene) -> Self {
        let f3 = |v: [f32; 3]| v.map(f64::from);
        let c = &scene.crust;
        let (x, y, z) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
        let neg = |v: V3| scale(v, -1.0);
        let (lins, round) = match c.shape {
            CrustShape::None => (Vec::new(), None),
            CrustShape::Cylinder => (
                Vec::new(),
                Some(Round {
                    center: [0.5, 0.5],
                    semi: [0.5, 0.5],
                    above: f64::NEG_INFINITY,
                }),
            ),
            CrustShape::Box => (
                [x, y, z]
                    .into_iter()
                    .flat_map(|a| [lin(a, 0.0), lin(neg(a), 1.0)])
                    .collect(),
                None,
            ),
            CrustShape::Loaf => {
                let dome = f64::from(c.dome);
                (
                    vec![
                        lin(y, 0.0),
                        // The box's top: only below the dome's base, in the core, is it the
                        // nearest (it keeps the depth continuous across the base there).
                        lin(neg(y), 1.0),
                        lin(x, 0.0),
                        lin(neg(x), 1.0),
                        lin(z, 0.0),
                        lin(neg(z), 1.0),
                    ],
                    Some(Round {
                        center: [0.5, 1.0 - dome],
                        semi: [0.5, dome],
                        above: 1.0 - dome,
                    }),
                )
            }
        };
        let s = &scene.slices;
        let gaps = (s.count >= 2 && s.gap > 0.0).then(|| {
            let n = f3(s.normal);
            let n = scale(n, 1.0 / dot(n, n).sqrt());
            Gaps {
                n,
                lo: n.iter().map(|c| c.min(0.0)).sum(),
                len: n.iter().map(|c| c.abs()).sum(),
                count: f64::from(s.count),
                gap: f64::from(s.gap),
            }
        });
        let m = &scene.material;
        // The table the GPU interpolates (its entries are scene data, uploaded as they are).
        let table = crate::model::color::gradient(m.crumb_color, m.crust_color, m.gradient);
        Material {
            cuts: scene
                .cut
                .iter()
                .map(|c| (f3(c.normal), f64::from(c.offset)))
                .collect(),
            bites: scene
                .bite
                .iter()
                .map(|b| (f3(b.center), f3(b.radii)))
                .collect(),
            gaps,
            shape: c.shape,
            lins,
            round,
            thickness: f64::from(c.thickness),
            crust_density: f64::from(c.density),
            browning: f64::from(c.browning),
            gradient: table.map(f3),
        }
    }

    /// Depth of p inside the crust outline (negative outside, +∞ without a crust).
    pub(super) fn depth(&self, p: V3) -> f64 {
        let mut d = self
            .lins
            .iter()
            .map(|l| dot(l.n, p) + l.c)
            .fold(f64::INFINITY, f64::min);
        if let Some(r) = &self.round {
            if p[1] > r.above {
                d = d.min(r.depth(p));
            }
        }
        d
    }

    /// Is p inside a bite or a gap between slices?
    fn carved(&self, p: V3) -> bool {
        let bitten = self.bites.iter().any(|(c, r)| {
            let q: V3 = std::array::from_fn(|a| (p[a] - c[a]) / r[a]);
            dot(q, q) < 1.0
        });
        bitten
            || self.gaps.is_some_and(|g| {
                let u = (dot(g.n, p) - g.lo) / g.len * g.count;
                let k = u.round();
                k >= 1.0 && k <= g.count - 1.0 && (u - k).abs() * g.len / g.count < 0.5 * g.gap
            })
    }

    /// The material at volume point p with density field `grid`.
    pub(super) fn sample(&self, grid: &Grid, p: V3) -> Sample {
        if self.cuts.iter().any(|(n, w)| dot(*n, p) > *w) || self.carved(p) {
            return AIR;
        }
        let rho = grid.density(p);
        if self.shape == CrustShape::None {
            return Sample {
                density: rho,
                crust: false,
                browning: 0.0,
            };
        }
        let depth = self.depth(p);
        if depth < 0.0 {
            return AIR;
        }
        let (th, br) = (self.thickness, self.browning);
        if depth < th {
            return Sample {
                density: rho.max(self.crust_density),
                crust: true,
                browning: 1.0,
            };
        }
        let browning = if br > 0.0 {
            let s = ((depth - th) / br).clamp(0.0, 1.0);
            1.0 - s * s * (3.0 - 2.0 * s)
        } else {
            0.0
        };
        Sample {
            density: rho,
            crust: false,
            browning,
        }
    }

    /// Albedo for browning b: the gradient table, linearly interpolated between entries.
    pub(super) fn albedo(&self, b: f64) -> V3 {
        if self.shape == CrustShape::None {
            return self.gradient[0];
        }
        let x = b.clamp(0.0, 1.0) * (GRADIENT_LEN - 1) as f64;
        let i = (x.floor() as usize).min(GRADIENT_LEN - 2);
        let f = x - i as f64;
        add(
            scale(self.gradient[i], 1.0 - f),
            scale(self.gradient[i + 1], f),
        )
    }

    /// Appends the t in (t0, t1) where o + t d crosses a surface of the material: bites, slice
    /// gaps, the outline and the crust's inner boundary (where density or the crust flag can
    /// jump) and, with `albedo`, where the browning's formula changes (its end, the depths
    /// where it crosses a gradient entry, and where the depth's minimum switches pieces
    /// inside the browning layer), so that between break points the albedo is smooth.
    pub(super) fn breaks(&self, o: V3, d: V3, t0: f64, t1: f64, albedo: bool, out: &mut Vec<f64>) {
        let start = out.len();
        for (c, r) in &self.bites {
            let q0: V3 = std::array::from_fn(|a| (o[a] - c[a]) / r[a]);
            let qd: V3 = std::array::from_fn(|a| d[a] / r[a]);
            quadratic_roots(dot(qd, qd), 2.0 * dot(q0, qd), dot(q0, q0) - 1.0, out);
        }
        if let Some(g) = &self.gaps {
            let (s0, sd) = (dot(g.n, o), dot(g.n, d));
            let half = (0.5 * g.gap).min(0.5 * g.len / g.count);
            if sd != 0.0 {
                for k in 1..g.count as u32 {
                    let mid = g.lo + f64::from(k) * g.len / g.count;
                    out.extend([mid - half, mid + half].map(|s| (s - s0) / sd));
                }
            }
        }
        if self.shape != CrustShape::None {
            let mut levels = vec![0.0, self.thickness];
            if albedo && self.browning > 0.0 {
                levels.extend(browning_kinks().map(|s| self.thickness + self.browning * s));
            }
            for &level in &levels {
                self.level_crossings(o, d, level, out);
            }
            if let Some(r) = self.round.filter(|r| r.above.is_finite()) {
                // Where the dome's piece of the depth switches on: the depth is continuous
                // there (with a continuous gradient in the crust), its second derivative jumps.
                if d[1] != 0.0 {
                    out.push((r.above - o[1]) / d[1]);
                }
            }
            if albedo && self.browning > 0.0 {
                self.switches(o, d, out);
            }
        }
        let mut k = start;
        for i in start..out.len() {
            let t = out[i];
            if t > t0 && t < t1 {
                out[k] = t;
                k += 1;
            }
        }
        out.truncate(k);
    }

    /// Where the crust depth along o + t d can equal `level`.
    fn level_crossings(&self, o: V3, d: V3, level: f64, out: &mut Vec<f64>) {
        for l in &self.lins {
            let (a, b) = (dot(l.n, o) + l.c, dot(l.n, d));
            if b != 0.0 {
                out.push((level - a) / b);
            }
        }
        if let Some(r) = &self.round {
            // depth = level on the ellipse of semi-axes semi − level (empty past the smaller).
            let semi = r.semi.map(|s| s - level);
            if semi[0] > 0.0 && semi[1] > 0.0 {
                let [a2, a1, a0] = r.e2_along(semi, o, d);
                quadratic_roots(a2, a1, a0 - 1.0, out);
            }
        }
    }

    /// Where the depth's minimum can switch from one piece to another inside the browning
    /// layer (kinks of the browning along the ray).
    fn switches(&self, o: V3, d: V3, out: &mut Vec<f64>) {
        let mut found = Vec::new();
        let line: Vec<(f64, f64)> = self
            .lins
            .iter()
            .map(|l| (dot(l.n, o) + l.c, dot(l.n, d)))
            .collect();
        for (i, &(ai, bi)) in line.iter().enumerate() {
            for &(aj, bj) in &line[i + 1..] {
                if bi != bj {
                    found.push((aj - ai) / (bi - bj));
                }
            }
            if let Some(r) = &self.round {
                r.switches(o, d, (ai, bi), &mut found);
            }
        }
        let (lo, hi) = (self.thickness, self.thickness + self.browning);
        let slack = 1e-9;
        out.extend(found.into_iter().filter(|&t| {
            let depth = self.depth(add(o, scale(d, t)));
            depth > lo - slack && depth < hi + slack
        }));
    }
}

impl Round {
    /// The offset-ellipse depth at p: Newton on E²(d) − 1 from the upper bound
    /// min(a − |x'|, b − |y'|), converging from above; min(a, b) where no root lies below it
    /// (the inner ellipse has shrunk to a segment).
    fn depth(&self, p: V3) -> f64 {
        let [a, b] = self.semi;
        let x = (p[0] - self.center[0]).abs();
        let y = (p[1] - self.center[1]).abs();
        if a == b {
            return a - x.hypot(y);
        }
        let mut d = (a - x).min(b - y);
        for _ in 0..200 {
            let (u, v) = (a - d, b - d);
            if u <= 0.0 || v <= 0.0 {
                return d;
            }
            let f = (x / u).powi(2) + (y / v).powi(2) - 1.0;
            let df = 2.0 * (x * x / (u * u * u) + y * y / (v * v * v));
            if f <= 0.0 || df <= 0.0 {
                return d;
            }
            let next = d - f / df;
            if next >= d {
                return d;
            }
            d = next;
        }
        d
    }

    /// e² along o + t d for the ellipse of semi-axes `semi` about the centre, as the
    /// coefficients [t², t, 1] of a quadratic.
    fn e2_along(&self, semi: [f64; 2], o: V3, d: V3) -> [f64; 3] {
        let q0 = [
            (o[0] - self.center[0]) / semi[0],
            (o[1] - self.center[1]) / semi[1],
        ];
        let qd = [d[0] / semi[0], d[1] / semi[1]];
        [
            qd[0] * qd[0] + qd[1] * qd[1],
            2.0 * (q0[0] * qd[0] + q0[1] * qd[1]),
            q0[0] * q0[0] + q0[1] * q0[1],
        ]
    }

    /// Appends the t where this piece can equal the linear piece α + β t along o + t d: the
    /// real roots of x'² (b − L)² + y'² (a − L)² − (a − L)² (b − L)², L = α + β t.
    fn switches(&self, o: V3, d: V3, (alpha, beta): (f64, f64), out: &mut Vec<f64>) {
        let [a, b] = self.semi;
        let x = [o[0] - self.center[0], d[0]];
        let y = [o[1] - self.center[1], d[1]];
        let (ua, ub) = ([a - alpha, -beta], [b - alpha, -beta]);
        let mut p = poly_sub(
            poly_add(
                poly_mul(&poly_mul(&x, &x), &poly_mul(&ub, &ub)),
                poly_mul(&poly_mul(&y, &y), &poly_mul(&ua, &ua)),
            ),
            poly_mul(&poly_mul(&ua, &ua), &poly_mul(&ub, &ub)),
        );
        while p.len() > 1 && p[p.len() - 1] == 0.0 {
            p.pop();
        }
        // Roots farther out than this do not lie on a ray through the unit cube.
        polynomial_roots(&p, -1e3, 1e3, out);
    }
}

/// Coefficients, lowest degree first.
fn poly_mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            r[i + j] += a * b;
        }
    }
    r
}

fn poly_add(p: Vec<f64>, q: Vec<f64>) -> Vec<f64> {
    let n = p.len().max(q.len());
    (0..n)
        .map(|i| p.get(i).unwrap_or(&0.0) + q.get(i).unwrap_or(&0.0))
        .collect()
}

fn poly_sub(p: Vec<f64>, q: Vec<f64>) -> Vec<f64> {
    poly_add(p, q.into_iter().map(|c| -c).collect())
}

fn poly_eval(p: &[f64], t: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, c| acc * t + c)
}

/// Appends the real roots of the polynomial `p` (lowest degree first) in [lo, hi] where it
/// changes sign: between consecutive critical points (the derivative's roots, found the same
/// way) it is monotone, so each sign change is one root, found by bisection to f64 precision.
/// Roots of even multiplicity (tangencies, where the pieces touch without switching) are
/// not reported.
fn polynomial_roots(p: &[f64], lo: f64, hi: f64, out: &mut Vec<f64>) {
    if p.len() < 2 {
        return;
    }
    let dp: Vec<f64> = p
        .iter()
        .enumerate()
        .skip(1)
        .map(|(i, c)| i as f64 * c)
        .collect();
    let mut ends = vec![lo];
    polynomial_roots(&dp, lo, hi, &mut ends);
    ends.sort_by(f64::total_cmp);
    ends.push(hi);
    for w in ends.windows(2) {
        let (mut a, mut b) = (w[0], w[1]);
        let (fa, fb) = (poly_eval(p, a), poly_eval(p, b));
        if fa == 0.0 {
            out.push(a);
            continue;
        }
        if fa.signum() == fb.signum() {
            continue;
        }
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            if poly_eval(p, m).signum() == fa.signum() {
                a = m;
            } else {
                b = m;
            }
        }
        out.push(0.5 * (a + b));
    }
}

/// The fractions s of the browning depth where the albedo's formula changes: where
/// 1 − smoothstep(s) crosses an entry j / (GRADIENT_LEN − 1) of the table, and s = 1.
fn browning_kinks() -> impl Iterator<Item = f64> {
    // smoothstep(s) = 3s² − 2s³ = y on [0, 1] is inverted by s = 1/2 − sin(asin(1 − 2y) / 3).
    let inverse = |y: f64| 0.5 - ((1.0 - 2.0 * y).asin() / 3.0).sin();
    (1..GRADIENT_LEN - 1)
        .map(move |j| inverse(1.0 - j as f64 / (GRADIENT_LEN - 1) as f64))
        .chain([1.0])
}

/// Appends the real roots of a t² + b t + c (a linear or no equation when a = 0).
fn quadratic_roots(a: f64, b: f64, c: f64, out: &mut Vec<f64>) {
    if a == 0.0 {
        if b != 0.0 {
            out.push(-c / b);
        }
        return;
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return;
    }
    // The stable form: no cancellation between −b and √disc.
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q != 0.0 {
        out.extend([q / a, c / q]);
    } else {
        out.push(0.0);
    }
}

#[cfg(test)]
mod tests;
