//! PNG plots with plotters' bitmap backend; text in DejaVu Sans, embedded from the `dejavu` crate so no font has to
//! be installed on the machine.

use std::error::Error;
use std::path::Path;
use std::sync::Once;

use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ColorType, ImageEncoder};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::{CurvePoint, Evaluation, PAPER_TABLE_II, Variant, condition_label};
use orr_sim::conditions;

/// A plotting failure (backend or font).
pub type PlotError = Box<dyn Error + Send + Sync>;

static FONT: Once = Once::new();

/// Registers the embedded DejaVu Sans as plotters' `sans-serif` (once per process).
fn register() {
    FONT.call_once(|| {
        // A font that does not parse would leave the plots without text; the bytes are a fixed, valid TTF.
        let _ = register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Label for tick `x` if it is an integer index into `labels`.
fn index_label(labels: &[String], x: f64) -> String {
    let r = x.round();
    if (x - r).abs() < 1e-6 && r >= 0.0 { labels.get(r as usize).cloned().unwrap_or_default() } else { String::new() }
}

fn err<E: Error + Send + Sync + 'static>(e: E) -> PlotError {
    Box::new(e)
}

/// Draws on a white `w x h` canvas in memory and writes it as a PNG with the best deflate compression and adaptive
/// filtering (plotters' own encoder compresses fast, which made anti-aliased line plots several times larger).
fn render(
    path: &Path,
    (w, h): (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), PlotError>,
) -> Result<(), PlotError> {
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        draw(&root)?;
        root.present().map_err(err)?;
    }
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    PngEncoder::new_with_quality(file, CompressionType::Best, FilterType::Adaptive).write_image(
        &buf,
        w,
        h,
        ColorType::Rgb8,
    )?;
    Ok(())
}

/// `success.png`: success rate per condition as grouped bars, one bar per method with its Wilson interval, and
/// the paper's groups A and B in grey.
///
/// # Errors
/// A backend error (e.g. the file cannot be written).
pub fn success_bars(eval: &Evaluation, path: &Path) -> Result<(), PlotError> {
    register();
    render(path, (1400, 700), |root| {
        let labels: Vec<String> = conditions().iter().map(condition_label).collect();
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("Success rate at the end of the hold ({} trials per condition, 95 % Wilson CI)", eval.trials),
                ("sans-serif", 24),
            )
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.5f64..3.5f64, 0f64..105f64)
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(40)
            .x_label_formatter(&|x| index_label(&labels, *x))
            .y_desc("success %")
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(err)?;
        let bars = eval.methods.len() + 2;
        let width = 0.85 / bars as f64;
        let x0 = |c: usize, b: usize| c as f64 - 0.425 + b as f64 * width;
        for (g, name) in [(0, "paper A"), (1, "paper B")] {
            let grey = if g == 0 { RGBColor(120, 120, 120) } else { RGBColor(190, 190, 190) };
            chart
                .draw_series((0..4).map(|c| {
                    let v = if g == 0 { PAPER_TABLE_II[c].0 } else { PAPER_TABLE_II[c].1 };
                    Rectangle::new([(x0(c, g), 0.0), (x0(c, g) + width * 0.9, v)], grey.filled())
                }))
                .map_err(err)?
                .label(name)
                .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], grey.filled()));
        }
        for (m, name) in eval.methods.iter().enumerate() {
            let col = colour(m);
            let cells: Vec<_> = (0..4).filter_map(|c| eval.cell(m, c)).collect();
            chart
                .draw_series(cells.iter().enumerate().map(|(c, cell)| {
                    let x = x0(c, m + 2);
                    Rectangle::new([(x, 0.0), (x + width * 0.9, 100.0 * cell.success.p)], col.filled())
                }))
                .map_err(err)?
                .label(name.as_str())
                .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], col.filled()));
            chart
                .draw_series(cells.iter().enumerate().map(|(c, cell)| {
                    let x = x0(c, m + 2) + width * 0.45;
                    ErrorBar::new_vertical(
                        x,
                        100.0 * cell.success.lo,
                        100.0 * cell.success.p,
                        100.0 * cell.success.hi,
                        BLACK.stroke_width(1),
                        4,
                    )
                }))
                .map_err(err)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(err)?;
        Ok(())
    })
}

/// `ttr.png`: per condition, the share of references recognised correctly by each time after the onset (an
/// empirical CDF over all references, so it levels off at the share ever recognised).
///
/// # Errors
/// A backend error.
pub fn ttr_cdf(eval: &Evaluation, path: &Path) -> Result<(), PlotError> {
    register();
    render(path, (1400, 900), |root| {
        let root = root
            .titled(
                "Time to recognition: share of references correctly recognised by t after onset",
                ("sans-serif", 24),
            )
            .map_err(err)?;
        let t_max = eval.cells.iter().flat_map(|c| c.ttr_secs.iter().copied()).fold(1.0, f64::max).ceil();
        for (c, area) in root.split_evenly((2, 2)).iter().enumerate() {
            let mut chart = ChartBuilder::on(area)
                .caption(condition_label(&conditions()[c]), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(50)
                .build_cartesian_2d(0f64..t_max, 0f64..1.02f64)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc("seconds after reference onset")
                .y_desc("share recognised")
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(err)?;
            for m in 0..eval.methods.len() {
                let Some(cell) = eval.cell(m, c) else { continue };
                let mut t = cell.ttr_secs.clone();
                t.sort_by(f64::total_cmp);
                let n = cell.success.n.max(1) as f64;
                let mut pts = vec![(0.0, 0.0)];
                for (i, &x) in t.iter().enumerate() {
                    pts.push((x, i as f64 / n));
                    pts.push((x, (i + 1) as f64 / n));
                }
                pts.push((t_max, t.len() as f64 / n));
                let col = colour(m);
                chart
                    .draw_series(LineSeries::new(pts, col.stroke_width(2)))
                    .map_err(err)?
                    .label(cell.method.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], col.stroke_width(2)));
            }
            if c == 0 {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::LowerRight)
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 12))
                    .draw()
                    .map_err(err)?;
            }
        }
        Ok(())
    })
}

/// `sweep.png`: one panel per field parameter, horizontal bars of the success rate per condition for each value.
///
/// # Errors
/// A backend error.
pub fn sweep_bars(variants: &[Variant], path: &Path) -> Result<(), PlotError> {
    register();
    let groups: Vec<&str> =
        ["kernel", "n_consecutive", "variances", "cue_timeout", "normalization", "tau", "tuned"].into();
    render(path, (1500, 2600), |root| {
        let root = root
            .titled("Sensitivity of the field (one parameter at a time): success % per condition", ("sans-serif", 24))
            .map_err(err)?;
        let areas = root.split_evenly((4, 2));
        for (area, group) in areas.iter().zip(&groups) {
            let rows: Vec<&Variant> = variants.iter().filter(|v| v.group == *group).collect();
            let labels: Vec<String> = rows.iter().map(|v| v.label.clone()).collect();
            let n = rows.len().max(1) as f64;
            let mut chart = ChartBuilder::on(area)
                .caption(*group, ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(230)
                .build_cartesian_2d(0f64..150f64, -0.5f64..(n - 0.5))
                .map_err(err)?;
            chart
                .configure_mesh()
                .disable_y_mesh()
                .y_labels(rows.len() * 10 + 1)
                .y_label_formatter(&|y| index_label(&labels, *y))
                .x_desc("success %")
                .x_label_formatter(&|x| if *x <= 100.0 { format!("{x:.0}") } else { String::new() })
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(err)?;
            let h = 0.8 / 4.0;
            for c in 0..4 {
                let col = colour(c);
                chart
                    .draw_series(rows.iter().enumerate().filter_map(|(r, v)| {
                        let cell = v.cells.get(c)?;
                        let y = r as f64 + 0.4 - (c + 1) as f64 * h;
                        Some(Rectangle::new([(0.0, y), (100.0 * cell.success.p, y + h * 0.9)], col.filled()))
                    }))
                    .map_err(err)?
                    .label(condition_label(&conditions()[c]))
                    .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], col.filled()));
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 12))
                .draw()
                .map_err(err)?;
        }
        Ok(())
    })
}

/// `noise.png`: success against the simulator's noise scale, one panel per condition, one line per method.
///
/// # Errors
/// A backend error.
pub fn noise_lines(variants: &[Variant], path: &Path) -> Result<(), PlotError> {
    register();
    let rows: Vec<&Variant> = variants.iter().filter(|v| v.group == "noise_scale").collect();
    let mut methods: Vec<&str> = Vec::new();
    for v in &rows {
        if !methods.contains(&v.method.as_str()) {
            methods.push(&v.method);
        }
    }
    let s_max = rows.iter().map(|v| v.noise_scale).fold(1.0, f64::max);
    render(path, (1400, 900), |root| {
        let root = root
            .titled("Success % against the simulator's noise scale (1 = calibrated)", ("sans-serif", 24))
            .map_err(err)?;
        for (c, area) in root.split_evenly((2, 2)).iter().enumerate() {
            let mut chart = ChartBuilder::on(area)
                .caption(condition_label(&conditions()[c]), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(50)
                .build_cartesian_2d(0f64..s_max, 0f64..102f64)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc("noise scale")
                .y_desc("success %")
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(err)?;
            for (m, name) in methods.iter().enumerate() {
                let pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|v| v.method == *name)
                    .filter_map(|v| Some((v.noise_scale, 100.0 * v.cells.get(c)?.success.p)))
                    .collect();
                let col = colour(m);
                chart
                    .draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)))
                    .map_err(err)?
                    .label(*name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], col.stroke_width(2)));
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, col.filled()))).map_err(err)?;
            }
            if c == 0 {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::LowerLeft)
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 12))
                    .draw()
                    .map_err(err)?;
            }
        }
        Ok(())
    })
}

/// `curves.png`: first recognised correct % against the median time to recognition, one panel per condition, one
/// line per curve through its settings (in order of time), the recommended preset's default point ringed.
///
/// # Errors
/// A backend error (e.g. the file cannot be written).
pub fn curves(points: &[CurvePoint], path: &Path) -> Result<(), PlotError> {
    register();
    let mut names: Vec<&str> = Vec::new();
    for p in points {
        if !names.contains(&p.curve.as_str()) {
            names.push(&p.curve);
        }
    }
    let t_max = (0..4).flat_map(|c| points.iter().filter_map(move |p| p.ttr_secs(c))).fold(1.0, f64::max) + 0.2;
    render(path, (1500, 1000), |root| {
        let root = root
            .titled(
                "First recognised correct % against median time to recognition (s), held-out people",
                ("sans-serif", 24),
            )
            .map_err(err)?;
        for (c, area) in root.split_evenly((2, 2)).iter().enumerate() {
            let mut chart = ChartBuilder::on(area)
                .caption(condition_label(&conditions()[c]), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(50)
                .build_cartesian_2d(0f64..t_max, 0f64..102f64)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc("median time to recognition, s")
                .y_desc("first recognised correct %")
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(err)?;
            for (i, name) in names.iter().enumerate() {
                let mut pts: Vec<(f64, f64)> = points
                    .iter()
                    .filter(|p| p.curve == *name)
                    .filter_map(|p| Some((p.ttr_secs(c)?, 100.0 * p.first_correct(c))))
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
                let col = colour(i);
                let width = if name.starts_with("field") { 3 } else { 1 };
                chart
                    .draw_series(LineSeries::new(pts.clone(), col.stroke_width(width)))
                    .map_err(err)?
                    .label(*name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], col.stroke_width(2)));
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, col.filled()))).map_err(err)?;
            }
            let ring = points
                .iter()
                .filter(|p| p.is_default && crate::JUDGED.contains(&p.curve.as_str()))
                .filter_map(|p| Some((p.ttr_secs(c)?, 100.0 * p.first_correct(c))));
            chart.draw_series(ring.map(|p| Circle::new(p, 9, BLACK.stroke_width(2)))).map_err(err)?;
            if c == 0 {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::LowerRight)
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 12))
                    .draw()
                    .map_err(err)?;
            }
        }
        Ok(())
    })
}
