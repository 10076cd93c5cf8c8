//! A log-log scatter plot of error against time, drawn with the `image` crate alone (no font
//! files: labels use a built-in 3×5 pixel font). One colour per series; frontier points are
//! ringed and joined by a line.

use image::{Rgb, RgbImage};
use std::path::Path;

/// One point of a series.
pub struct Point {
    pub series: &'static str,
    pub x: f64,
    pub y: f64,
    pub frontier: bool,
}

const W: u32 = 880;
const H: u32 = 600;
const LEFT: i32 = 90;
const RIGHT: i32 = 150;
const TOP: i32 = 30;
const BOTTOM: i32 = 60;
const SERIES: [(&str, [u8; 3]); 5] = [
    ("none", [140, 140, 140]),
    ("naive", [200, 40, 40]),
    ("march", [40, 80, 200]),
    ("sweep", [30, 150, 60]),
    ("shear", [150, 60, 190]),
];

/// Draws `points` (x = GPU ms, y = RMSE, both > 0) to a PNG at `path`.
pub fn draw(points: &[Point], path: &Path) -> miga::Result<()> {
    let mut img = RgbImage::from_pixel(W, H, Rgb([255, 255, 255]));
    let pts: Vec<&Point> = points.iter().filter(|p| p.x > 0.0 && p.y > 0.0).collect();
    let range = |f: &dyn Fn(&Point) -> f64| {
        let lo = pts
            .iter()
            .map(|p| f(p).log10())
            .fold(f64::INFINITY, f64::min);
        let hi = pts
            .iter()
            .map(|p| f(p).log10())
            .fold(f64::NEG_INFINITY, f64::max);
        if lo.is_finite() && hi.is_finite() {
            (lo.floor(), hi.ceil().max(lo.floor() + 1.0))
        } else {
            (0.0, 1.0)
        }
    };
    let (x0, x1) = range(&|p| p.x);
    let (y0, y1) = range(&|p| p.y);
    let (pw, ph) = (W as i32 - LEFT - RIGHT, H as i32 - TOP - BOTTOM);
    let map = |x: f64, y: f64| -> (i32, i32) {
        let px = LEFT + ((x.log10() - x0) / (x1 - x0) * f64::from(pw)) as i32;
        let py = TOP + ph - ((y.log10() - y0) / (y1 - y0) * f64::from(ph)) as i32;
        (px, py)
    };
    let grey = Rgb([220, 220, 220]);
    let black = Rgb([0, 0, 0]);
    for d in x0 as i32..=x1 as i32 {
        let (px, _) = map(10f64.powi(d), 10f64.powf(y0));
        line(&mut img, (px, TOP), (px, TOP + ph), grey);
        text(&mut img, &decade(d), px - 10, TOP + ph + 8, black);
    }
    for d in y0 as i32..=y1 as i32 {
        let (_, py) = map(10f64.powf(x0), 10f64.powi(d));
        line(&mut img, (LEFT, py), (LEFT + pw, py), grey);
        text(&mut img, &decade(d), LEFT - 60, py - 5, black);
    }
    line(&mut img, (LEFT, TOP + ph), (LEFT + pw, TOP + ph), black);
    line(&mut img, (LEFT, TOP), (LEFT, TOP + ph), black);
    text(
        &mut img,
        "GPU MS PER FRAME",
        LEFT + pw / 2 - 50,
        H as i32 - 24,
        black,
    );
    text(&mut img, "RMSE", 10, TOP - 20, black);
    let mut frontier: Vec<(i32, i32)> = pts
        .iter()
        .filter(|p| p.frontier)
        .map(|p| map(p.x, p.y))
        .collect();
    frontier.sort();
    for w in frontier.windows(2) {
        line(&mut img, w[0], w[1], black);
    }
    for p in &pts {
        let colour = SERIES
            .iter()
            .find(|(s, _)| *s == p.series)
            .map_or([0, 0, 0], |(_, c)| *c);
        let (px, py) = map(p.x, p.y);
        square(&mut img, px, py, 4, Rgb(colour));
        if p.frontier {
            ring(&mut img, px, py, 7, black);
        }
    }
    for (i, (name, colour)) in SERIES.iter().enumerate() {
        let y = TOP + 20 + 24 * i as i32;
        square(&mut img, W as i32 - RIGHT + 30, y, 5, Rgb(*colour));
        text(
            &mut img,
            &name.to_uppercase(),
            W as i32 - RIGHT + 44,
            y - 5,
            black,
        );
    }
    let below = 24 * SERIES.len() as i32;
    ring(&mut img, W as i32 - RIGHT + 30, TOP + 20 + below, 7, black);
    text(
        &mut img,
        "FRONTIER",
        W as i32 - RIGHT + 44,
        TOP + 15 + below,
        black,
    );
    img.save(path).map_err(|e| miga::Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    })
}

fn decade(d: i32) -> String {
    match d {
        0 => "1".into(),
        1 => "10".into(),
        2 => "100".into(),
        3 => "1000".into(),
        _ => format!("1E{d}"),
    }
}

fn put(img: &mut RgbImage, x: i32, y: i32, c: Rgb<u8>) {
    if x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height() {
        img.put_pixel(x as u32, y as u32, c);
    }
}

fn line(img: &mut RgbImage, a: (i32, i32), b: (i32, i32), c: Rgb<u8>) {
    let n = (b.0 - a.0).abs().max((b.1 - a.1).abs()).max(1);
    for i in 0..=n {
        let x = a.0 + (b.0 - a.0) * i / n;
        let y = a.1 + (b.1 - a.1) * i / n;
        put(img, x, y, c);
    }
}

fn square(img: &mut RgbImage, x: i32, y: i32, r: i32, c: Rgb<u8>) {
    for dy in -r..=r {
        for dx in -r..=r {
            put(img, x + dx, y + dy, c);
        }
    }
}

fn ring(img: &mut RgbImage, x: i32, y: i32, r: i32, c: Rgb<u8>) {
    for dy in -r..=r {
        for dx in -r..=r {
            let d2 = dx * dx + dy * dy;
            if d2 <= r * r && d2 > (r - 2) * (r - 2) {
                put(img, x + dx, y + dy, c);
            }
        }
    }
}

/// 3×5 glyphs, five rows of three bits, top row first.
fn glyph(ch: char) -> u16 {
    let rows: [u8; 5] = match ch {
        '0' | 'O' => [7, 5, 5, 5, 7],
        '1' => [2, 6, 2, 2, 7],
        '2' => [7, 1, 7, 4, 7],
        '3' => [7, 1, 7, 1, 7],
        '4' => [5, 5, 7, 1, 1],
        '5' | 'S' => [7, 4, 7, 1, 7],
        '6' => [7, 4, 7, 5, 7],
        '7' => [7, 1, 1, 1, 1],
        '8' => [7, 5, 7, 5, 7],
        '9' => [7, 5, 7, 1, 7],
        '.' => [0, 0, 0, 0, 2],
        '-' => [0, 0, 7, 0, 0],
        'A' => [2, 5, 7, 5, 5],
        'C' => [7, 4, 4, 4, 7],
        'E' => [7, 4, 6, 4, 7],
        'F' => [7, 4, 6, 4, 4],
        'G' => [7, 4, 5, 5, 7],
        'H' => [5, 5, 7, 5, 5],
        'I' => [7, 2, 2, 2, 7],
        'L' => [4, 4, 4, 4, 7],
        'M' => [5, 7, 7, 5, 5],
        'N' => [6, 5, 5, 5, 5],
        'P' => [7, 5, 7, 4, 4],
        'R' => [6, 5, 6, 5, 5],
        'T' => [7, 2, 2, 2, 2],
        'U' => [5, 5, 5, 5, 7],
        'V' => [5, 5, 5, 5, 2],
        'W' => [5, 5, 7, 7, 5],
        _ => [0; 5],
    };
    rows.iter().fold(0, |acc, r| (acc << 3) | u16::from(*r))
}

fn text(img: &mut RgbImage, s: &str, x: i32, y: i32, c: Rgb<u8>) {
    const SCALE: i32 = 2;
    for (i, ch) in s.chars().enumerate() {
        let g = glyph(ch);
        for row in 0..5 {
            for col in 0..3 {
                if g >> ((4 - row) * 3 + (2 - col)) & 1 == 1 {
                    let (gx, gy) = (x + (i as i32) * 4 * SCALE + col * SCALE, y + row * SCALE);
                    square(img, gx, gy, SCALE / 2, c);
                }
            }
        }
    }
}
