//! PNG plots of desired vs actual paths in the task plane.
//!
//! Drawn with `plotters` into an RGB buffer and encoded with `png`, so no system library or
//! font is needed: text uses DejaVu Sans, embedded from the `dejavu` crate (the DejaVu fonts
//! are under the Bitstream Vera / DejaVu licence, a permissive font licence; the crate is
//! MIT/Apache-2.0) and rendered by `ab_glyph`.
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

/// One panel: a title and two planar paths (metres, plane coordinates).
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// Desired path `(u, v)`.
    pub desired: Vec<(f64, f64)>,
    /// Actual path `(u, v)`.
    pub actual: Vec<(f64, f64)>,
}

static FONT: Once = Once::new();

pub(crate) fn register_font() {
    FONT.call_once(|| {
        // The embedded font always parses; if it did not, text would be missing, not the plot.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// Common square bounds of all panels, with a margin (so panels compare at one scale).
fn bounds(panels: &[Panel]) -> ((f64, f64), (f64, f64)) {
    let pts = panels.iter().flat_map(|p| p.desired.iter().chain(&p.actual));
    let (mut lo, mut hi) = ((f64::MAX, f64::MAX), (f64::MIN, f64::MIN));
    for &(u, v) in pts.filter(|(u, v)| u.is_finite() && v.is_finite()) {
        lo = (lo.0.min(u), lo.1.min(v));
        hi = (hi.0.max(u), hi.1.max(v));
    }
    if lo.0 > hi.0 {
        return ((-0.15, 0.15), (-0.15, 0.15));
    }
    let c = ((lo.0 + hi.0) / 2.0, (lo.1 + hi.1) / 2.0);
    let half = ((hi.0 - lo.0).max(hi.1 - lo.1) / 2.0).clamp(0.01, 0.5) * 1.1;
    ((c.0 - half, c.0 + half), (c.1 - half, c.1 + half))
}

/// Draws `panels` in a grid of `cols` columns under `title` and writes a PNG to `path`.
pub fn write_panels(path: &Path, title: &str, panels: &[Panel], cols: usize) -> Result<(), String> {
    register_font();
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols).max(1);
    let (cell, head) = (400u32, 40u32);
    let (w, h) = (cell * cols as u32, cell * rows as u32 + head);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let err = |e: String| format!("plot {}: {e}", path.display());
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
        let (top, body) = root.split_vertically(head);
        top.titled(title, ("sans-serif", 24)).map_err(|e| err(e.to_string()))?;
        let (xr, yr) = bounds(panels);
        for (area, panel) in body.split_evenly((rows, cols)).iter().zip(panels) {
            let mut chart = ChartBuilder::on(area)
                .caption(&panel.title, ("sans-serif", 16))
                .margin(8)
                .x_label_area_size(28)
                .y_label_area_size(44)
                .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
                .map_err(|e| err(e.to_string()))?;
            chart
                .configure_mesh()
                .x_labels(5)
                .y_labels(5)
                .x_desc("horizontal (m)")
                .y_desc("vertical (m)")
                .label_style(("sans-serif", 11))
                .draw()
                .map_err(|e| err(e.to_string()))?;
            let finite = |v: &Vec<(f64, f64)>| {
                v.iter()
                    .copied()
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .collect::<Vec<_>>()
            };
            chart
                .draw_series(LineSeries::new(finite(&panel.desired), BLACK.stroke_width(1)))
                .map_err(|e| err(e.to_string()))?
                .label("desired")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLACK));
            chart
                .draw_series(LineSeries::new(finite(&panel.actual), RED.stroke_width(1)))
                .map_err(|e| err(e.to_string()))?
                .label("actual")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RED));
            legend(&mut chart, SeriesLabelPosition::UpperRight).map_err(err)?;
        }
        root.present().map_err(|e| err(e.to_string()))?;
    }
    write_png(path, w, h, &buf).map_err(err)
}

/// Draws a chart's series labels in the plots' one legend style (also used by the sweep
/// and actuator plots).
pub(crate) fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    at: SeriesLabelPosition,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(at)
        .label_font(("sans-serif", 11))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())
}

/// Encodes an RGB8 buffer as PNG (also used by the sweep plots).
pub(crate) fn write_png(path: &Path, w: u32, h: u32, rgb: &[u8]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())
}
