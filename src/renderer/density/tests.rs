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

fn volume(data: Vec<f32>) -> Volume {
    let n = data.len();
    Volume {
        dims: [n, 1, 1],
        data,
        bbox: [0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
    }
}

#[test]
fn auto_takes_r8_only_where_it_is_lossless() {
    let binary = volume(vec![0.0, 1.0, 1.0, 0.0]);
    assert_eq!(auto_format(&binary).0, DensityFormat::R8);
    let steps = volume((0..=255).map(|c| c as f32 / 255.0).collect());
    assert_eq!(auto_format(&steps).0, DensityFormat::R8);
    let ramp = volume(vec![0.0, 0.3, 1.0, 1.0]);
    let (f, why) = auto_format(&ramp);
    assert_eq!(f, DensityFormat::R16);
    assert!(why.contains("25.00%"), "{why}");
}

#[test]
fn unsupported_formats_fall_back_to_the_next_larger_and_say_so() {
    let binary = volume(vec![0.0, 1.0]);
    let all = choose(DensityFormat::Auto, &binary, |_| true).unwrap();
    assert_eq!(all.format, DensityFormat::R8);
    assert_eq!(all.notes.len(), 1);
    let no_unorm = choose(DensityFormat::Auto, &binary, |f| {
        !matches!(f, DensityFormat::R8 | DensityFormat::R16)
    })
    .unwrap();
    assert_eq!(no_unorm.format, DensityFormat::R16f);
    assert_eq!(no_unorm.notes.len(), 3, "{:?}", no_unorm.notes);
    assert!(no_unorm.notes[1].contains("r8 is not supported"));
    let only_f32 = choose(DensityFormat::R16, &binary, |f| f == DensityFormat::F32).unwrap();
    assert_eq!(only_f32.format, DensityFormat::F32);
    let explicit = choose(DensityFormat::R16f, &binary, |_| true).unwrap();
    assert_eq!(
        (explicit.format, explicit.notes.len()),
        (DensityFormat::R16f, 0)
    );
    let err = choose(DensityFormat::R8, &binary, |_| false).unwrap_err();
    assert!(err.to_string().contains("r8 requested"), "{err}");
}
