//! miga against the Mitsuba 3 goldens of tests/fixtures/mitsuba (docs/mitsuba.md): today's
//! single scattering within the goldens' noise, the goldens' scenes consistent with the
//! Mitsuba parameters they were rendered with, and the comparison able to tell a wrong image.
//! The GPU tests render through `common::gpu` (validation on, zero errors asserted).

mod common;

use common::mitsuba::{
    assert_within, compare, fixtures_dir, golden, manifest, render_box_filtered, scene_and_volume,
    Bounds, Comparison,
};

/// Each golden pixel is the average over its area (Mitsuba's box filter); miga averages
/// SUPERSAMPLE² pixel centres per pixel (beyond 6 the figures stop changing: docs/mitsuba.md).
const SUPERSAMPLE: u32 = 6;

fn check_single(name: &str) -> (Comparison, Vec<f32>) {
    let g = golden(name);
    let (scene, volume) = scene_and_volume(&g);
    let img = render_box_filtered(&scene, &volume, SUPERSAMPLE);
    let c = compare(&g, &img);
    eprintln!("{}", c.row());
    assert_within(&c, &Bounds::single());

    // The same image 3% too bright, or mirrored left to right, is refused: the bounds are
    // tight enough to see a wrong light or a wrong camera.
    let brighter: Vec<f32> = img.iter().map(|v| v * 1.03).collect();
    let b = compare(&g, &brighter);
    assert!(b.bias.abs() > Bounds::single().max_bias(&b), "{}", b.row());
    let w = g.width as usize;
    let mirrored: Vec<f32> = (0..img.len())
        .map(|i| {
            let (p, ch) = (i / 3, i % 3);
            let (y, x) = (p / w, p % w);
            img[3 * (y * w + (w - 1 - x)) + ch]
        })
        .collect();
    let m = compare(&g, &mirrored);
    assert!(m.rmse > Bounds::single().max_rmse(&m), "{}", m.row());
    (c, img)
}

/// Also: issue #15's bounds for multiple scattering refuse today's single scattering
/// against all orders (max_depth −1, the same scene otherwise), which is ~2.5× brighter.
#[test]
fn single_scattering_matches_mitsuba_max_depth_2_at_k15() {
    let (_, img) = check_single("single_g0");
    let multi = golden("multi_g0");
    let c = compare(&multi, &img);
    eprintln!("{} (today's single scattering)", c.row());
    assert!(c.bias < -Bounds::multiple().max_bias(&c), "{}", c.row());
}

#[test]
fn single_scattering_matches_mitsuba_max_depth_2_at_k6() {
    check_single("single_k6_g0");
}

/// A golden compared with itself has no bias and no error; with itself plus twice its own
/// noise in every pixel its RMSE is twice the noise RMSE (the figures mean what they say).
#[test]
fn comparison_figures_follow_their_definitions() {
    let g = golden("single_g0");
    let same = compare(&g, &g.mean);
    assert_eq!(same.bias, 0.0);
    assert_eq!(same.rmse, 0.0);
    assert!(same.noise_rmse > 0.0);
    let shifted: Vec<f32> = g
        .mean
        .iter()
        .zip(&g.stderr)
        .map(|(m, e)| m + 2.0 * e)
        .collect();
    let c = compare(&g, &shifted);
    assert!((c.rmse_ratio() - 2.0).abs() < 1e-3, "{}", c.row());
    let sum_e: f64 = g.stderr.iter().map(|&e| f64::from(e)).sum();
    let sum_g: f64 = g.mean.iter().map(|&v| f64::from(v)).sum();
    assert!((c.bias - 2.0 * sum_e / sum_g).abs() < 1e-4, "{}", c.row());
}

fn toml_at<'a>(t: &'a toml::Value, key: &str) -> Option<&'a toml::Value> {
    key.split('.').try_fold(t, |v, k| v.get(k))
}

fn f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn toml_f64s(v: Option<&toml::Value>) -> Vec<f64> {
    v.and_then(|v| v.as_array())
        .expect("an array")
        .iter()
        .map(|x| x.as_float().unwrap())
        .collect()
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 1e-6 * x.abs().max(1.0))
}

/// Every golden's miga scene says what its Mitsuba render did (issue #15's mapping): k =
/// scale, crumb colour · diffuse = albedo, phase_g = g, the sun's direction with irradiance
/// 4π · intensity · colour, the sky's radiance, max_depth 2 for single scattering and −1 for
/// multiple; and its noise figures are those of its stderr image. Read as plain TOML: the
/// scenes use issue #15's keys before miga knows them.
#[test]
fn golden_scenes_match_the_mitsuba_parameters() {
    let m = manifest();
    let goldens = m["goldens"].as_array().expect("goldens");
    assert!(
        goldens.len() >= 9,
        "the goldens of issue #15 are all listed"
    );
    for e in goldens {
        let name = e["name"].as_str().unwrap();
        let text =
            std::fs::read_to_string(fixtures_dir().join(e["scene"].as_str().unwrap())).unwrap();
        let t: toml::Value = toml::from_str(&text).unwrap();
        let get = |k: &str| toml_at(&t, k).and_then(|v| v.as_float());
        let mts = &e["mitsuba"];
        assert_eq!(get("material.extinction"), mts["scale"].as_f64(), "{name}");
        let diffuse = get("material.diffuse").unwrap();
        let albedo: Vec<f64> = toml_f64s(toml_at(&t, "material.crumb_color"))
            .iter()
            .map(|c| c * diffuse)
            .collect();
        assert!(close(&albedo, &f64s(&mts["albedo"])), "{name}: albedo");
        assert_eq!(get("material.ambient"), Some(0.0), "{name}");
        assert_eq!(get("material.specular"), Some(0.0), "{name}");
        assert_eq!(
            get("material.phase_g").unwrap_or(0.0),
            mts["g"].as_f64().unwrap(),
            "{name}"
        );
        assert_eq!(
            toml_at(&t, "crust.shape").and_then(|v| v.as_str()),
            Some("none"),
            "{name}"
        );
        let scattering = toml_at(&t, "render.scattering").and_then(|v| v.as_str());
        let depth = mts["max_depth"].as_i64().unwrap();
        match depth {
            2 => assert_ne!(scattering, Some("multiple"), "{name}"),
            -1 => assert_eq!(scattering, Some("multiple"), "{name}"),
            d => panic!("{name}: max_depth {d}"),
        }
        let emitters = mts["emitters"].as_array().unwrap();
        let sun = emitters.iter().find(|x| x["type"] == "directional");
        let kind = toml_at(&t, "light.kind").and_then(|v| v.as_str());
        match sun {
            Some(sun) => {
                assert_eq!(kind, Some("directional"), "{name}");
                let dir = toml_f64s(toml_at(&t, "light.direction"));
                assert!(close(&dir, &f64s(&sun["direction"])), "{name}: direction");
                let i = get("light.intensity").unwrap();
                let irr: Vec<f64> = toml_f64s(toml_at(&t, "light.color"))
                    .iter()
                    .map(|c| 4.0 * std::f64::consts::PI * i * c)
                    .collect();
                assert!(close(&irr, &f64s(&sun["irradiance"])), "{name}: irradiance");
            }
            None => assert_eq!(kind, Some("none"), "{name}"),
        }
        match emitters.iter().find(|x| x["type"] == "constant") {
            Some(sky) => {
                let r = toml_f64s(toml_at(&t, "sky.radiance"));
                assert!(close(&r, &f64s(&sky["radiance"])), "{name}: sky radiance");
            }
            None => assert!(toml_at(&t, "sky").is_none(), "{name}"),
        }
        // The noise figures of the manifest are those of the committed stderr image.
        let g = golden(name);
        let n = g.stderr.len() as f64;
        let rms = (g.stderr.iter().map(|&e| f64::from(e).powi(2)).sum::<f64>() / n).sqrt();
        let listed = e["noise_rms"].as_f64().unwrap();
        assert!(
            (rms - listed).abs() <= 1e-4 * listed,
            "{name}: noise {rms} vs {listed}"
        );
        let mean = g.mean.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
        let listed = e["mean"].as_f64().unwrap();
        assert!(
            (mean - listed).abs() <= 1e-4 * listed,
            "{name}: mean {mean} vs {listed}"
        );
    }
}
