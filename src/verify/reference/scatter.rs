//! Light inside the crumb as the reference computes it, written apart from the shaders: the
//! Henyey–Greenstein phase function, the spherical Fibonacci directions, and the occlusion
//! and multiple-scattering grids of docs/light-methods.md in f64, with exact optical depths
//! (the GPU marches with the shadow step) and the exact transmittance to the light at every
//! quadrature node (the GPU reads its light volume). The grids are the method's own
//! discretisation (`render.occlusion_res`, `occlusion_dirs`, `scatter_res`, `scatter_dirs`, `scatter_orders`),
//! so the reference of a physically lit scene depends on those keys; between grid nodes
//! both sides interpolate trilinearly with clamp to edge.

use super::grid::Grid;
use super::{add, dot, scale, Model, V3};

/// Henyey–Greenstein phase function per steradian, for μ the cosine between the directions
/// light travels before and after scattering (g > 0 forward, Mitsuba's `hg`).
pub fn phase_hg(mu: f64, g: f64) -> f64 {
    let d = 1.0 + g * g - 2.0 * g * mu;
    (1.0 - g * g) / (4.0 * std::f64::consts::PI * d * d.sqrt())
}

/// Direction j of n on the spherical Fibonacci lattice (equal solid angle each).
pub fn fibonacci(j: u32, n: u32) -> V3 {
    let z = 1.0 - (2.0 * f64::from(j) + 1.0) / f64::from(n);
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = f64::from(j) * std::f64::consts::PI * (3.0 - 5f64.sqrt());
    [r * phi.cos(), r * phi.sin(), z]
}

/// Direction j of the multiple-scattering grid's n (shaders/common/phase.glsl's
/// `scatter_dir`): the Fibonacci set, turned so that direction n/2 points along `light`
/// (towards a directional light, with g ≠ 0), or unturned.
pub fn scatter_dir(j: u32, n: u32, light: Option<V3>) -> V3 {
    let w = fibonacci(j, n);
    let Some(b) = light else {
        return w;
    };
    let a = fibonacci(n / 2, n);
    let c = dot(a, b);
    let cross = super::cross;
    if c < -0.9999 {
        // Half a turn about an axis across a.
        let e = if a[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let u = super::norm(cross(a, e));
        return add(scale(u, 2.0 * dot(u, w)), scale(w, -1.0));
    }
    // Rodrigues' rotation taking a onto b.
    let v = cross(a, b);
    add(
        add(w, cross(v, w)),
        scale(cross(v, cross(v, w)), 1.0 / (1.0 + c)),
    )
}

/// Geometric tail's floor on 1 − f: at most 20× the last explicit order.
const MIN_ESCAPE: f64 = 0.05;

/// 3-point Gauss–Legendre nodes and weights on [-1, 1].
const GL3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 0.555_555_555_555_555_6),
    (0.0, 0.888_888_888_888_889),
    (0.774_596_669_241_483_4, 0.555_555_555_555_555_6),
];

/// A scalar or RGB field on the centres of an n³ grid over the unit cube.
pub(super) struct Field {
    n: usize,
    channels: Vec<Vec<f32>>,
}

impl Field {
    /// Trilinear value at volume point p, clamped to the edge texels.
    pub(super) fn at(&self, p: V3) -> V3 {
        let mut out = [0.0; 3];
        for (c, data) in self.channels.iter().enumerate() {
            out[c] = Grid {
                n: [self.n; 3],
                data,
            }
            .density(p);
        }
        if self.channels.len() == 1 {
            out = [out[0]; 3];
        }
        out
    }

    /// The field of `f` at every node, on all cores.
    fn fill(n: usize, channels: usize, f: &(impl Fn(V3) -> V3 + Sync)) -> Field {
        let values = Self::nodes(n, &|p| f(p));
        Self::from_values(n, channels, values.iter())
    }

    /// The K three-channel fields of `f` at every node, on all cores.
    fn fill_set<const K: usize>(n: usize, f: &(impl Fn(V3) -> [V3; K] + Sync)) -> [Field; K] {
        let values = Self::nodes(n, &|p| f(p).to_vec());
        std::array::from_fn(|k| Self::from_values(n, 3, values.iter().map(|v| &v[k])))
    }

    fn from_values<'a>(
        n: usize,
        channels: usize,
        values: impl Iterator<Item = &'a V3> + Clone,
    ) -> Field {
        let channels = (0..channels)
            .map(|c| values.clone().map(|v| v[c] as f32).collect())
            .collect();
        Field { n, channels }
    }

    /// `f` at every node of the n³ grid, on all cores.
    fn nodes<T: Default + Clone + Send>(n: usize, f: &(impl Fn(V3) -> T + Sync)) -> Vec<T> {
        let mut values = vec![T::default(); n * n * n];
        let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
        let rows = n * n;
        let chunk = rows.div_ceil(threads).max(1) * n;
        std::thread::scope(|s| {
            for (c, part) in values.chunks_mut(chunk).enumerate() {
                s.spawn(move || {
                    for (i, v) in part.iter_mut().enumerate() {
                        let idx = c * chunk + i;
                        let (x, y, z) = (idx % n, (idx / n) % n, idx / (n * n));
                        let p = [x, y, z].map(|k| (k as f64 + 0.5) / n as f64);
                        *v = f(p);
                    }
                });
            }
        });
        values
    }
}

/// The occlusion field (with a sky) and the multiple-scattering fields (with
/// `scattering = "multiple"`) of one model.
pub(super) struct Scatter {
    pub occlusion: Option<Field>,
    pub multiple: Option<Multiple>,
}

/// In-scattered radiance of all orders ≥ 2 and the angular moments of its channels' mean:
/// the first, and the quadrupole (1/n) Σ_j (ω_j ω_jᵀ − I/3) L̄_j as its diagonal and its
/// xy, xz, yz entries.
pub(super) struct Multiple {
    pub radiance: Field,
    pub moment: Field,
    pub quad_diag: Field,
    pub quad_off: Field,
}

/// The phase weight of the march's last event (shaders/common/phase.glsl's `p1_gain` and
/// `p2_gain`): radiance `psi` whose channels' mean has first moment `m` and quadrupole
/// (`diag`, `off`), scattered on in travel direction −w, by the first two of HG's Legendre
/// terms, or with `quad` the first three: 1 + (3g m·w + (15/2) g² wᵀQw) / ψ̄, never below 0.
pub(super) fn last_event_gain(psi: V3, m: V3, quad: Option<(V3, V3)>, w: V3, g: f64) -> f64 {
    let mean = (psi[0] + psi[1] + psi[2]) / 3.0;
    if mean <= 1e-20 {
        return 1.0;
    }
    let l2 = quad.map_or(0.0, |(d, o)| {
        let wqw = d[0] * w[0] * w[0] + d[1] * w[1] * w[1] + d[2] * w[2] * w[2];
        wqw + 2.0 * (o[0] * w[0] * w[1] + o[1] * w[0] * w[2] + o[2] * w[1] * w[2])
    });
    (1.0 + (3.0 * g * super::dot(m, w) + 7.5 * g * g * l2) / mean).max(0.0)
}

/// What one order brought to a node: its radiance, the transfer f, and the first and
/// second angular moments of the channels' mean, (1/n) Σ_j ω_j L̄_j and (1/n) Σ_j ω_j ω_jᵀ
/// L̄_j (diagonal; xy, xz, yz).
struct Brought {
    psi: V3,
    f: V3,
    first: V3,
    diag: V3,
    off: V3,
}

/// What the grids need from the scene.
pub(super) struct ScatterCfg {
    pub sky: V3,
    pub multiple: bool,
    pub occlusion_res: usize,
    pub occlusion_dirs: u32,
    pub res: usize,
    pub dirs: u32,
    pub orders: u32,
    /// Henyey–Greenstein g: with g ≠ 0 the orders carry their first moments (P1).
    pub g: f64,
}

impl Model<'_> {
    /// Unit world direction → (volume-space direction per world length, the ray's end).
    fn ray_span(&self, p: V3, w: V3) -> Option<(V3, f64, f64)> {
        let d = super::div(w, self.vol_size);
        let (a, b) = self.interval(p, d)?;
        let a = a.max(0.0);
        (b > a).then_some((d, a, b))
    }

    /// Mean transmittance from p to the outside over the Fibonacci directions.
    fn visibility(&self, p: V3, dirs: u32) -> f64 {
        let sum: f64 = (0..dirs)
            .map(|j| match self.ray_span(p, fibonacci(j, dirs)) {
                Some((d, a, b)) => (-self.optical_depth(p, d, a, b)).exp(),
                None => 1.0,
            })
            .sum();
        sum / f64::from(dirs)
    }

    /// One order of propagation at x: (1/n) Σ_j ∫ T σ a · source ds, the transfer
    /// (1/n) Σ_j ∫ T σ a ds, per channel, and the moments of the channels' mean L̄_j that
    /// direction j brought ([`Brought`]), over the directions [`scatter_dir`] turns towards
    /// `turn`. `source(y, ω_j)` is what y sends towards x (travel −ω_j).
    fn propagate(
        &self,
        x: V3,
        (dirs, turn): (u32, Option<V3>),
        source: &dyn Fn(V3, V3) -> V3,
    ) -> Brought {
        let (mut psi, mut f, mut moment) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        let (mut diag, mut off) = ([0.0; 3], [0.0; 3]);
        for j in 0..dirs {
            let wj = scatter_dir(j, dirs, turn);
            let Some((d, a, b)) = self.ray_span(x, wj) else {
                continue;
            };
            let before = psi;
            let ts = self.pieces(x, d, a, b, false, true);
            let mut tau = 0.0;
            for w in ts.windows(2) {
                let (pa, pb) = (w[0], w[1]);
                let sig = |t: f64| self.sigma(add(x, scale(d, t))).0;
                let (m, r) = (0.5 * (pa + pb), 0.5 * (pb - pa));
                for (node, weight) in GL3 {
                    let t = m + node * r;
                    let p = add(x, scale(d, t));
                    let (s, sample) = self.sigma(p);
                    if s <= 0.0 {
                        continue;
                    }
                    let tr = (-(tau + super::gauss2(pa, t, sig))).exp();
                    let alb = scale(self.material.albedo(sample.browning), self.diffuse);
                    let src = source(p, wj);
                    for c in 0..3 {
                        let k = weight * r * tr * s * alb[c];
                        psi[c] += k * src[c];
                        f[c] += k;
                    }
                }
                tau += super::gauss2(pa, pb, sig);
                if tau > 40.0 {
                    break;
                }
            }
            let brought = (0..3).map(|c| psi[c] - before[c]).sum::<f64>() / 3.0;
            moment = add(moment, scale(wj, brought));
            diag = add(diag, std::array::from_fn(|c| wj[c] * wj[c] * brought));
            off = add(
                off,
                scale([wj[0] * wj[1], wj[0] * wj[2], wj[1] * wj[2]], brought),
            );
        }
        let n = f64::from(dirs);
        Brought {
            psi: psi.map(|v| v / n),
            f: f.map(|v| v / n),
            first: moment.map(|v| v / n),
            diag: diag.map(|v| v / n),
            off: off.map(|v| v / n),
        }
    }

    /// Builds the grids `cfg` asks for.
    pub(super) fn build_scatter(&self, cfg: &ScatterCfg) -> Scatter {
        let sky_on = cfg.sky.iter().any(|&c| c > 0.0);
        let occlusion = sky_on.then(|| {
            Field::fill(cfg.occlusion_res, 1, &|p| {
                [self.visibility(p, cfg.occlusion_dirs); 3]
            })
        });
        let g = cfg.g;
        let multiple = cfg.multiple.then(|| {
            let first = |p: V3, w: V3| {
                let sun = match self.light {
                    super::RefLight::None => [0.0; 3],
                    _ => {
                        // The sun's light, travelling −l, scattered at p towards −w
                        // (isotropic, exactly 1, with g = 0).
                        let phase = if g != 0.0 {
                            4.0 * std::f64::consts::PI * phase_hg(dot(w, self.toward_light(p).0), g)
                        } else {
                            1.0
                        };
                        scale(self.light_rgb, (-self.tau_to_light(p)).exp() * phase)
                    }
                };
                let sky = match &occlusion {
                    Some(v) => std::array::from_fn(|c| v.at(p)[c] * cfg.sky[c]),
                    None => [0.0; 3],
                };
                add(sun, sky)
            };
            // The directions, turned towards a directional light when its phase is HG's.
            let turn = match self.light {
                super::RefLight::Directional(l) if g != 0.0 => Some(l),
                _ => None,
            };
            let set = (cfg.dirs, turn);
            // The transfer f does not depend on the source: one field serves every order.
            let transfer = Field::fill(cfg.res, 3, &|p| self.propagate(p, set, &|_, _| [0.0; 3]).f);
            // An order's radiance, its moment and its quadrupole (diagonal, off-diagonal),
            // from what each y sends towards x.
            let stage = |source: &(dyn Fn(V3, V3) -> V3 + Sync)| {
                Field::fill_set(cfg.res, &|p| {
                    let b = self.propagate(p, set, source);
                    let third = (b.psi[0] + b.psi[1] + b.psi[2]) / 9.0;
                    [b.psi, b.first, b.diag.map(|v| v - third), b.off]
                })
            };
            let mut order = stage(&first);
            let mut sum = Field::fill_set(cfg.res, &|p| order.each_ref().map(|o| o.at(p)));
            for _ in 3..=cfg.orders {
                let prev = &order;
                let next = stage(&|y, w| {
                    let psi = prev[0].at(y);
                    let gain = if g != 0.0 {
                        last_event_gain(psi, prev[1].at(y), None, w, g)
                    } else {
                        1.0
                    };
                    scale(psi, gain)
                });
                sum = Field::fill_set(cfg.res, &|p| {
                    std::array::from_fn(|k| add(sum[k].at(p), next[k].at(p)))
                });
                order = next;
            }
            // The geometric tail after the last explicit order: Ψ_K f / (1 − f), and for the
            // moments the channels' mean of f / (1 − f).
            let tail = |p: V3| -> V3 {
                let f = transfer.at(p);
                std::array::from_fn(|c| f[c] / (1.0 - f[c]).max(MIN_ESCAPE))
            };
            let [radiance, moment, quad_diag, quad_off] = Field::fill_set(cfg.res, &|p| {
                let t = tail(p);
                let mean = (t[0] + t[1] + t[2]) / 3.0;
                std::array::from_fn(|k| {
                    let (o, s) = (order[k].at(p), sum[k].at(p));
                    if k == 0 {
                        std::array::from_fn(|c| s[c] + o[c] * t[c])
                    } else {
                        add(s, scale(o, mean))
                    }
                })
            });
            Multiple {
                radiance,
                moment,
                quad_diag,
                quad_off,
            }
        });
        Scatter {
            occlusion,
            multiple,
        }
    }
}

#[cfg(test)]
mod tests;
