//! Colour conversions between linear sRGB, CIE L*a*b* (D65) and OKLab, and the browning
//! gradient from crumb to crust colour interpolated in a perceptual space. Plain Rust, no
//! Vulkan: the gradient is tabulated here and uploaded as linear RGB.

use serde::{Deserialize, Serialize};

/// Entries of the tabulated gradient the shader interpolates between.
pub const GRADIENT_LEN: usize = 16;

/// Space in which the crumb → crust gradient is interpolated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GradientSpace {
    /// CIE L*a*b* with the D65 white point (what the paper's authors used).
    Lab,
    /// Björn Ottosson's OKLab.
    Oklab,
    /// Straight mix of linear RGB (darkens too early).
    Rgb,
}

impl GradientSpace {
    /// The name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            GradientSpace::Lab => "lab",
            GradientSpace::Oklab => "oklab",
            GradientSpace::Rgb => "rgb",
        }
    }
}

/// D65 reference white in XYZ (Y = 1).
const WHITE: [f64; 3] = [0.950_47, 1.0, 1.088_83];

/// Linear sRGB → CIE XYZ (D65).
pub fn linear_to_xyz(c: [f64; 3]) -> [f64; 3] {
    let [r, g, b] = c;
    [
        0.412_456_4 * r + 0.357_576_1 * g + 0.180_437_5 * b,
        0.212_672_9 * r + 0.715_152_2 * g + 0.072_175_0 * b,
        0.019_333_9 * r + 0.119_192_0 * g + 0.950_304_1 * b,
    ]
}

/// CIE XYZ (D65) → linear sRGB.
pub fn xyz_to_linear(c: [f64; 3]) -> [f64; 3] {
    let [x, y, z] = c;
    [
        3.240_454_2 * x - 1.537_138_5 * y - 0.498_531_4 * z,
        -0.969_266_0 * x + 1.876_010_8 * y + 0.041_556_0 * z,
        0.055_643_4 * x - 0.204_025_9 * y + 1.057_225_2 * z,
    ]
}

const EPS: f64 = 216.0 / 24389.0;
const KAPPA: f64 = 24389.0 / 27.0;

/// Linear sRGB → CIE L*a*b* (L in [0, 100]).
pub fn linear_to_lab(c: [f64; 3]) -> [f64; 3] {
    let xyz = linear_to_xyz(c);
    let f = |t: f64| {
        if t > EPS {
            t.cbrt()
        } else {
            (KAPPA * t + 16.0) / 116.0
        }
    };
    let [fx, fy, fz] = [0, 1, 2].map(|i| f(xyz[i] / WHITE[i]));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// CIE L*a*b* → linear sRGB (out-of-gamut values are not clamped).
pub fn lab_to_linear(lab: [f64; 3]) -> [f64; 3] {
    let fy = (lab[0] + 16.0) / 116.0;
    let fx = fy + lab[1] / 500.0;
    let fz = fy - lab[2] / 200.0;
    let inv = |f: f64| {
        let c = f * f * f;
        if c > EPS {
            c
        } else {
            (116.0 * f - 16.0) / KAPPA
        }
    };
    let y = if lab[0] > KAPPA * EPS {
        fy * fy * fy
    } else {
        lab[0] / KAPPA
    };
    xyz_to_linear([inv(fx) * WHITE[0], y, inv(fz) * WHITE[2]])
}

/// Linear sRGB → OKLab.
pub fn linear_to_oklab(c: [f64; 3]) -> [f64; 3] {
    let [r, g, b] = c;
    let l = (0.412_221_470_8 * r + 0.536_332_536_3 * g + 0.051_445_992_9 * b).cbrt();
    let m = (0.211_903_498_2 * r + 0.680_699_545_1 * g + 0.107_396_956_6 * b).cbrt();
    let s = (0.088_302_461_9 * r + 0.281_718_837_6 * g + 0.629_978_700_5 * b).cbrt();
    [
        0.210_454_255_3 * l + 0.793_617_785_0 * m - 0.004_072_046_8 * s,
        1.977_998_495_1 * l - 2.428_592_205_0 * m + 0.450_593_709_9 * s,
        0.025_904_037_1 * l + 0.782_771_766_2 * m - 0.808_675_766_0 * s,
    ]
}

/// OKLab → linear sRGB.
pub fn oklab_to_linear(c: [f64; 3]) -> [f64; 3] {
    let [l, a, b] = c;
    let l_ = (l + 0.396_337_777_4 * a + 0.215_803_757_3 * b).powi(3);
    let m_ = (l - 0.105_561_345_8 * a - 0.063_854_172_8 * b).powi(3);
    let s_ = (l - 0.089_484_177_5 * a - 1.291_485_548_0 * b).powi(3);
    [
        4.076_741_662_1 * l_ - 3.307_711_591_3 * m_ + 0.230_969_929_2 * s_,
        -1.268_438_004_6 * l_ + 2.609_757_401_1 * m_ - 0.341_319_396_5 * s_,
        -0.004_196_086_3 * l_ - 0.703_418_614_7 * m_ + 1.707_614_701_0 * s_,
    ]
}

/// sRGB transfer function: encoded [0, 1] → linear.
pub fn srgb_to_linear(v: f64) -> f64 {
    if v <= 0.040_45 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear → sRGB-encoded [0, 1].
pub fn linear_to_srgb(v: f64) -> f64 {
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// The colour a fraction `t` of the way from `from` to `to` (both linear RGB) in `space`,
/// as linear RGB clamped to [0, 1].
pub fn mix(from: [f32; 3], to: [f32; 3], t: f64, space: GradientSpace) -> [f32; 3] {
    let a = from.map(f64::from);
    let b = to.map(f64::from);
    let lerp = |x: [f64; 3], y: [f64; 3]| -> [f64; 3] {
        std::array::from_fn(|i| x[i] + t * (y[i] - x[i]))
    };
    let out = match space {
        GradientSpace::Rgb => lerp(a, b),
        GradientSpace::Lab => lab_to_linear(lerp(linear_to_lab(a), linear_to_lab(b))),
        GradientSpace::Oklab => oklab_to_linear(lerp(linear_to_oklab(a), linear_to_oklab(b))),
    };
    out.map(|c| c.clamp(0.0, 1.0) as f32)
}

/// [`GRADIENT_LEN`] linear-RGB colours evenly spaced from `from` (entry 0) to `to` (last).
pub fn gradient(from: [f32; 3], to: [f32; 3], space: GradientSpace) -> [[f32; 3]; GRADIENT_LEN] {
    std::array::from_fn(|i| {
        let t = i as f64 / (GRADIENT_LEN - 1) as f64;
        if i == 0 {
            from
        } else if i == GRADIENT_LEN - 1 {
            to
        } else {
            mix(from, to, t, space)
        }
    })
}

#[cfg(test)]
mod tests;
