//! The reference: a CPU integrator of miga's render model (docs/render-model.md) in f64, written apart from
//! the shaders and sharing no code with them, against which every GPU mode is measured.
//!
//! - Optical depth of the trilinear grid along a straight ray is exact: the ray is cut where it
//!   crosses the lattice of voxel centres (a 3D-DDA), every surface of the material (bites,
//!   slice gaps, the crust outline and the crust's inner boundary: planes, ellipsoids and
//!   elliptic cylinders, see [`material`]) and where max(ρ, crust density) switches branch,
//!   so that σ is one cubic per piece, and each piece is integrated with 2-point
//!   Gauss–Legendre. Cut planes and the outer cylinder bound the ray's interval. This holds
//!   for camera rays and for light rays alike.
//! - The emission integral ∫ T(t) σ(t) c(t) dt + T_end · background is integrated per piece by
//!   adaptive Gauss–Kronrod (3/7 points) to an absolute tolerance spread over the ray, with the
//!   exact T(t) and the exact light transmittance T_L at every node. Camera rays are also cut
//!   where the browning's formula changes (its ends, the depths where it crosses an entry of
//!   the albedo gradient, and where the crust depth's minimum switches pieces), so that the
//!   albedo is smooth on every piece.
//! - Everything else is the GPU's model: crust (cylinder, box or loaf, with browning), cuts,
//!   bites and slices, the albedo gradient table, ambient + diffuse · T_L · light, the
//!   specular term from the raw density gradient by the tetrahedral difference with taps at
//!   ± half a voxel on every axis (Blinn exponent 32), and the march stopping where T reaches
//!   `min_transmittance` (the limit of the GPU's test as the step goes to 0). The specular
//!   term is matched exactly; its kinks
//!   (on the half-voxel lattice) are extra break points when it is on.
//! - It does not model the GPU's shadow approximations: T_L is always the exact transmittance
//!   to the light, whatever `render.shadows` says (none, naive and precomputed all approximate
//!   it), so a scene's reference does not depend on `[render]`.

mod grid;
mod material;
mod scatter;

pub use grid::{cubic_roots, gauss2, Grid};
pub use material::Sample;
pub use scatter::{fibonacci, phase_hg};

use crate::model::scene::{CrustShape, LightKind, Scene};
use crate::model::volume::Volume;
use material::Material;

pub(crate) type V3 = [f64; 3];

pub(crate) fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub(crate) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn scale(a: V3, s: f64) -> V3 {
    a.map(|x| x * s)
}
pub(crate) fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm(a: V3) -> V3 {
    scale(a, 1.0 / dot(a, a).sqrt())
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn f3(v: [f32; 3]) -> V3 {
    v.map(f64::from)
}

/// Alternate corners of the cube [−1, 1]³: the taps of the specular gradient.
const TETRAHEDRON: [V3; 4] = [
    [1.0, 1.0, 1.0],
    [1.0, -1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
];

/// The light as the reference sees it.
#[derive(Clone, Copy, Debug)]
pub(crate) enum RefLight {
    None,
    /// Unit world direction toward the light.
    Directional(V3),
    /// World position.
    Point(V3),
}

/// One scene and volume, ready to integrate in f64.
pub struct Model<'a> {
    grid: Grid<'a>,
    k: f64,
    material: Material,
    pub(crate) vol_min: V3,
    pub(crate) vol_size: V3,
    pub(crate) light: RefLight,
    light_rgb: V3,
    ambient: f64,
    diffuse: f64,
    specular: f64,
    background: V3,
    pub(crate) min_t: f64,
    cam: [V3; 4],
    tan_half: f64,
    pub(crate) size: (u32, u32),
    /// Absolute tolerance of the emission integral per pixel and channel.
    pub tolerance: f64,
    /// Henyey–Greenstein g of the single-scattering term.
    phase_g: f64,
    /// Sky radiance, and the occlusion and multiple-scattering grids (see [`scatter`]).
    sky: V3,
    scatter: scatter::Scatter,
    /// The march's last event on the multiple-scattering field: isotropic (g = 0 or
    /// isotropic orders), P1, or P2 with its quadrupole.
    scatter_phase: crate::model::scene::ScatterPhase,
}

impl<'a> Model<'a> {
    /// The model of `scene` (assumed valid) with `volume` as its density.
    pub fn new(scene: &Scene, volume: &'a Volume) -> Self {
        let c = &scene.camera;
        let (pos, target, up) = (f3(c.position), f3(c.target), f3(c.up));
        let fwd = norm(sub(target, pos));
        let right = norm(cross(fwd, up));
        let cam_up = cross(right, fwd);
        let extent = f3(scene.volume.extent);
        let l = &scene.light;
        let light = match l.kind {
            LightKind::None => RefLight::None,
            LightKind::Directional => RefLight::Directional(scale(norm(f3(l.direction)), -1.0)),
            LightKind::Point => RefLight::Point(f3(l.position)),
        };
        let m = &scene.material;
        let mut model = Model {
            grid: Grid {
                n: volume.dims,
                data: &volume.data,
            },
            k: f64::from(m.extinction),
            material: Material::new(scene),
            vol_min: sub(f3(scene.volume.center), scale(extent, 0.5)),
            vol_size: extent,
            light,
            light_rgb: match l.kind {
                LightKind::None => [0.0; 3],
                _ => scale(f3(l.color), f64::from(l.intensity)),
            },
            ambient: f64::from(m.ambient),
            diffuse: f64::from(m.diffuse),
            specular: if l.kind == LightKind::None {
                0.0
            } else {
                f64::from(m.specular)
            },
            background: f3(scene.image.background),
            min_t: f64::from(scene.render.min_transmittance),
            cam: [pos, right, cam_up, fwd],
            tan_half: (0.5 * f64::from(c.fov_deg).to_radians()).tan(),
            size: (scene.image.width, scene.image.height),
            tolerance: 1e-6,
            phase_g: f64::from(m.phase_g),
            sky: f3(scene.sky.radiance),
            scatter: scatter::Scatter {
                occlusion: None,
                multiple: None,
            },
            scatter_phase: crate::model::scene::ScatterPhase::Isotropic,
        };
        let r = &scene.render;
        let cfg = scatter::ScatterCfg {
            sky: model.sky,
            multiple: crate::model::scene::Scattering::Multiple == r.scattering,
            occlusion_res: r.occlusion_res as usize,
            occlusion_dirs: r.occlusion_dirs,
            res: r.scatter_res as usize,
            dirs: r.scatter_dirs,
            orders: r.scatter_orders,
            // The isotropic orders (`scatter_phase = "isotropic"`) are those of g = 0.
            g: match r.scatter_phase {
                crate::model::scene::ScatterPhase::P1 | crate::model::scene::ScatterPhase::P2 => {
                    f64::from(m.phase_g)
                }
                crate::model::scene::ScatterPhase::Isotropic => 0.0,
            },
        };
        if cfg.g != 0.0 {
            model.scatter_phase = r.scatter_phase;
        }
        if cfg.multiple || scene.sky.active() {
            model.scatter = model.build_scatter(&cfg);
        }
        model
    }

    /// The material (density with crust, cuts, bites and slices; crust flag; browning) at
    /// volume point p.
    pub fn material(&self, p: V3) -> Sample {
        self.material.sample(&self.grid, p)
    }

    /// Interval of o + t d (volume space) inside the cube, the cuts and the cylinder.
    pub fn interval(&self, o: V3, d: V3) -> Option<(f64, f64)> {
        let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
        for a in 0..3 {
            if d[a] == 0.0 {
                if !(0.0..=1.0).contains(&o[a]) {
                    return None;
                }
            } else {
                let (ta, tb) = (-o[a] / d[a], (1.0 - o[a]) / d[a]);
                t0 = t0.max(ta.min(tb));
                t1 = t1.min(ta.max(tb));
            }
        }
        for (n, w) in &self.material.cuts {
            let (dn, s0) = (dot(*n, d), w - dot(*n, o));
            if dn == 0.0 {
                if s0 < 0.0 {
                    return None;
                }
            } else if dn > 0.0 {
                t1 = t1.min(s0 / dn);
            } else {
                t0 = t0.max(s0 / dn);
            }
        }
        if self.material.shape == CrustShape::Cylinder {
            let (lo, hi) = cylinder_hits(o, d, 0.5)?;
            t0 = t0.max(lo);
            t1 = t1.min(hi);
        }
        (t0 < t1).then_some((t0, t1))
    }

    /// Sorted break points of o + t d in [t0, t1] (ends included) between which σ is one
    /// cubic polynomial; `half` adds the half-voxel lattice of the specular gradient and
    /// `albedo` the surfaces where the browning's formula changes.
    fn pieces(&self, o: V3, d: V3, t0: f64, t1: f64, half: bool, albedo: bool) -> Vec<f64> {
        let mut ts = vec![t0];
        ts.extend(self.grid.crossings(o, d, t0, t1, half));
        self.material.breaks(o, d, t0, t1, albedo, &mut ts);
        ts.push(t1);
        ts.sort_by(f64::total_cmp);
        ts.dedup_by(|a, b| (*a - *b).abs() < 1e-14);
        let c = self.material.crust_density;
        if self.material.shape == CrustShape::None || c <= 0.0 {
            return ts;
        }
        // In the crust σ = k max(ρ, c): split where the cubic ρ crosses c.
        let mut out = vec![ts[0]];
        for w in ts.windows(2) {
            let (a, b) = (w[0], w[1]);
            if self.material(add(o, scale(d, 0.5 * (a + b)))).crust {
                out.extend(cubic_roots(a, b, |t| {
                    self.grid.density(add(o, scale(d, t))) - c
                }));
            }
            out.push(b);
        }
        out
    }

    /// Extinction σ (per world length) at volume point p, and the material there.
    pub(crate) fn sigma(&self, p: V3) -> (f64, Sample) {
        let m = self.material(p);
        (self.k * m.density, m)
    }

    /// Exact optical depth of o + t d over [t0, t1] (d in volume units per world length, so
    /// t is world length); no clipping beyond what the caller did.
    pub fn optical_depth(&self, o: V3, d: V3, t0: f64, t1: f64) -> f64 {
        if t1 <= t0 {
            return 0.0;
        }
        let ts = self.pieces(o, d, t0, t1, false, false);
        ts.windows(2)
            .map(|w| gauss2(w[0], w[1], |t| self.sigma(add(o, scale(d, t))).0))
            .sum()
    }

    /// Unit world direction toward the light from volume point p, and the distance to it.
    pub(crate) fn toward_light(&self, p: V3) -> (V3, f64) {
        match self.light {
            RefLight::Point(pos) => {
                let w = sub(pos, add(self.vol_min, mul(p, self.vol_size)));
                let dist = dot(w, w).sqrt();
                if dist > 0.0 {
                    (scale(w, 1.0 / dist), dist)
                } else {
                    ([0.0, 0.0, 1.0], dist)
                }
            }
            RefLight::Directional(w) => (w, f64::INFINITY),
            RefLight::None => ([0.0, 0.0, 1.0], f64::INFINITY),
        }
    }

    /// Exact optical depth from volume point p to the light (or to the material's exit).
    pub fn tau_to_light(&self, p: V3) -> f64 {
        let (w, dist) = self.toward_light(p);
        let dv = div(w, self.vol_size);
        match self.interval(p, dv) {
            Some((a, b)) => self.optical_depth(p, dv, a.max(0.0), b.min(dist)),
            None => 0.0,
        }
    }

    /// Camera ray of pixel (x, y): volume-space origin, direction per world length, and the
    /// unit world direction.
    pub(crate) fn camera_ray(&self, x: u32, y: u32) -> (V3, V3, V3) {
        let [pos, right, up, fwd] = self.cam;
        let (w, h) = (f64::from(self.size.0), f64::from(self.size.1));
        let nx = (f64::from(x) + 0.5) / w * 2.0 - 1.0;
        let ny = (f64::from(y) + 0.5) / h * 2.0 - 1.0;
        let dir = norm(add(
            fwd,
            sub(
                scale(right, nx * self.tan_half * w / h),
                scale(up, ny * self.tan_half),
            ),
        ));
        let o = div(sub(pos, self.vol_min), self.vol_size);
        (o, div(dir, self.vol_size), dir)
    }

    /// Colour emitted per unit extinction at p (c in L += T α c) with browning `browning`,
    /// with exact shadows.
    fn emitted(&self, p: V3, browning: f64, view: V3) -> V3 {
        let albedo = self.material.albedo(browning);
        let mut inscatter = [0.0; 3];
        if let Some(v) = &self.scatter.occlusion {
            inscatter = std::array::from_fn(|i| v.at(p)[i] * self.sky[i]);
        }
        if let Some(ms) = &self.scatter.multiple {
            use crate::model::scene::ScatterPhase;
            let psi = ms.radiance.at(p);
            // The last event: light arriving from ω, on towards the camera (−view).
            let quad = (self.scatter_phase == ScatterPhase::P2)
                .then(|| (ms.quad_diag.at(p), ms.quad_off.at(p)));
            let gain = if self.scatter_phase == ScatterPhase::Isotropic {
                1.0
            } else {
                scatter::last_event_gain(psi, ms.moment.at(p), quad, view, self.phase_g)
            };
            inscatter = add(inscatter, scale(psi, gain));
        }
        let physical: V3 = std::array::from_fn(|i| albedo[i] * self.diffuse * inscatter[i]);
        if matches!(self.light, RefLight::None) {
            return add(scale(albedo, self.ambient), physical);
        }
        let tl = (-self.tau_to_light(p)).exp();
        let (l, _) = self.toward_light(p);
        let phase = 4.0 * std::f64::consts::PI * phase_hg(dot(view, l), self.phase_g);
        let mut c: V3 = std::array::from_fn(|i| {
            albedo[i] * (self.ambient + self.diffuse * tl * phase * self.light_rgb[i])
        });
        c = add(c, physical);
        if self.specular > 0.0 {
            let e: V3 = std::array::from_fn(|a| 0.5 / self.grid.n[a] as f64);
            // The tetrahedral difference: ½ Σ v ρ(p + e·v) over the cube's alternate corners.
            let mut g = [0.0; 3];
            for v in TETRAHEDRON {
                let f = self
                    .grid
                    .density(std::array::from_fn(|a| p[a] + e[a] * v[a]));
                for a in 0..3 {
                    g[a] += 0.5 * v[a] * f;
                }
            }
            let len = dot(g, g).sqrt();
            if len >= 1e-4 {
                let (l, _) = self.toward_light(p);
                let h = norm(sub(l, view));
                let s = (-dot(g, h) / len).max(0.0).powi(32);
                c = add(c, scale(self.light_rgb, self.specular * s * tl));
            }
        }
        c
    }

    /// Linear RGB of pixel (x, y), integrated to `tolerance`.
    pub fn radiance(&self, x: u32, y: u32) -> V3 {
        let (o, d, view) = self.camera_ray(x, y);
        let Some((a, b)) = self.interval(o, d) else {
            return self.background;
        };
        let t0 = a.max(0.0);
        if b <= t0 {
            return self.background;
        }
        let half = self.specular > 0.0;
        let ts = self.pieces(o, d, t0, b, half, true);
        let tau_stop = if self.min_t > 0.0 {
            -self.min_t.ln()
        } else {
            f64::INFINITY
        };
        let mut tau = 0.0;
        let mut radiance = [0.0; 3];
        for w in ts.windows(2) {
            let (pa, mut pb) = (w[0], w[1]);
            let sig = |t: f64| self.sigma(add(o, scale(d, t))).0;
            let mut piece = gauss2(pa, pb, sig);
            let stop = tau + piece >= tau_stop;
            if stop {
                pb = solve_depth(pa, pb, tau_stop - tau, &sig);
                piece = tau_stop - tau;
            }
            let tol = self.tolerance * (pb - pa) / (b - t0);
            let f = |t: f64| {
                let p = add(o, scale(d, t));
                let (s, m) = self.sigma(p);
                if s <= 0.0 {
                    return [0.0; 3];
                }
                let t_cam = (-(tau + gauss2(pa, t, sig))).exp();
                scale(self.emitted(p, m.browning, view), t_cam * s)
            };
            radiance = add(radiance, adaptive(&f, pa, pb, tol, 0));
            tau += piece;
            if stop {
                break;
            }
        }
        let t_end = if tau >= tau_stop {
            self.min_t
        } else {
            (-tau).exp()
        };
        add(radiance, scale(self.background, t_end))
    }

    /// The radiance of each pixel, on all cores.
    pub fn evaluate(&self, pixels: &[(u32, u32)]) -> Vec<V3> {
        self.evaluate_with_progress(pixels, &mut |_| {})
    }

    /// [`Model::evaluate`], calling `progress` on this thread with the fraction of pixels done
    /// each time a worker finishes a chunk.
    pub fn evaluate_with_progress(
        &self,
        pixels: &[(u32, u32)],
        progress: &mut dyn FnMut(f32),
    ) -> Vec<V3> {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let mut out = vec![[0.0; 3]; pixels.len()];
        let chunk = pixels.len().div_ceil(threads * 8).max(1);
        let next = std::sync::atomic::AtomicUsize::new(0);
        let results = std::sync::Mutex::new(&mut out);
        let (done_tx, done_rx) = std::sync::mpsc::channel::<usize>();
        std::thread::scope(|s| {
            for _ in 0..threads {
                let done_tx = done_tx.clone();
                let (next, results) = (&next, &results);
                s.spawn(move || loop {
                    let start = next.fetch_add(chunk, std::sync::atomic::Ordering::Relaxed);
                    if start >= pixels.len() {
                        break;
                    }
                    let end = (start + chunk).min(pixels.len());
                    let part: Vec<V3> = pixels[start..end]
                        .iter()
                        .map(|&(x, y)| self.radiance(x, y))
                        .collect();
                    if let Ok(mut r) = results.lock() {
                        r[start..end].copy_from_slice(&part);
                    }
                    // The receiver lives until every worker is done; a failed send loses
                    // only a progress report.
                    let _ = done_tx.send(end - start);
                });
            }
            // The workers hold the only senders left: the loop ends when the last one is done.
            drop(done_tx);
            let mut done = 0usize;
            for n in done_rx {
                done += n;
                progress(done as f32 / pixels.len().max(1) as f32);
            }
        });
        progress(1.0);
        out
    }
}

fn mul(a: V3, b: V3) -> V3 {
    [a[0] * b[0], a[1] * b[1], a[2] * b[2]]
}
pub(crate) fn div(a: V3, b: V3) -> V3 {
    [a[0] / b[0], a[1] / b[1], a[2] / b[2]]
}

/// Interval where o + t d is inside the infinite cylinder of radius r around the z axis
/// through (0.5, 0.5); `None` when the line misses it.
fn cylinder_hits(o: V3, d: V3, r: f64) -> Option<(f64, f64)> {
    let q = [o[0] - 0.5, o[1] - 0.5];
    let a = d[0] * d[0] + d[1] * d[1];
    let c = q[0] * q[0] + q[1] * q[1] - r * r;
    if a == 0.0 {
        return (c <= 0.0).then_some((f64::NEG_INFINITY, f64::INFINITY));
    }
    let b = q[0] * d[0] + q[1] * d[1];
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    Some(((-b - root) / a, (-b + root) / a))
}

/// The t in [a, b] where ∫_a^t σ = target (σ ≥ 0 a cubic on [a, b]), by bisection.
fn solve_depth(a: f64, b: f64, target: f64, sig: &impl Fn(f64) -> f64) -> f64 {
    let (mut lo, mut hi) = (a, b);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if gauss2(a, mid, sig) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Gauss–Kronrod 3/7 nodes and weights on [-1, 1].
const K7: [(f64, f64, f64); 4] = [
    // (node, Kronrod weight, Gauss weight)
    (0.0, 0.450_916_538_658_474_1, 0.888_888_888_888_889),
    (0.434_243_749_346_802_6, 0.401_397_414_775_962_2, 0.0),
    (
        0.774_596_669_241_483_4,
        0.268_488_089_868_333_4,
        0.555_555_555_555_555_6,
    ),
    (0.960_491_268_708_020_3, 0.104_656_226_026_467_3, 0.0),
];

/// Adaptive Gauss–Kronrod: ∫_a^b f to absolute `tol` (the max over channels of |K7 − G3|).
fn adaptive(f: &impl Fn(f64) -> V3, a: f64, b: f64, tol: f64, depth: u32) -> V3 {
    let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
    let mut k = [0.0; 3];
    let mut g = [0.0; 3];
    for &(x, wk, wg) in &K7 {
        let nodes: &[f64] = if x == 0.0 { &[0.0] } else { &[-1.0, 1.0] };
        for s in nodes {
            let v = f(m + s * x * r);
            for i in 0..3 {
                k[i] += wk * v[i] * r;
                g[i] += wg * v[i] * r;
            }
        }
    }
    let err = (0..3).map(|i| (k[i] - g[i]).abs()).fold(0.0, f64::max);
    if err <= tol || depth >= 14 {
        return k;
    }
    add(
        adaptive(f, a, m, 0.5 * tol, depth + 1),
        adaptive(f, m, b, 0.5 * tol, depth + 1),
    )
}
