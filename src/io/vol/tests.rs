use super::*;

#[test]
fn check_writable_refuses_missing_directories_and_directories_and_leaves_nothing() {
    let dir = std::env::temp_dir().join(format!("miga-writable-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ok = dir.join("out.png");
    check_writable(&[("-o", &ok)]).unwrap();
    assert!(!ok.exists());
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "no probe left behind"
    );
    let missing = dir.join("absent").join("out.png");
    let err = check_writable(&[("-o", &ok), ("--exr", &missing)]).unwrap_err();
    assert_eq!(err.exit_code(), 2);
    let err = err.to_string();
    assert!(err.contains("--exr") && err.contains("absent"), "{err}");
    assert!(err.contains("does not exist"), "{err}");
    let err = check_writable(&[("--trace", &dir)])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("--trace") && err.contains("is a directory"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A rename that fails part way leaves every target as it was: an existing file keeps its
/// old bytes, an absent one stays absent, and no temporary or backup is left.
#[test]
fn a_failed_rename_rolls_every_target_back() {
    let dir = std::env::temp_dir().join(format!("miga-atomic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b, c) = (dir.join("a.png"), dir.join("b.exr"), dir.join("c.json"));
    std::fs::write(&a, b"old a").unwrap();
    std::fs::write(&c, b"old c").unwrap();
    // Fail the rename that would put c's new file in place, after a and b were placed.
    let fail_c = |from: &Path, to: &Path| {
        if to == c.as_path() && from.to_string_lossy().contains(".tmp") {
            Err(std::io::Error::other("injected"))
        } else {
            std::fs::rename(from, to)
        }
    };
    let files: [(&Path, &[u8]); 3] = [(&a, b"new a"), (&b, b"new b"), (&c, b"new c")];
    let err = write_all_atomic_with(&files, &fail_c).unwrap_err();
    assert!(err.to_string().contains("injected"), "{err}");
    assert_eq!(std::fs::read(&a).unwrap(), b"old a");
    assert!(!b.exists());
    assert_eq!(std::fs::read(&c).unwrap(), b"old c");
    let mut left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    left.sort();
    assert_eq!(left, ["a.png", "c.json"]);
    // Without a failure every target takes its new bytes and the backups go.
    write_all_atomic(&files).unwrap();
    assert_eq!(std::fs::read(&c).unwrap(), b"new c");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 3);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn round_trip_keeps_every_byte() {
    let mut v = Volume::filled([3, 2, 4], 0.25);
    v.data[5] = 1.0;
    v.bbox = [-1.0, 0.0, 2.0, 1.0, 3.0, 4.5];
    let bytes = v.to_bytes();
    assert_eq!(bytes.len(), 48 + 4 * 24);
    let back = Volume::from_bytes(&bytes, Path::new("t.vol"), DensityPolicy::Reject).unwrap();
    assert_eq!(back, v);
    assert_eq!(back.to_bytes(), bytes);
}

#[test]
fn header_layout_matches_mitsuba() {
    let bytes = Volume::filled([5, 6, 7], 0.0).to_bytes();
    assert_eq!(&bytes[0..4], &[b'V', b'O', b'L', 3]);
    assert_eq!(i32::from_le_bytes(bytes[4..8].try_into().unwrap()), 1);
    assert_eq!(i32::from_le_bytes(bytes[8..12].try_into().unwrap()), 5);
    assert_eq!(i32::from_le_bytes(bytes[16..20].try_into().unwrap()), 7);
    assert_eq!(i32::from_le_bytes(bytes[20..24].try_into().unwrap()), 1);
}

#[test]
fn corrupt_files_are_rejected_with_a_reason() {
    let good = Volume::filled([2, 2, 2], 0.5).to_bytes();
    let p = Path::new("bad.vol");
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (good[..20].to_vec(), "shorter than the 48-byte header"),
        ([b"VOX".as_slice(), &good[3..]].concat(), "magic"),
        (
            {
                let mut b = good.clone();
                b[3] = 2;
                b
            },
            "version 2",
        ),
        (
            {
                let mut b = good.clone();
                b[4] = 2;
                b
            },
            "encoding 2",
        ),
        (
            {
                let mut b = good.clone();
                b[20] = 3;
                b
            },
            "3 channels",
        ),
        (
            {
                let mut b = good.clone();
                b[8..12].copy_from_slice(&(-4i32).to_le_bytes());
                b
            },
            "must be positive",
        ),
        (good[..good.len() - 4].to_vec(), "truncated"),
        (
            {
                let mut b = good.clone();
                b.push(0);
                b
            },
            "trailing",
        ),
    ];
    for (bytes, needle) in cases {
        let err = Volume::from_bytes(&bytes, p, DensityPolicy::Reject)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(needle),
            "error `{err}` should mention `{needle}`"
        );
        assert!(
            err.contains("bad.vol"),
            "error `{err}` should name the file"
        );
    }
}

#[test]
fn bad_densities_are_rejected_with_the_voxel_or_clamped() {
    for (value, clamped) in [
        (f32::NAN, 0.0),
        (f32::INFINITY, 1.0),
        (-0.5, 0.0),
        (1.5, 1.0),
    ] {
        let mut v = Volume::filled([3, 3, 3], 0.5);
        let i = v.index(1, 2, 0);
        v.data[i] = value;
        let bytes = v.to_bytes();
        let err = Volume::from_bytes(&bytes, Path::new("d.vol"), DensityPolicy::Reject)
            .unwrap_err()
            .to_string();
        assert!(err.contains("voxel (1, 2, 0)"), "{err}");
        let ok = Volume::from_bytes(&bytes, Path::new("d.vol"), DensityPolicy::Clamp).unwrap();
        assert_eq!(ok.data[i], clamped);
    }
}

#[test]
fn atomic_write_leaves_nothing_on_failure() {
    let dir = std::env::temp_dir().join(format!("miga-vol-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("no/such/dir/x.vol");
    assert!(Volume::filled([1, 1, 1], 0.0).write(&missing).is_err());
    let ok = dir.join("x.vol");
    Volume::filled([1, 1, 1], 0.0).write(&ok).unwrap();
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("x.vol")]);
    std::fs::remove_dir_all(&dir).unwrap();
}
