//! Range checks behind `Scene::validate`: each error names the key, the value and the range.

use crate::error::{Error, Result};

pub(super) fn range_u32(key: &str, v: u32, lo: u32, hi: u32) -> Result<()> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            v,
            &format!("an integer in [{lo}, {hi}]"),
        ))
    }
}

pub(super) fn range_f32(key: &str, v: f32, lo: f32, hi: f32) -> Result<()> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(Error::invalid(key, v, &format!("a number in [{lo}, {hi}]")))
    }
}

pub(super) fn color(key: &str, c: [f32; 3], hi: f32) -> Result<()> {
    if c.iter().all(|x| x.is_finite() && (0.0..=hi).contains(x)) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            fmt3(c),
            &format!("three numbers in [0, {hi}]"),
        ))
    }
}

pub(super) fn finite3(key: &str, v: [f32; 3]) -> Result<()> {
    if v.iter().all(|x| x.is_finite() && x.abs() <= 1e6) {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            fmt3(v),
            "three finite numbers in [-1e6, 1e6]",
        ))
    }
}

pub(super) fn nonzero3(key: &str, v: [f32; 3]) -> Result<()> {
    finite3(key, v)?;
    if length(v) > 1e-12 {
        Ok(())
    } else {
        Err(Error::invalid(key, fmt3(v), "a non-zero vector"))
    }
}

pub(super) fn fmt3(v: [f32; 3]) -> String {
    format!("[{}, {}, {}]", v[0], v[1], v[2])
}

pub(super) fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(super) fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(super) fn length(a: [f32; 3]) -> f32 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}
