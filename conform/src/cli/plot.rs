//! `bench variants --plot`: run time against error as an SVG.

use crate::bench::variants::{Row, dominated};

/// An SVG plot of GPU time against the 99.9th-percentile error (both log scale), the
/// Pareto front joined by a line: the file's text, which the caller writes atomically.
pub(crate) fn plot(rows: &[Row]) -> Result<String, String> {
    use plotters::prelude::*;
    let floor = 1e-9;
    let points: Vec<(f64, f64, String, bool)> = rows
        .iter()
        .map(|r| {
            (
                r.p999_error.max(floor),
                r.gpu_per_million.as_secs_f64() * 1e3,
                r.config.label(),
                !dominated(rows, r),
            )
        })
        .collect();
    let (xmin, xmax) = points
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (ymin, ymax) = points
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
        let e = |e: &dyn std::fmt::Display| e.to_string();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "phongkit variants: GPU time against error (lavapipe)",
                ("sans-serif", 20),
            )
            .margin(20)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(
                (xmin / 3.0..xmax * 3.0).log_scale(),
                (ymin / 1.5..ymax * 1.5).log_scale(),
            )
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc("99.9th percentile |GPU - f64 oracle|")
            .y_desc("GPU ms per million fragment-light evaluations")
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .draw()
            .map_err(|x| e(&x))?;
        let mut front: Vec<(f64, f64)> =
            points.iter().filter(|p| p.3).map(|p| (p.0, p.1)).collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart
            .draw_series(LineSeries::new(front, &RED))
            .map_err(|x| e(&x))?
            .label("Pareto front (red: no variant is both faster and more accurate)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        for (x, y, label, on_front) in &points {
            let color = if *on_front { RED } else { BLUE };
            chart
                .draw_series(std::iter::once(Circle::new((*x, *y), 5, color.filled())))
                .map_err(|x| e(&x))?;
            chart
                .draw_series(std::iter::once(Text::new(
                    label.clone(),
                    (*x, *y),
                    ("sans-serif", 14),
                )))
                .map_err(|x| e(&x))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()
            .map_err(|x| e(&x))?;
        root.present().map_err(|x| e(&x))?;
    }
    Ok(svg)
}
