//! PNG plots of a sweep: a measure against one axis, median line and 10-90 % band per
//! controller.
//!
//! Input: panels of series `(x, band)` (x in the axis's unit, band in the measure's unit,
//! e.g. mm); output: one PNG with the panels side by side under a title. The y axis is
//! logarithmic because a diverged run counts as at least the divergence threshold (0.5 m),
//! two or three decades above tracking errors. Bands are drawn translucent under the
//! medians; colours are fixed per controller so that every plot reads alike.
use super::stats::Band;
use crate::experiments::plot::{legend, register_font, write_png};
use plotters::prelude::*;
use std::path::Path;

/// One controller's curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Controller number (picks the colour).
    pub controller: u8,
    /// Points `(x, band)`, x increasing.
    pub points: Vec<(f64, Band)>,
}

/// One panel.
#[derive(Clone, Debug, PartialEq)]
pub struct BandPanel {
    /// Caption.
    pub title: String,
    /// Label of the y axis.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
}

/// Colour of controller `c` (1-8): the Tableau 10 palette.
fn colour(c: u8) -> RGBColor {
    const P: [(u8, u8, u8); 8] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (214, 39, 40),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (127, 127, 127),
    ];
    let (r, g, b) = P[usize::from(c.saturating_sub(1)) % P.len()];
    RGBColor(r, g, b)
}

/// Positive finite range of every band of `panel`, widened a little.
fn y_range(panel: &BandPanel) -> (f64, f64) {
    let ys = panel.series.iter().flat_map(|s| s.points.iter().flat_map(|(_, b)| [b.lo, b.hi]));
    let (lo, hi) = ys
        .filter(|y| y.is_finite() && *y > 0.0)
        .fold((f64::MAX, f64::MIN), |(lo, hi), y| (lo.min(y), hi.max(y)));
    if lo > hi {
        (0.1, 1.0)
    } else {
        (lo / 1.3, hi * 1.3)
    }
}

/// Draws `panels` side by side against the x axis `x_label` and writes `path`.
pub fn write_band_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    panels: &[BandPanel],
) -> Result<(), String> {
    register_font();
    let (cell_w, cell_h, head) = (640u32, 480u32, 40u32);
    let cols = panels.len().max(1) as u32;
    let (w, h) = (cell_w * cols, cell_h + head);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let err = |e: String| format!("plot {}: {e}", path.display());
    let xs = panels.iter().flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0)));
    let (x0, x1) = xs.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    let (x0, x1) = if x0 < x1 { (x0, x1) } else { (x0.min(0.0) - 0.5, x0.max(0.0) + 0.5) };
    let pad = 0.03 * (x1 - x0);
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
        let (top, body) = root.split_vertically(head);
        top.titled(title, ("sans-serif", 22)).map_err(|e| err(e.to_string()))?;
        for (area, panel) in body.split_evenly((1, cols as usize)).iter().zip(panels) {
            let (y0, y1) = y_range(panel);
            let mut chart = ChartBuilder::on(area)
                .caption(&panel.title, ("sans-serif", 16))
                .margin(10)
                .x_label_area_size(36)
                .y_label_area_size(56)
                .build_cartesian_2d((x0 - pad)..(x1 + pad), (y0..y1).log_scale())
                .map_err(|e| err(e.to_string()))?;
            chart
                .configure_mesh()
                .x_desc(x_label)
                .y_desc(panel.y_label.as_str())
                .label_style(("sans-serif", 12))
                .draw()
                .map_err(|e| err(e.to_string()))?;
            let clamp = |y: f64| if y.is_finite() { y.clamp(y0, y1) } else { y1 };
            for s in &panel.series {
                let c = colour(s.controller);
                let mut outline: Vec<(f64, f64)> =
                    s.points.iter().map(|(x, b)| (*x, clamp(b.hi))).collect();
                outline.extend(s.points.iter().rev().map(|(x, b)| (*x, clamp(b.lo))));
                chart
                    .draw_series(std::iter::once(Polygon::new(outline, c.mix(0.12).filled())))
                    .map_err(|e| err(e.to_string()))?;
            }
            for s in &panel.series {
                let c = colour(s.controller);
                let line: Vec<(f64, f64)> =
                    s.points.iter().map(|(x, b)| (*x, clamp(b.mid))).collect();
                chart
                    .draw_series(LineSeries::new(line, c.stroke_width(2)).point_size(3))
                    .map_err(|e| err(e.to_string()))?
                    .label(format!("controller {}", s.controller))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(3))
                    });
            }
            legend(&mut chart, SeriesLabelPosition::UpperLeft).map_err(err)?;
        }
        root.present().map_err(|e| err(e.to_string()))?;
    }
    write_png(path, w, h, &buf).map_err(err)
}
