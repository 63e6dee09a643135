//! Scatter charts with log axes, drawn as PNG and as SVG from one list of shapes. Text is drawn
//! with a built-in 5×7 bitmap font in both, so the charts read the same on a machine without
//! fonts.

use std::fmt::Write as _;
use std::path::Path;

const WIDTH: u32 = 960;
const HEIGHT: u32 = 600;
const LEFT: f64 = 90.0;
const RIGHT: f64 = 230.0;
const TOP: f64 = 50.0;
const BOTTOM: f64 = 70.0;
/// Pixels per font pixel.
const SCALE: u32 = 2;

/// One method's points.
pub struct Series {
    pub name: String,
    pub color: [u8; 3],
    /// `(x, y, label)`.
    pub points: Vec<(f64, f64, String)>,
}

/// A log–log scatter chart, optionally with a front (a polyline, e.g. the Pareto front).
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub front: Vec<(f64, f64)>,
    pub front_label: String,
}

enum Shape {
    Line([f64; 4], [u8; 3], u32),
    Dot(f64, f64, f64, [u8; 3]),
    Text(f64, f64, String, [u8; 3]),
}

/// Decade range covering `values` (log10 of the ends).
fn decades(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let (a, b) = (lo.log10().floor(), hi.log10().ceil());
    (a, if b > a { b } else { a + 1.0 })
}

impl Chart {
    fn shapes(&self) -> Vec<Shape> {
        let black = [20, 20, 20];
        let grey = [205, 205, 205];
        let points = || self.series.iter().flat_map(|s| s.points.iter());
        let (x0, x1) = decades(points().map(|p| p.0));
        let (y0, y1) = decades(points().map(|p| p.1));
        let (w, h) = (f64::from(WIDTH), f64::from(HEIGHT));
        let px = move |x: f64| LEFT + (x.max(1e-300).log10() - x0) / (x1 - x0) * (w - LEFT - RIGHT);
        let py = move |y: f64| {
            h - BOTTOM - (y.max(1e-300).log10() - y0) / (y1 - y0) * (h - TOP - BOTTOM)
        };
        let mut out = vec![Shape::Text(LEFT, 8.0, self.title.clone(), black)];
        for d in (x0 as i32)..=(x1 as i32) {
            let x = px(10f64.powi(d));
            out.push(Shape::Line([x, TOP, x, h - BOTTOM], grey, 1));
            out.push(Shape::Text(
                x - 12.0,
                h - BOTTOM + 10.0,
                format!("1e{d}"),
                black,
            ));
        }
        for d in (y0 as i32)..=(y1 as i32) {
            let y = py(10f64.powi(d));
            out.push(Shape::Line([LEFT, y, w - RIGHT, y], grey, 1));
            out.push(Shape::Text(LEFT - 60.0, y - 7.0, format!("1e{d}"), black));
        }
        out.push(Shape::Line(
            [LEFT, h - BOTTOM, w - RIGHT, h - BOTTOM],
            black,
            2,
        ));
        out.push(Shape::Line([LEFT, TOP, LEFT, h - BOTTOM], black, 2));
        out.push(Shape::Text(LEFT, h - 30.0, self.x_label.clone(), black));
        out.push(Shape::Text(LEFT, TOP - 16.0, self.y_label.clone(), black));
        for pair in self.front.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            // A step: error holds until the next, cheaper-to-beat point.
            out.push(Shape::Line([px(a.0), py(a.1), px(b.0), py(a.1)], black, 2));
            out.push(Shape::Line([px(b.0), py(a.1), px(b.0), py(b.1)], black, 2));
        }
        let mut legend_y = TOP;
        for s in &self.series {
            for (x, y, label) in &s.points {
                out.push(Shape::Dot(px(*x), py(*y), 5.0, s.color));
                if !label.is_empty() {
                    out.push(Shape::Text(
                        px(*x) + 7.0,
                        py(*y) - 16.0,
                        label.clone(),
                        s.color,
                    ));
                }
            }
            let lx = w - RIGHT + 20.0;
            out.push(Shape::Dot(lx, legend_y + 7.0, 5.0, s.color));
            out.push(Shape::Text(lx + 12.0, legend_y, s.name.clone(), black));
            legend_y += 22.0;
        }
        if !self.front.is_empty() {
            let lx = w - RIGHT + 14.0;
            out.push(Shape::Line(
                [lx, legend_y + 7.0, lx + 12.0, legend_y + 7.0],
                black,
                2,
            ));
            out.push(Shape::Text(
                lx + 18.0,
                legend_y,
                self.front_label.clone(),
                black,
            ));
        }
        out
    }

    /// Writes the chart as PNG.
    pub fn write_png(&self, path: &Path) -> anyhow::Result<()> {
        let mut img = image::RgbImage::from_pixel(WIDTH, HEIGHT, image::Rgb([255, 255, 255]));
        for shape in self.shapes() {
            match shape {
                Shape::Line([x0, y0, x1, y1], c, width) => {
                    let n = ((x1 - x0).abs().max((y1 - y0).abs()).ceil() as usize).max(1);
                    for i in 0..=n {
                        let t = i as f64 / n as f64;
                        let (x, y) = (x0 + (x1 - x0) * t, y0 + (y1 - y0) * t);
                        for d in 0..width {
                            let o = f64::from(d) - f64::from(width / 2);
                            put(&mut img, x + o, y, c);
                            put(&mut img, x, y + o, c);
                        }
                    }
                }
                Shape::Dot(cx, cy, r, c) => {
                    let ri = r.ceil() as i32;
                    for dy in -ri..=ri {
                        for dx in -ri..=ri {
                            if f64::from(dx * dx + dy * dy) <= r * r {
                                put(&mut img, cx + f64::from(dx), cy + f64::from(dy), c);
                            }
                        }
                    }
                }
                Shape::Text(x, y, text, c) => draw_text(&mut img, x, y, &text, c),
            }
        }
        Ok(skydome::atomic_file::write_atomically(path, |tmp| {
            img.save(tmp)
        })?)
    }

    /// The chart as an SVG document (text as squares of the bitmap font).
    #[must_use]
    pub fn svg(&self) -> String {
        let hex = |c: [u8; 3]| format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
        let mut s = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{HEIGHT}\" \
             viewBox=\"0 0 {WIDTH} {HEIGHT}\">\n<title>{}</title>\n\
             <rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n",
            escape(&self.title)
        );
        for shape in self.shapes() {
            let _ = match shape {
                Shape::Line([x0, y0, x1, y1], c, w) => writeln!(
                    s,
                    "<line x1=\"{x0:.1}\" y1=\"{y0:.1}\" x2=\"{x1:.1}\" y2=\"{y1:.1}\" \
                     stroke=\"{}\" stroke-width=\"{w}\"/>",
                    hex(c)
                ),
                Shape::Dot(x, y, r, c) => writeln!(
                    s,
                    "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{r}\" fill=\"{}\"/>",
                    hex(c)
                ),
                Shape::Text(x, y, text, c) => {
                    let mut d = String::new();
                    for (gx, gy) in glyph_pixels(&text) {
                        let _ = write!(
                            d,
                            "M{:.0} {:.0}h{SCALE}v{SCALE}h-{SCALE}z",
                            x + f64::from(gx * SCALE),
                            y + f64::from(gy * SCALE)
                        );
                    }
                    writeln!(
                        s,
                        "<path d=\"{d}\" fill=\"{}\"><title>{}</title></path>",
                        hex(c),
                        escape(&text)
                    )
                }
            };
        }
        s.push_str("</svg>\n");
        s
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Draws a line of text with its top-left corner at `(x, y)`, 12 pixels a character.
pub fn draw_text(img: &mut image::RgbImage, x: f64, y: f64, text: &str, c: [u8; 3]) {
    for (gx, gy) in glyph_pixels(text) {
        for sy in 0..SCALE {
            for sx in 0..SCALE {
                let px = x + f64::from(gx * SCALE + sx);
                put(img, px, y + f64::from(gy * SCALE + sy), c);
            }
        }
    }
}

fn put(img: &mut image::RgbImage, x: f64, y: f64, c: [u8; 3]) {
    let (x, y) = (x.round(), y.round());
    if x >= 0.0 && y >= 0.0 && x < f64::from(img.width()) && y < f64::from(img.height()) {
        img.put_pixel(x as u32, y as u32, image::Rgb(c));
    }
}

/// Font pixels `(x, y)` of a line of text, 6 pixels a character.
fn glyph_pixels(text: &str) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for (i, ch) in text.chars().enumerate() {
        let rows = glyph(ch.to_ascii_lowercase());
        for (y, row) in rows.iter().enumerate() {
            for x in 0..5u32 {
                if row & (0x10 >> x) != 0 {
                    out.push((i as u32 * 6 + x, y as u32));
                }
            }
        }
    }
    out
}

/// The 5×7 glyph of a character (bit 4 the leftmost column); unknown characters are blank.
fn glyph(c: char) -> [u8; 7] {
    match c {
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        'a' => [0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F],
        'b' => [0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E],
        'c' => [0x00, 0x00, 0x0E, 0x10, 0x10, 0x11, 0x0E],
        'd' => [0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F],
        'e' => [0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E],
        'f' => [0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08],
        'g' => [0x00, 0x0F, 0x11, 0x11, 0x0F, 0x01, 0x0E],
        'h' => [0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11],
        'i' => [0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E],
        'j' => [0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0C],
        'k' => [0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12],
        'l' => [0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E],
        'm' => [0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11],
        'n' => [0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11],
        'o' => [0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E],
        'p' => [0x00, 0x00, 0x1E, 0x11, 0x1E, 0x10, 0x10],
        'q' => [0x00, 0x00, 0x0D, 0x13, 0x0F, 0x01, 0x01],
        'r' => [0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10],
        's' => [0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E],
        't' => [0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06],
        'u' => [0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D],
        'v' => [0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04],
        'w' => [0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0A],
        'x' | '×' => [0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11],
        'y' => [0x00, 0x00, 0x11, 0x11, 0x0F, 0x01, 0x0E],
        'z' => [0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F],
        '.' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C],
        ',' => [0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08],
        '-' => [0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00],
        '+' => [0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00],
        '/' => [0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00],
        '(' => [0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02],
        ')' => [0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08],
        '%' => [0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03],
        ':' => [0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00],
        '=' => [0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00],
        '_' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F],
        '<' => [0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02],
        '>' => [0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08],
        _ => [0; 7],
    }
}
