//! Results of a design optimisation: the Pareto set of the whole archive, the recommended
//! design (closest to the utopia point in normalised objectives) and the SVG figures (the
//! objective space, the design space, and a parallel-coordinates plot of the Pareto set's
//! variables, gains, objectives and saturation).

use crate::optim::sort::non_dominated;
use crate::optim::{Record, Status};
use plotters::prelude::*;

/// Indices (into `archive`) of the feasible, non-dominated, distinct evaluations.
pub fn pareto_set(archive: &[Record]) -> Vec<usize> {
    let mut feasible: Vec<usize> = archive
        .iter()
        .enumerate()
        .filter(|(_, r)| r.status == Status::Ok && r.cv <= 0.0)
        .map(|(i, _)| i)
        .collect();
    // Drop exact repeats of x (cache hits are archived again).
    let mut seen = std::collections::HashSet::new();
    feasible.retain(|&i| seen.insert(archive[i].x.iter().map(|v| v.to_bits()).collect::<Vec<_>>()));
    let f: Vec<&[f64]> = feasible.iter().map(|&i| archive[i].f.as_slice()).collect();
    let mut out: Vec<usize> = non_dominated(&f).into_iter().map(|k| feasible[k]).collect();
    out.sort_by(|&a, &b| archive[a].f[0].total_cmp(&archive[b].f[0]).then(a.cmp(&b)));
    out
}

/// The member of `front` (objective vectors) closest to the utopia point after normalising
/// each objective to [0, 1] over the front (the knee-like compromise; ties to the first).
pub fn closest_to_utopia(front: &[Vec<f64>]) -> Option<usize> {
    let n_obj = front.first()?.len();
    let lo: Vec<f64> = (0..n_obj)
        .map(|k| front.iter().map(|f| f[k]).fold(f64::INFINITY, f64::min))
        .collect();
    let hi: Vec<f64> = (0..n_obj)
        .map(|k| front.iter().map(|f| f[k]).fold(f64::NEG_INFINITY, f64::max))
        .collect();
    let d = |f: &Vec<f64>| -> f64 {
        (0..n_obj)
            .map(|k| {
                let w = hi[k] - lo[k];
                let z = if w > 0.0 { (f[k] - lo[k]) / w } else { 0.0 };
                z * z
            })
            .sum::<f64>()
    };
    (0..front.len()).min_by(|&a, &b| d(&front[a]).total_cmp(&d(&front[b])))
}

fn range(v: impl Iterator<Item = f64> + Clone) -> std::ops::Range<f64> {
    let lo = v.clone().fold(f64::INFINITY, f64::min);
    let hi = v.fold(f64::NEG_INFINITY, f64::max);
    if !(lo.is_finite() && hi.is_finite()) {
        // Nothing to show (no feasible point): a unit range.
        return 0.0..1.0;
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.05 * lo.abs().max(1e-6)
    };
    (lo - pad)..(hi + pad)
}

fn scatter(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    title: &str,
    labels: (&str, &str),
    cloud: &[(f64, f64)],
    front: &[(f64, f64)],
    pick: Option<(f64, f64)>,
) -> Result<(), String> {
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let all = cloud.iter().chain(front);
    let xr = range(all.clone().map(|p| p.0));
    let yr = range(all.map(|p| p.1));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(xr, yr)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|x| e(&x))?;
    chart
        .draw_series(
            cloud
                .iter()
                .map(|&p| Circle::new(p, 2, RGBColor(170, 170, 170).filled())),
        )
        .map_err(|x| e(&x))?
        .label("feasible evaluations")
        .legend(|(x, y)| Circle::new((x, y), 3, RGBColor(170, 170, 170).filled()));
    chart
        .draw_series(front.iter().map(|&p| Circle::new(p, 4, RED.filled())))
        .map_err(|x| e(&x))?
        .label("Pareto set")
        .legend(|(x, y)| Circle::new((x, y), 4, RED.filled()));
    if let Some(p) = pick {
        chart
            .draw_series(std::iter::once(Cross::new(p, 8, BLUE.stroke_width(3))))
            .map_err(|x| e(&x))?
            .label("recommended")
            .legend(|(x, y)| Cross::new((x, y), 6, BLUE.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 12))
        .draw()
        .map_err(|x| e(&x))?;
    Ok(())
}

/// SVG of objective 0 against objective 1: feasible archive (grey), Pareto set (red), pick;
/// `names` are the axis labels (quantity and unit), `title` says the sea and the scale.
pub fn pareto_svg(
    title: &str,
    names: (&str, &str),
    cloud: &[(f64, f64)],
    front: &[(f64, f64)],
    pick: Option<(f64, f64)>,
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        scatter(&root, title, names, cloud, front, pick)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// SVG of the design space: (l_T, A_T) and (l_T, A_F) panels; points are `(l_T, A_T, A_F)`.
pub fn design_space_svg(
    cloud: &[[f64; 3]],
    front: &[[f64; 3]],
    pick: Option<[f64; 3]>,
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1200, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let panels = root.split_evenly((1, 2));
        for (k, (area, ylabel)) in panels.iter().zip(["A_T [m²]", "A_F [m²]"]).enumerate() {
            let c: Vec<(f64, f64)> = cloud.iter().map(|p| (p[0], p[k + 1])).collect();
            let f: Vec<(f64, f64)> = front.iter().map(|p| (p[0], p[k + 1])).collect();
            scatter(
                area,
                "Design space",
                ("l_T [m]", ylabel),
                &c,
                &f,
                pick.map(|p| (p[0], p[k + 1])),
            )?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// SVG parallel-coordinates plot: one vertical axis per column (`axes`: label with unit),
/// each normalised to the range of its values over `rows` (the range printed at both ends),
/// one polyline per row (grey), the row `pick` in blue and thicker.
pub fn parallel_coordinates_svg(
    title: &str,
    axes: &[String],
    rows: &[Vec<f64>],
    pick: Option<usize>,
) -> Result<String, String> {
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let n = axes.len();
    let width = (160 * n.max(2)) as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let lo: Vec<f64> = (0..n)
            .map(|k| rows.iter().map(|r| r[k]).fold(f64::INFINITY, f64::min))
            .collect();
        let hi: Vec<f64> = (0..n)
            .map(|k| rows.iter().map(|r| r[k]).fold(f64::NEG_INFINITY, f64::max))
            .collect();
        let norm = |k: usize, v: f64| {
            let w = hi[k] - lo[k];
            if w > 0.0 && w.is_finite() {
                (v - lo[k]) / w
            } else {
                0.5
            }
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(30)
            .margin_bottom(80)
            .build_cartesian_2d(-0.3f64..(n as f64 - 0.7), -0.08f64..1.08f64)
            .map_err(|x| e(&x))?;
        for (i, r) in rows.iter().enumerate() {
            if Some(i) == pick {
                continue;
            }
            let pts: Vec<(f64, f64)> = (0..n).map(|k| (k as f64, norm(k, r[k]))).collect();
            chart
                .draw_series(std::iter::once(PathElement::new(
                    pts,
                    RGBColor(200, 60, 60).mix(0.35).stroke_width(1),
                )))
                .map_err(|x| e(&x))?;
        }
        if let Some(r) = pick.and_then(|p| rows.get(p)) {
            let pts: Vec<(f64, f64)> = (0..n).map(|k| (k as f64, norm(k, r[k]))).collect();
            chart
                .draw_series(std::iter::once(PathElement::new(pts, BLUE.stroke_width(3))))
                .map_err(|x| e(&x))?
                .label("recommended")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLUE.stroke_width(3)));
        }
        let style = ("sans-serif", 12).into_font().color(&BLACK);
        for k in 0..n {
            let x = k as f64;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(x, 0.0), (x, 1.0)],
                    BLACK.stroke_width(1),
                )))
                .map_err(|x| e(&x))?;
            let fmt = |v: f64| {
                if v == 0.0 || (1e-3..1e4).contains(&v.abs()) {
                    format!("{v:.4}")
                } else {
                    format!("{v:.3e}")
                }
            };
            chart
                .draw_series([
                    Text::new(fmt(hi[k]), (x, 1.04), style.clone()),
                    Text::new(fmt(lo[k]), (x, -0.03), style.clone()),
                ])
                .map_err(|x| e(&x))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(|x| e(&x))?;
        // Axis names under the plot, in two lines when long.
        let area = root.dim_in_pixel();
        let plot_w = area.0 as f64 - 60.0;
        for (k, name) in axes.iter().enumerate() {
            let px = 30.0 + plot_w * (k as f64 + 0.3) / (n as f64 - 0.4);
            let (a, b) = match name.find(" [") {
                Some(i) => (&name[..i], &name[i + 1..]),
                None => (name.as_str(), ""),
            };
            root.draw(&Text::new(
                a.to_string(),
                (px as i32 - 50, area.1 as i32 - 60),
                ("sans-serif", 12),
            ))
            .map_err(|x| e(&x))?;
            root.draw(&Text::new(
                b.to_string(),
                (px as i32 - 50, area.1 as i32 - 44),
                ("sans-serif", 12),
            ))
            .map_err(|x| e(&x))?;
        }
        root.present().map_err(|x| e(&x))?;
    }
    Ok(svg)
}
