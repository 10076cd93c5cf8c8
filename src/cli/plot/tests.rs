//! Plots from plain data, no GPU: format by extension, scales, and what the SVG and PNG hold.

use super::draw::tick;
use super::{write, Corner, Figure, Format, Mark, Panel, Scale, Series};
use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("miga-plot-{}-{name}", std::process::id()))
}

/// Two point series (3 and 2 points) over four decades of x and three of y, and a frontier
/// through three of the points.
fn figure() -> Figure {
    let fast = vec![(1e-3, 0.5), (0.02, 0.05), (0.3, 0.01)];
    let slow = vec![(2.0, 0.004), (9.0, 0.002)];
    Figure {
        title: "test figure".into(),
        panels: vec![Panel {
            title: "one panel".into(),
            x_label: "time (ms)".into(),
            y_label: "RMSE".into(),
            legend: Corner::LowerLeft,
            series: vec![
                Series {
                    name: "fast one".into(),
                    mark: Mark::Points,
                    points: fast,
                },
                Series {
                    name: "slow one".into(),
                    mark: Mark::Points,
                    points: slow,
                },
                Series {
                    name: "frontier".into(),
                    mark: Mark::Frontier,
                    points: vec![(1e-3, 0.5), (0.3, 0.01), (9.0, 0.002)],
                },
            ],
        }],
    }
}

/// The contents of the SVG's `<text>` elements, trimmed.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim().to_string())
        })
        .collect()
}

fn has_text(svg: &str, text: &str) -> bool {
    texts(svg).iter().any(|t| t == text)
}

fn svg_of(fig: &Figure, name: &str) -> String {
    let path = temp(name);
    write(fig, &path).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    svg
}

#[test]
fn the_format_follows_the_extension_and_others_are_refused() {
    assert_eq!(Format::of(Path::new("a/b.svg")).unwrap(), Format::Svg);
    assert_eq!(Format::of(Path::new("b.PNG")).unwrap(), Format::Png);
    for bad in ["plot.jpg", "plot", "plot.svg.gz", "png"] {
        let err = Format::of(Path::new(bad)).unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains(bad) && text.contains(".svg") && text.contains(".png"),
            "{text}"
        );
        assert_eq!(err.exit_code(), 2);
    }
}

#[test]
fn an_axis_is_logarithmic_exactly_when_positive_data_spans_a_decade() {
    assert_eq!(Scale::of([2.0, 50.0]), Scale::Log { lo: 1.0, hi: 100.0 });
    assert_eq!(Scale::of([1e-3, 1e-2]), Scale::Log { lo: 1e-3, hi: 1e-2 });
    assert_eq!(Scale::of([2e-7, 3e-1]).decades(), 7);
    // Less than a decade, or not all positive: linear with 5% margins.
    assert_eq!(Scale::of([3.0, 7.0]), Scale::Linear { lo: 2.8, hi: 7.2 });
    assert!(matches!(Scale::of([0.0, 1.0, 100.0]), Scale::Linear { .. }));
    assert!(matches!(Scale::of([-5.0, 500.0]), Scale::Linear { .. }));
    // Non-finite values are ignored; one value gets a margin around it.
    assert_eq!(
        Scale::of([f64::NAN, 4.0, f64::INFINITY]),
        Scale::Linear { lo: 3.6, hi: 4.4 }
    );
    assert_eq!(Scale::of([]), Scale::Linear { lo: 0.0, hi: 1.0 });
}

#[test]
fn log_ticks_label_the_decades_only() {
    let log = Scale::Log { lo: 1e-6, hi: 1e4 };
    assert_eq!(tick(1e-5, log), "10⁻⁵");
    assert_eq!(tick(1e-3 * (1.0 + 1e-12), log), "10⁻³");
    assert_eq!(tick(0.01, log), "0.01");
    assert_eq!(tick(100.0, log), "100");
    assert_eq!(tick(1e4, log), "10⁴");
    assert_eq!(tick(2e-3, log), "");
    let lin = Scale::Linear { lo: 0.0, hi: 1.0 };
    assert_eq!(tick(0.25, lin), "0.25");
    assert_eq!(tick(3.0, lin), "3");
    assert_eq!(tick(0.0, lin), "0");
    assert_eq!(tick(123456.0, lin), "1.23e5");
}

#[test]
fn the_svg_holds_title_axis_labels_legend_points_and_the_ringed_frontier() {
    let svg = svg_of(&figure(), "parts.svg");
    assert!(svg.starts_with("<svg"), "{}", &svg[..80.min(svg.len())]);
    for text in [
        "test figure",
        "one panel",
        "time (ms)",
        "RMSE",
        "fast one",
        "slow one",
        "frontier",
    ] {
        assert!(has_text(&svg, text), "no text {text:?}");
    }
    // Filled dots (radius 4): the five points and one legend entry per point series; rings
    // (radius 8): the three frontier points (its legend ring has radius 7).
    let count = |r: &str| {
        svg.split("<circle")
            .skip(1)
            .filter(|c| c.contains(&format!("r=\"{r}\"")))
            .count()
    };
    assert_eq!(count("4"), 5 + 2, "{svg}");
    assert_eq!(count("8"), 3);
    assert_eq!(count("7"), 1);
    // Both axes span decades, so both are labelled at their decades (x: 1e-3..10, y:
    // 1e-3..1) and at nothing in between.
    for label in ["10⁻³", "0.01", "0.1", "1", "10"] {
        assert!(has_text(&svg, label), "no tick {label:?}");
    }
    assert!(!has_text(&svg, "0.5") && !has_text(&svg, "2"));
}

#[test]
fn data_within_a_decade_gets_linear_axes_and_no_decade_labels() {
    let mut fig = figure();
    fig.panels[0].series = vec![Series {
        name: "narrow".into(),
        mark: Mark::Joined,
        points: vec![(2.0, 3.0), (4.0, 5.0), (6.0, 4.0)],
    }];
    let svg = svg_of(&fig, "linear.svg");
    assert!(has_text(&svg, "narrow"));
    assert!(
        !svg.contains('⁻') && !has_text(&svg, "0.01"),
        "log ticks on linear data"
    );
    // Linear ticks land inside the data's range (x 1.8..6.2).
    assert!(has_text(&svg, "2") && has_text(&svg, "6"), "{svg}");
}

#[test]
fn a_png_is_a_png_of_the_figure_and_a_bad_extension_writes_nothing() {
    let png = temp("figure.png");
    write(&figure(), &png).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
    let img = image::load_from_memory(&bytes).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (960, 640));
    // The first series' colour (Tableau blue) and dark text are drawn on the white page.
    let blue = img.pixels().filter(|p| p.0 == [31, 119, 180]).count();
    let dark = img.pixels().filter(|p| p.0.iter().all(|&c| c < 60)).count();
    assert!(blue > 50 && dark > 500, "blue {blue}, dark {dark}");
    std::fs::remove_file(&png).unwrap();
    let jpg = temp("figure.jpg");
    assert_eq!(write(&figure(), &jpg).unwrap_err().exit_code(), 2);
    assert!(!jpg.exists());
}
