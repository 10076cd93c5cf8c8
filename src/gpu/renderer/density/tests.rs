use super::*;

const ALL: [DensityFormat; 4] = [
    DensityFormat::R8,
    DensityFormat::R16,
    DensityFormat::R16f,
    DensityFormat::F32,
];

/// Densities across [0, 1]: both ends, every r8 step's midpoint neighbourhood, tiny values.
fn samples() -> Vec<f32> {
    let mut v: Vec<f32> = (0..=20_000).map(|i| i as f32 / 20_000.0).collect();
    v.extend((0..255).map(|c| (c as f32 + 0.5) / 255.0));
    v.extend([1e-7, 3e-5, 6.2e-5, 0.999_99]);
    v
}

#[test]
fn every_format_round_trips_within_its_quantisation_step() {
    let v = samples();
    for f in ALL {
        let mut bytes = Vec::new();
        encode(f, &v, &mut bytes);
        assert_eq!(
            bytes.len() as u64,
            f.texel_bytes() * v.len() as u64,
            "{f:?}"
        );
        let back = decode(f, &bytes);
        let worst = v
            .iter()
            .zip(&back)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        // The bound holds (up to f32 rounding of the decode) and is nearly reached: it is
        // the step's half, not a loose bound.
        assert!(worst <= max_error(f) * 1.0001 + 1e-7, "{f:?}: {worst}");
        if f != DensityFormat::F32 {
            assert!(worst >= 0.9 * max_error(f), "{f:?}: {worst}");
        }
        // 0 and 1 are exact in every format (empty space stays empty, full stays full).
        assert_eq!((back[0], back[20_000]), (0.0, 1.0), "{f:?}");
    }
}

#[test]
fn unorm_codes_are_the_nearest_step() {
    let mut bytes = Vec::new();
    encode(
        DensityFormat::R8,
        &[0.5 / 255.0 - 1e-4, 0.5, 1.0],
        &mut bytes,
    );
    assert_eq!(bytes, [0, 128, 255]);
    bytes.clear();
    encode(DensityFormat::R16, &[1.0 / 65535.0, 1.0], &mut bytes);
    assert_eq!(bytes, [1, 0, 255, 255]);
    bytes.clear();
    // Half float of 0.5 is 0x3800, of 1.0 is 0x3c00 (IEEE 754 binary16).
    encode(DensityFormat::R16f, &[0.5, 1.0], &mut bytes);
    assert_eq!(bytes, [0x00, 0x38, 0x00, 0x3c]);
}

#[test]
fn values_outside_the_contract_clamp_instead_of_wrapping() {
    for f in [DensityFormat::R8, DensityFormat::R16, DensityFormat::R16f] {
        let mut bytes = Vec::new();
        encode(f, &[-0.5, 1.5, 300.0], &mut bytes);
        assert_eq!(decode(f, &bytes), vec![0.0, 1.0, 1.0], "{f:?}");
    }
}

#[test]
fn auto_is_r16_unless_only_r8_fits() {
    let auto = choose(DensityFormat::Auto, |_| true, |_| true).unwrap();
    assert_eq!(auto.format, DensityFormat::R16);
    assert!(auto.notes[0].starts_with("auto: r16"), "{:?}", auto.notes);
    let tight = choose(DensityFormat::Auto, |_| true, |f| f == DensityFormat::R8).unwrap();
    assert_eq!(tight.format, DensityFormat::R8);
    assert!(tight.notes[0].contains("does not fit"), "{:?}", tight.notes);
    // Nothing fits: auto stays r16 and the plan's limit check names the bytes.
    let none = choose(DensityFormat::Auto, |_| true, |_| false).unwrap();
    assert_eq!(none.format, DensityFormat::R16);
    // An explicit format is taken as asked, fitting or not.
    let asked = choose(DensityFormat::F32, |_| true, |_| false).unwrap();
    assert_eq!((asked.format, asked.notes.len()), (DensityFormat::F32, 0));
}

#[test]
fn unsupported_formats_fall_back_to_the_next_larger_and_say_so() {
    let no_unorm = |f| !matches!(f, DensityFormat::R8 | DensityFormat::R16);
    let auto = choose(DensityFormat::Auto, no_unorm, |_| true).unwrap();
    assert_eq!(auto.format, DensityFormat::R16f);
    assert_eq!(auto.notes.len(), 2, "{:?}", auto.notes);
    assert!(
        auto.notes[1].contains("r16 is not supported here"),
        "{:?}",
        auto.notes
    );
    let r8 = choose(DensityFormat::R8, no_unorm, |_| true).unwrap();
    assert_eq!((r8.format, r8.notes.len()), (DensityFormat::R16f, 2));
    let only_f32 = choose(DensityFormat::R16, |f| f == DensityFormat::F32, |_| true).unwrap();
    assert_eq!(only_f32.format, DensityFormat::F32);
    let explicit = choose(DensityFormat::R16f, |_| true, |_| true).unwrap();
    assert_eq!(
        (explicit.format, explicit.notes.len()),
        (DensityFormat::R16f, 0)
    );
    let err = choose(DensityFormat::R8, |_| false, |_| true).unwrap_err();
    assert!(err.to_string().contains("r8 requested"), "{err}");
}
