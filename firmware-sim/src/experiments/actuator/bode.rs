//! Bode plot of the closed torque loops (gain in dB and phase in deg over log frequency),
//! one colour per joint, blocked solid and moving thin; the PNG machinery of
//! [`crate::experiments::plot`].
use crate::experiments::plot::{legend, register_font, write_png};
use plotters::prelude::*;
use std::path::Path;

/// One joint's curves: name, blocked and moving `(f Hz, gain, phase deg)`.
pub type Curves = (String, Vec<(f64, f64, f64)>, Vec<(f64, f64, f64)>);

/// Phase unwrapped along the sweep (deg).
pub fn unwrap(fr: &[(f64, f64, f64)]) -> Vec<(f64, f64, f64)> {
    let mut out: Vec<(f64, f64, f64)> = Vec::with_capacity(fr.len());
    let mut offset = 0.0;
    for &(f, g, ph) in fr {
        if let Some(&(_, _, prev)) = out.last() {
            while ph + offset - prev > 180.0 {
                offset -= 360.0;
            }
            while ph + offset - prev < -180.0 {
                offset += 360.0;
            }
        }
        out.push((f, g, ph + offset));
    }
    out
}

/// Writes the Bode plot of `curves` to `path`.
pub fn write_bode(path: &Path, curves: &[Curves]) -> Result<(), String> {
    register_font();
    let (w, h) = (900u32, 800u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    let err = |e: String| format!("plot {}: {e}", path.display());
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
        let (top, bottom) = root.split_vertically(h / 2);
        let panels: [(&DrawingArea<_, _>, &str, f64, f64, usize); 2] =
            [(&top, "gain (dB)", -30.0, 10.0, 1), (&bottom, "phase (deg)", -270.0, 30.0, 2)];
        for (area, label, lo, hi, col) in panels {
            let mut chart = ChartBuilder::on(area)
                .caption(
                    format!("closed torque loop, {label}: blocked (thick), moving (thin)"),
                    ("sans-serif", 16),
                )
                .margin(10)
                .x_label_area_size(32)
                .y_label_area_size(50)
                .build_cartesian_2d((5f64..500f64).log_scale(), lo..hi)
                .map_err(|e| err(e.to_string()))?;
            chart
                .configure_mesh()
                .x_desc("frequency (Hz)")
                .y_desc(label)
                .label_style(("sans-serif", 12))
                .draw()
                .map_err(|e| err(e.to_string()))?;
            for (i, (name, blocked, moving)) in curves.iter().enumerate() {
                let colour = Palette99::pick(i).to_rgba();
                let value = |x: &(f64, f64, f64)| if col == 1 { 20.0 * x.1.log10() } else { x.2 };
                let pts = |fr: &[(f64, f64, f64)]| {
                    unwrap(fr).iter().map(|x| (x.0, value(x).clamp(lo, hi))).collect::<Vec<_>>()
                };
                chart
                    .draw_series(LineSeries::new(pts(blocked), colour.stroke_width(2)))
                    .map_err(|e| err(e.to_string()))?
                    .label(name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour));
                chart
                    .draw_series(LineSeries::new(pts(moving), colour.stroke_width(1)))
                    .map_err(|e| err(e.to_string()))?;
            }
            legend(&mut chart, SeriesLabelPosition::LowerLeft).map_err(err)?;
        }
        root.present().map_err(|e| err(e.to_string()))?;
    }
    write_png(path, w, h, &buf).map_err(err)
}
