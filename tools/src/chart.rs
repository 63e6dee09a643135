//! Scatter charts with log axes, and grids of small linear charts, drawn by plotters as PNG
//! and as SVG from one drawing function each; text in the system's DejaVu Sans (`fonts-dejavu-core`, which the demo's panel uses too).

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{anyhow, Context as _};
use plotters::coord::Shift;
use plotters::prelude::*;

const WIDTH: u32 = 960;
const HEIGHT: u32 = 600;
const FONT: &str = "sans-serif";

/// Where the chart font is looked for: the DejaVu family Debian-like systems carry.
pub const FONT_PATHS: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
];

/// Registers the first font of [`FONT_PATHS`] with plotters, once.
fn font() -> anyhow::Result<()> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let bytes = FONT_PATHS
                .iter()
                .find_map(|p| std::fs::read(p).ok())
                .ok_or_else(|| {
                    format!(
                        "no font for the charts ({}): install fonts-dejavu-core",
                        FONT_PATHS.join(", ")
                    )
                })?;
            // plotters keeps registered fonts for the life of the process.
            plotters::style::register_font(FONT, FontStyle::Normal, bytes.leak())
                .map_err(|_| "the chart font could not be read".to_string())
        })
        .clone()
        .map_err(|e| anyhow!(e))
}

/// One method's points.
pub struct Series {
    pub name: String,
    pub color: [u8; 3],
    /// `(x, y, label)`.
    pub points: Vec<(f64, f64, String)>,
}

/// A log–log scatter chart, optionally with a front (a step line, e.g. the Pareto front).
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub front: Vec<(f64, f64)>,
    pub front_label: String,
}

/// Decade range covering `values`, as the axis' ends.
fn decades(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return 1.0..10.0;
    }
    let (a, b) = (lo.log10().floor(), hi.log10().ceil());
    10f64.powf(a)..10f64.powf(if b > a { b } else { a + 1.0 })
}

fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// A drawing error as an anyhow error (plotters' errors borrow the backend's error type).
fn drawing<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> anyhow::Error {
    anyhow!("drawing the chart: {e}")
}

impl Chart {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        font()?;
        root.fill(&WHITE).map_err(drawing)?;
        let points = || self.series.iter().flat_map(|s| s.points.iter());
        let x = decades(points().map(|p| p.0));
        let y = decades(points().map(|p| p.1));
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, 20))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(x.log_scale(), y.log_scale())
            .map_err(drawing)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .label_style((FONT, 14))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(drawing)?;
        if self.front.len() > 1 {
            // A step: the error holds until the next, cheaper-to-beat point.
            let mut steps = vec![self.front[0]];
            for pair in self.front.windows(2) {
                steps.extend([(pair[1].0, pair[0].1), pair[1]]);
            }
            chart
                .draw_series(LineSeries::new(steps, BLACK.stroke_width(2)))
                .map_err(drawing)?
                .label(&self.front_label)
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 14, y)], BLACK.stroke_width(2))
                });
        }
        for s in &self.series {
            let color = rgb(s.color);
            chart
                .draw_series(
                    s.points
                        .iter()
                        .map(|&(x, y, _)| Circle::new((x, y), 5, color.filled())),
                )
                .map_err(drawing)?
                .label(&s.name)
                .legend(move |(x, y)| Circle::new((x, y), 5, color.filled()));
            let style = TextStyle::from((FONT, 12).into_font()).color(&color);
            chart
                .draw_series(
                    s.points
                        .iter()
                        .filter(|p| !p.2.is_empty())
                        .map(|(x, y, label)| {
                            EmptyElement::at((*x, *y))
                                + Text::new(label.clone(), (7, -14), style.clone())
                        }),
                )
                .map_err(drawing)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FONT, 14))
            .draw()
            .map_err(drawing)?;
        root.present().map_err(drawing)
    }

    /// Writes the chart as PNG.
    pub fn write_png(&self, path: &Path) -> anyhow::Result<()> {
        let mut pixels = vec![255u8; (WIDTH * HEIGHT * 3) as usize];
        self.draw(&BitMapBackend::with_buffer(&mut pixels, (WIDTH, HEIGHT)).into_drawing_area())?;
        let img = image::RgbImage::from_raw(WIDTH, HEIGHT, pixels).context("chart size")?;
        Ok(skydome::atomic_file::write_atomically(path, |tmp| {
            img.save(tmp)
        })?)
    }

    /// The chart as an SVG document.
    pub fn svg(&self) -> anyhow::Result<String> {
        let mut s = String::new();
        self.draw(&SVGBackend::with_string(&mut s, (WIDTH, HEIGHT)).into_drawing_area())?;
        Ok(s)
    }
}

/// One curve of a panel: drawn as dots (`dots`) or as a line through its points in order.
pub struct Curve {
    pub name: String,
    pub color: [u8; 3],
    pub points: Vec<(f64, f64)>,
    pub dots: bool,
}

/// One panel of a [`Panels`] chart: linear axes around its curves.
pub struct Panel {
    pub title: String,
    pub curves: Vec<Curve>,
}

/// Small linear charts in a grid, row by row, with shared axis names and one legend (the
/// first panel's).
pub struct Panels {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub columns: usize,
    pub panels: Vec<Panel>,
}

impl Panels {
    const PANEL: (u32, u32) = (480, 300);

    fn size(&self) -> (u32, u32) {
        let rows = self.panels.len().div_ceil(self.columns.max(1)) as u32;
        let (w, h) = Self::PANEL;
        (w * self.columns.max(1) as u32, h * rows + 40)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        font()?;
        root.fill(&WHITE).map_err(drawing)?;
        let root = root.titled(&self.title, (FONT, 20)).map_err(drawing)?;
        let rows = self.panels.len().div_ceil(self.columns.max(1));
        let areas = root.split_evenly((rows, self.columns.max(1)));
        for (k, (panel, area)) in self.panels.iter().zip(&areas).enumerate() {
            let all = || panel.curves.iter().flat_map(|c| c.points.iter());
            let span = |f: fn(&(f64, f64)) -> f64| {
                let (lo, hi) = all()
                    .map(f)
                    .filter(|v| v.is_finite())
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                        (a.min(v), b.max(v))
                    });
                if lo < hi {
                    lo..hi
                } else {
                    0.0..1.0
                }
            };
            let (x, y) = (span(|p| p.0), span(|p| p.1));
            // The value axis from 0, so levels compare by eye across panels.
            let y = 0.0..y.end * 1.08;
            let mut chart = ChartBuilder::on(area)
                .caption(&panel.title, (FONT, 15))
                .margin(8)
                .x_label_area_size(34)
                .y_label_area_size(56)
                .build_cartesian_2d(x, y)
                .map_err(drawing)?;
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .x_labels(7)
                .y_labels(5)
                .y_label_formatter(&|v| format!("{v:.3}"))
                .label_style((FONT, 11))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(drawing)?;
            for c in &panel.curves {
                let color = rgb(c.color);
                let drawn = if c.dots {
                    chart
                        .draw_series(c.points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                        .map_err(drawing)?
                } else {
                    chart
                        .draw_series(LineSeries::new(c.points.clone(), color.stroke_width(2)))
                        .map_err(drawing)?
                };
                if k == 0 {
                    drawn.label(&c.name).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 14, y)], color.stroke_width(3))
                    });
                }
            }
            if k == 0 {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperLeft)
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(180, 180, 180))
                    .label_font((FONT, 12))
                    .draw()
                    .map_err(drawing)?;
            }
        }
        root.present().map_err(drawing)
    }

    /// Writes the chart as PNG and, beside it, as SVG (`path` with the extension `svg`).
    pub fn write(&self, path: &Path) -> anyhow::Result<()> {
        let (w, h) = self.size();
        let mut pixels = vec![255u8; (w * h * 3) as usize];
        self.draw(&BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area())?;
        let img = image::RgbImage::from_raw(w, h, pixels).context("chart size")?;
        skydome::atomic_file::write_atomically(path, |tmp| img.save(tmp))?;
        let mut svg = String::new();
        self.draw(&SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area())?;
        Ok(skydome::atomic_file::write_bytes(
            &path.with_extension("svg"),
            svg,
        )?)
    }
}

/// Draws `text` into `img` with its top-left corner at `(x, y)`, in the chart font.
pub fn draw_text(
    img: &mut image::RgbImage,
    x: i32,
    y: i32,
    text: &str,
    c: [u8; 3],
) -> anyhow::Result<()> {
    font()?;
    let (w, h) = img.dimensions();
    let root = BitMapBackend::with_buffer(img.as_mut(), (w, h)).into_drawing_area();
    let color = rgb(c);
    let style = TextStyle::from((FONT, 15).into_font()).color(&color);
    root.draw(&Text::new(text.to_string(), (x, y), style))
        .map_err(drawing)?;
    root.present().map_err(drawing)
}
