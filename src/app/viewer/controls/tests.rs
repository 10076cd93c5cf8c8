use super::*;

fn close(a: [f32; 3], b: [f32; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5)
}

#[test]
fn orbit_keeps_the_distance_and_a_zero_drag_keeps_the_camera() {
    let mut scene = Scene::default();
    let before = scene.camera.position;
    orbit(&mut scene, 0.0, 0.0, 0.0);
    assert!(close(scene.camera.position, before));
    orbit(&mut scene, 50.0, -20.0, 0.0);
    let d = |s: &Scene| {
        let c = &s.camera;
        (0..3)
            .map(|i| (c.position[i] - c.target[i]).powi(2))
            .sum::<f32>()
            .sqrt()
    };
    assert!((d(&scene) - d(&Scene::default())).abs() < 1e-5);
    orbit(&mut scene, 0.0, 0.0, 1.0);
    assert!((d(&scene) - 0.9 * d(&Scene::default())).abs() < 1e-5);
    scene.validate().unwrap();
}

#[test]
fn orbit_stops_short_of_the_pole() {
    let mut scene = Scene::default();
    orbit(&mut scene, 0.0, 1e6, 0.0);
    scene.validate().unwrap();
    assert!(scene.camera.position[1] > scene.camera.target[1]);
}

#[test]
fn light_turns_and_keys_change_settings_within_limits() {
    let initial = Scene::default();
    let mut scene = initial.clone();
    scene.light.kind = LightKind::Directional;
    let before = scene.light.direction;
    assert!(apply(&mut scene, &initial, Action::LightAzimuth(0.5)));
    assert!(!close(scene.light.direction, before));
    apply(&mut scene, &initial, Action::LightAzimuth(-0.5));
    assert!(close(scene.light.direction, before));
    for _ in 0..20 {
        apply(&mut scene, &initial, Action::Steps(true));
    }
    assert_eq!(scene.render.steps, 8192);
    assert!(!apply(&mut scene, &initial, Action::Steps(true)));
    apply(&mut scene, &initial, Action::Shadows(ShadowMode::Naive));
    apply(&mut scene, &initial, Action::CycleShadows);
    assert_eq!(scene.render.shadows, ShadowMode::None);
    for _ in 0..20 {
        apply(&mut scene, &initial, Action::LightRes(false));
    }
    assert_eq!(scene.render.light_res, 8);
    scene.validate().unwrap();
    assert!(apply(&mut scene, &initial, Action::Reset));
    assert_eq!(scene, initial);
}

#[test]
fn a_change_that_makes_the_scene_invalid_is_undone() {
    let initial = Scene::default();
    let mut scene = initial.clone();
    scene.light.kind = LightKind::Point;
    scene.render.shadows = ShadowMode::Precomputed;
    // A point light: auto is the shear; the cycle passes over the sweep.
    assert!(apply(&mut scene, &initial, Action::CycleLightMethod));
    assert_eq!(scene.render.light_method, LightMethod::March);
    assert!(apply(&mut scene, &initial, Action::CycleLightMethod));
    assert_eq!(scene.render.light_method, LightMethod::Shear);
    // The sweep is allowed with a point light while nothing is precomputed; turning
    // precomputed shadows on then would be refused, so the change is undone.
    scene.render.shadows = ShadowMode::None;
    scene.render.light_method = LightMethod::Sweep;
    scene.validate().unwrap();
    let before = scene.clone();
    assert!(!apply(&mut scene, &initial, Action::CycleShadows));
    assert_eq!(scene, before);
    scene.render.shadows = ShadowMode::Precomputed;
    scene.render.light_method = LightMethod::Auto;
    // A directional light: auto is the shear, and the cycle goes on from there.
    scene.light.kind = LightKind::Directional;
    assert!(apply(&mut scene, &initial, Action::CycleLightMethod));
    assert_eq!(scene.render.light_method, LightMethod::March);
    assert!(apply(&mut scene, &initial, Action::CycleLightMethod));
    assert_eq!(scene.render.light_method, LightMethod::Sweep);
    assert!(apply(&mut scene, &initial, Action::CycleLightMethod));
    assert_eq!(scene.render.light_method, LightMethod::Shear);
    assert!(apply(&mut scene, &initial, Action::ToggleSkipping));
}

#[test]
fn no_light_ignores_light_keys() {
    let initial = Scene::default();
    let mut scene = initial.clone();
    scene.light.kind = LightKind::None;
    let snapshot = scene.clone();
    assert!(!apply(&mut scene, &snapshot, Action::LightElevation(0.3)));
}

#[test]
fn every_listed_key_is_bound() {
    let actions: Vec<_> = BOUND_KEYS.iter().filter_map(|&k| key_action(k)).collect();
    assert_eq!(actions.len(), BOUND_KEYS.len());
    assert_eq!(key_action(KeyCode::KeyZ), None);
}

#[test]
fn scripts_parse_and_bad_events_name_the_flag() {
    let events = parse_script("key=Tab; drag=40,-10  zoom=2 resize=200x150").unwrap();
    assert_eq!(
        events,
        vec![
            ScriptEvent::Key(KeyCode::Tab),
            ScriptEvent::Drag(40.0, -10.0),
            ScriptEvent::Zoom(2.0),
            ScriptEvent::Resize(200, 150),
        ]
    );
    for bad in [
        "key=KeyZ",
        "drag=1",
        "zoom=inf",
        "resize=0x10",
        "jump=1",
        "key",
    ] {
        let e = parse_script(bad).unwrap_err().to_string();
        assert!(e.contains("--script"), "{bad}: {e}");
    }
}
