use super::*;

#[test]
fn every_preset_is_valid_and_follows_table_1() {
    for p in &PRESETS {
        let s = p.scene();
        s.validate().unwrap_or_else(|e| panic!("{}: {e}", p.name));
        let steps = if matches!(p.name, "budin" | "esponja" | "esponja-backlit") {
            256
        } else {
            140
        };
        assert_eq!(s.render.steps, steps, "{}", p.name);
        let k = match p.name {
            "esponja" => 2.25,
            "esponja-backlit" => 5.0,
            "pan1" | "pan2" | "pan3" => BREAD_EXTINCTION,
            _ => 15.0,
        };
        assert_eq!(s.material.extinction, k, "{}", p.name);
    }
    assert_eq!(preset("pan3").unwrap().crust.shape, CrustShape::None);
    assert_eq!(
        preset("esponja").unwrap().volume.source,
        VolumeSource::Noise
    );
}

#[test]
fn presets_round_trip_through_scene_files() {
    for p in &PRESETS {
        let text = toml::to_string(&p.scene()).unwrap();
        let back = Scene::from_toml(&text, Path::new("p.toml")).unwrap();
        assert_eq!(back, p.scene(), "{}", p.name);
    }
}

#[test]
fn unknown_preset_lists_the_names() {
    let err = preset("baguette").unwrap_err().to_string();
    assert!(
        err.contains("baguette") && err.contains("\"pan2\""),
        "{err}"
    );
}

#[test]
fn a_scene_file_can_start_from_a_preset() {
    let text = "preset = \"pan2\"\n[image]\nwidth = 64\n[crust]\nthickness = 0.08\n";
    let s = Scene::from_toml(text, Path::new("s.toml")).unwrap();
    let mut expected = preset("pan2").unwrap();
    expected.image.width = 64;
    expected.crust.thickness = 0.08;
    assert_eq!(s, expected);
    let err = Scene::from_toml(
        "preset = \"pan2\"\n[image]\nwdth = 3\n",
        Path::new("s.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.starts_with("s.toml:3:1") && err.contains("wdth"),
        "{err}"
    );
    let err = Scene::from_toml("preset = \"rye\"\n", Path::new("s.toml"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("`preset`") && err.contains("rye"), "{err}");
    let err = Scene::from_toml(
        "preset = \"pan1\"\n[crust]\ndome = 0.0\n",
        Path::new("s.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("crust.dome"), "{err}");
}
