//! The drawing itself: a [`Figure`] into an SVG string or a PNG, with plotters.

use super::{Corner, Figure, Format, Mark, Panel, Scale, Series};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::fmt::Display;

/// Colours given to the series in order of first appearance across the figure (Tableau 10),
/// so that one name keeps one colour in every panel.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];
const GREY: RGBColor = RGBColor(110, 110, 110);
const FONT: &str = "sans-serif";

/// Pixel size of the figure: one panel 960×640, or a grid of up to three columns.
fn layout(panels: usize) -> ((u32, u32), (usize, usize)) {
    let cols = panels.clamp(1, 3);
    let rows = panels.max(1).div_ceil(cols);
    if panels <= 1 {
        return ((960, 640), (1, 1));
    }
    ((520 * cols as u32, 440 * rows as u32 + 50), (rows, cols))
}

/// Encodes `figure` as SVG text or PNG bytes.
pub fn encode(figure: &Figure, format: Format) -> Result<Vec<u8>, String> {
    let (size, grid) = layout(figure.panels.len());
    match format {
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
                draw_figure(&root, figure, grid)?;
                root.present().map_err(msg)?;
            }
            Ok(svg.into_bytes())
        }
        Format::Png => {
            let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
                draw_figure(&root, figure, grid)?;
                root.present().map_err(msg)?;
            }
            let img = image::RgbImage::from_raw(size.0, size.1, rgb)
                .ok_or("the plot's pixel buffer does not match its size")?;
            let mut out = std::io::Cursor::new(Vec::new());
            img.write_to(&mut out, image::ImageFormat::Png)
                .map_err(msg)?;
            Ok(out.into_inner())
        }
    }
}

fn msg(e: impl Display) -> String {
    e.to_string()
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
    grid: (usize, usize),
) -> Result<(), String> {
    root.fill(&WHITE).map_err(msg)?;
    let body = root.titled(&figure.title, (FONT, 26)).map_err(msg)?;
    let mut names: Vec<&str> = Vec::new();
    for s in figure.panels.iter().flat_map(|p| &p.series) {
        if matches!(s.mark, Mark::Points | Mark::Joined) && !names.contains(&s.name.as_str()) {
            names.push(&s.name);
        }
    }
    let colour = |name: &str| {
        let i = names.iter().position(|n| *n == name).unwrap_or(0);
        PALETTE[i % PALETTE.len()]
    };
    for (panel, area) in figure.panels.iter().zip(body.split_evenly(grid)) {
        draw_panel(&area, panel, &colour)?;
    }
    Ok(())
}

/// Picks each axis' scale from the panel's points and draws it with the matching coordinates.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    colour: &dyn Fn(&str) -> RGBColor,
) -> Result<(), String> {
    let points = || panel.series.iter().flat_map(|s| s.points.iter());
    let xs = Scale::of(points().map(|p| p.0));
    let ys = Scale::of(points().map(|p| p.1));
    let axes = Axes {
        panel,
        colour,
        xs,
        ys,
    };
    // A log axis reaches a hair past its end decades: plotters places decade ticks from
    // ceil(log10(lo)), which round-off can push one decade in (log10(1e-3) = -2.9999…).
    let widen = |lo: f64, hi: f64| (lo * (1.0 - 1e-9))..(hi * (1.0 + 1e-9));
    match (xs, ys) {
        (Scale::Log { lo: x0, hi: x1 }, Scale::Log { lo: y0, hi: y1 }) => {
            axes.draw(area, widen(x0, x1).log_scale(), widen(y0, y1).log_scale())
        }
        (Scale::Log { lo: x0, hi: x1 }, Scale::Linear { lo: y0, hi: y1 }) => {
            axes.draw(area, widen(x0, x1).log_scale(), y0..y1)
        }
        (Scale::Linear { lo: x0, hi: x1 }, Scale::Log { lo: y0, hi: y1 }) => {
            axes.draw(area, x0..x1, widen(y0, y1).log_scale())
        }
        (Scale::Linear { lo: x0, hi: x1 }, Scale::Linear { lo: y0, hi: y1 }) => {
            axes.draw(area, x0..x1, y0..y1)
        }
    }
}

/// One panel with its scales chosen.
struct Axes<'a> {
    panel: &'a Panel,
    colour: &'a dyn Fn(&str) -> RGBColor,
    xs: Scale,
    ys: Scale,
}

impl Axes<'_> {
    fn draw<DB, X, Y>(&self, area: &DrawingArea<DB, Shift>, x: X, y: Y) -> Result<(), String>
    where
        DB: DrawingBackend,
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: ValueFormatter<f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let p = self.panel;
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, (FONT, 18))
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(76)
            .build_cartesian_2d(x, y)
            .map_err(msg)?;
        let (xs, ys) = (self.xs, self.ys);
        chart
            .configure_mesh()
            .x_desc(p.x_label.as_str())
            .y_desc(p.y_label.as_str())
            .x_labels(label_count(xs))
            .y_labels(label_count(ys))
            .x_label_formatter(&|v| tick(*v, xs))
            .y_label_formatter(&|v| tick(*v, ys))
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()
            .map_err(msg)?;
        for s in &p.series {
            self.series(&mut chart, s)?;
        }
        chart
            .configure_series_labels()
            .position(match p.legend {
                Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
                Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
                Corner::UpperRight => SeriesLabelPosition::UpperRight,
            })
            .label_font((FONT, 14))
            .background_style(WHITE.mix(0.85))
            .border_style(GREY)
            .draw()
            .map_err(msg)
    }

    fn series<'a, DB, X, Y>(
        &self,
        chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
        s: &Series,
    ) -> Result<(), String>
    where
        DB: DrawingBackend + 'a,
        X: plotters::coord::ranged1d::Ranged<ValueType = f64>,
        Y: plotters::coord::ranged1d::Ranged<ValueType = f64>,
    {
        let mut pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|&(x, y)| visible(x, self.xs) && visible(y, self.ys))
            .collect();
        let name = s.name.clone();
        let c = (self.colour)(&s.name);
        // (joining line, marker style, marker radius, legend marker radius)
        let (line, dot, radius, legend_radius) = match s.mark {
            Mark::Points => (None, c.filled(), 4, 4),
            Mark::Joined => (Some(c.stroke_width(2)), c.filled(), 4, 4),
            Mark::Frontier => {
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                (Some(BLACK.stroke_width(1)), BLACK.stroke_width(2), 8, 7)
            }
            Mark::Line => {
                chart
                    .draw_series(LineSeries::new(pts, GREY.stroke_width(1)))
                    .map_err(msg)?
                    .label(name)
                    .legend(|(x, y)| PathElement::new(vec![(x - 10, y), (x + 10, y)], GREY));
                return Ok(());
            }
        };
        if let Some(style) = line {
            chart
                .draw_series(LineSeries::new(pts.clone(), style))
                .map_err(msg)?;
        }
        chart
            .draw_series(pts.iter().map(|&q| Circle::new(q, radius, dot)))
            .map_err(msg)?
            .label(name)
            .legend(move |(x, y)| {
                let w = if line.is_some() { 10 } else { 0 };
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(-w, 0), (w, 0)], line.unwrap_or(dot))
                    + Circle::new((0, 0), legend_radius, dot)
            });
        Ok(())
    }
}

/// Whether a value can be placed on an axis of this scale (positive on a log axis).
fn visible(v: f64, scale: Scale) -> bool {
    v.is_finite() && (v > 0.0 || matches!(scale, Scale::Linear { .. }))
}

/// Tick labels to ask plotters for: one per decade on a log axis (which it then places at the
/// decades), about eight on a linear one.
fn label_count(scale: Scale) -> usize {
    match scale {
        Scale::Log { .. } => scale.decades() as usize + 1,
        Scale::Linear { .. } => 8,
    }
}

/// A tick's label: decades as 0.01 … 1000 or 10ⁿ (other log ticks unlabelled); linear ticks
/// with three significant digits.
pub fn tick(v: f64, scale: Scale) -> String {
    match scale {
        Scale::Log { .. } => {
            let k = v.log10().round();
            if (v / 10f64.powf(k) - 1.0).abs() > 1e-6 {
                String::new()
            } else if (-2.0..=3.0).contains(&k) {
                format!("{}", 10f64.powf(k))
            } else {
                format!("10{}", superscript(k as i32))
            }
        }
        Scale::Linear { .. } => {
            if v == 0.0 || (1e-2..1e4).contains(&v.abs()) {
                let s = format!("{v:.3}");
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                format!("{v:.2e}")
            }
        }
    }
}

fn superscript(k: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if k < 0 {
        s.push('⁻');
    }
    for d in k.unsigned_abs().to_string().bytes() {
        s.push(DIGITS[usize::from(d - b'0')]);
    }
    s
}
