use super::*;

#[test]
fn srgb_curve_hits_known_points() {
    assert_eq!(linear_to_srgb(0.0), 0.0);
    assert!((linear_to_srgb(1.0) - 1.0).abs() < 1e-6);
    assert!((linear_to_srgb(0.18) - 0.4613).abs() < 1e-3);
    assert_eq!(linear_to_srgb(f32::NAN), 0.0);
    assert_eq!(linear_to_srgb(7.0), linear_to_srgb(1.0));
}

#[test]
fn png_and_exr_round_trip_through_the_image_crate() {
    let rgba = vec![0.25, 0.5, 1.0, 1.0, 0.0, 0.0, 0.0, 0.5];
    let frame = Pixels {
        width: 2,
        height: 1,
        rgba: &rgba,
    };
    let png = image::load_from_memory(&png_bytes(frame, Path::new("a.png")).unwrap()).unwrap();
    assert_eq!(png.to_rgb8().get_pixel(0, 0).0, [137, 188, 255]);
    let exr = image::load_from_memory(&exr_bytes(frame, Path::new("a.exr")).unwrap()).unwrap();
    assert_eq!(exr.to_rgba32f().into_raw(), rgba);
}
