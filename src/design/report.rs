//! Results of a design optimisation: the Pareto set of the whole archive, the recommended
//! design (closest to the utopia point in normalised objectives), the SVG figures (the
//! objective space, the design space, and a parallel-coordinates plot of the Pareto set's
//! variables, gains, objectives and saturation), and the files `ridecontrol optimize` writes
//! ([`study_outputs`]: the same bytes from every front end).

use super::problem::{Design, MotionEvaluator, Response, RideControlProblem, GAIN_NAMES};
use crate::optim::sort::non_dominated;
use crate::optim::{Nsga2Config, Nsga2Result, Problem, Record, Status};
use plotters::prelude::*;
use serde::Serialize;

/// How the recommended design is picked from the Pareto set.
pub const RECOMMENDATION_RULE: &str =
    "closest to the utopia point, objectives normalised to [0,1] over the Pareto set";

/// One point of the Pareto set in `pareto.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParetoPoint {
    /// Decision variables.
    pub x: Vec<f64>,
    /// Objectives.
    pub f: Vec<f64>,
    /// Constraint values.
    pub g: Vec<f64>,
    /// Index of its evaluation in the archive.
    pub archive_index: usize,
    /// The design's response (saturation time, angle peaks, drag, all motions).
    pub response: Response,
}

/// `pareto.json`: the study's settings, names and Pareto set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParetoFile {
    /// Scenario name.
    pub scenario: String,
    /// `time-domain` or `frequency-domain`.
    pub evaluator: &'static str,
    /// Which scale the objectives are at ([`crate::design::setup::DesignSetup::scale_name`]).
    pub scale: &'static str,
    /// Seed.
    pub seed: u64,
    /// Population size.
    pub pop: usize,
    /// Generations done, the initial one included.
    pub generations: usize,
    /// Evaluations (cache hits excluded).
    pub evaluations: usize,
    /// Names of the decision variables.
    pub variables: Vec<String>,
    /// Names of the objectives.
    pub objectives: Vec<String>,
    /// Names of the constraints.
    pub constraints: Vec<String>,
    /// Index into `points` of the recommended design.
    pub recommended: Option<usize>,
    /// [`RECOMMENDATION_RULE`].
    pub recommendation_rule: &'static str,
    /// The Pareto set, objective 0 increasing.
    pub points: Vec<ParetoPoint>,
}

/// What `ridecontrol optimize` writes at the end of a study, as values (the caller writes
/// them: `pareto.json`, `pareto.csv`, `archive.csv`, `pareto.svg`, `design_space.svg`).
#[derive(Debug, Clone)]
pub struct StudyOutputs {
    /// Archive indices of the Pareto set ([`pareto_set`]).
    pub pareto_indices: Vec<usize>,
    /// Index into `pareto_indices` of the recommended design ([`closest_to_utopia`]).
    pub recommended: Option<usize>,
    /// `pareto.json`.
    pub pareto: ParetoFile,
    /// `pareto.csv`: the Pareto set's archive rows.
    pub pareto_csv: String,
    /// `archive.csv`: every evaluation.
    pub archive_csv: String,
    /// `pareto.svg` and `design_space.svg` (with at least two objectives).
    pub figures: Option<(String, String)>,
    /// `parallel.svg`: parallel coordinates of the Pareto set (when it is not empty).
    pub parallel: Option<String>,
    /// The Pareto set's designs, in `pareto_indices` order.
    pub front_designs: Vec<Design>,
    /// Their responses (re-evaluated: the same bits as in the search).
    pub front_responses: Vec<Response>,
}

/// CSV of archive rows `(record, archive index)`: index, variables, objectives, constraints
/// (empty cells for a failed evaluation), `cv`, `status`.
pub fn archive_rows_csv(
    names: (&[String], &[String], &[String]),
    rows: &[(&Record, usize)],
) -> String {
    let mut s = String::from("archive_index,");
    let head: Vec<String> = names
        .0
        .iter()
        .chain(names.1)
        .chain(names.2)
        .cloned()
        .collect();
    s.push_str(&head.join(","));
    s.push_str(",cv,status\n");
    for (r, i) in rows {
        let vals: Vec<String> =
            r.x.iter()
                .chain(&r.f)
                .chain(&r.g)
                .map(|v| format!("{v:e}"))
                .collect();
        let pad = names.2.len().saturating_sub(r.g.len());
        s.push_str(&format!(
            "{i},{}{},{:e},{:?}\n",
            vals.join(","),
            ",".repeat(pad),
            r.cv,
            r.status
        ));
    }
    s
}

/// Labels of the four co-design gains with their units, in [`crate::design::GAIN_NAMES`]
/// order.
pub const GAIN_LABELS: [&str; 4] = [
    "T-foil pitch-rate gain [s]",
    "T-foil heave-velocity gain [rad·s/m]",
    "tab pitch-rate gain [s]",
    "tab heave-velocity gain [rad·s/m]",
];

/// `pareto.csv`: the Pareto set's archive rows with the gains each design flies, its
/// constraint values, and from its response the saturation time, the peak commands and the
/// drag.
fn pareto_csv(
    names: (&[String], &[String], &[String]),
    idx: &[usize],
    archive: &[Record],
    designs: &[Design],
    resp: &[Response],
) -> String {
    let (vars, objs, cons) = names;
    let mut head: Vec<String> = vec!["archive_index".into()];
    head.extend(vars.iter().cloned());
    head.extend(GAIN_NAMES.iter().map(|g| format!("gain_{g}")));
    head.extend(objs.iter().cloned());
    head.extend(cons.iter().map(|c| format!("g_{c}")));
    head.extend(
        [
            "cv",
            "status",
            "tfoil_saturation_percent",
            "tab_saturation_percent",
            "tfoil_peak_command_deg",
            "tab_peak_deviation_deg",
            "induced_drag_n",
            "appendage_drag_n",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    let mut s = head.join(",");
    s.push('\n');
    for ((&i, d), r) in idx.iter().zip(designs).zip(resp) {
        let rec = &archive[i];
        let mut row: Vec<String> = vec![i.to_string()];
        row.extend(rec.x.iter().map(|v| format!("{v:e}")));
        row.extend(d.gains.tunable().iter().map(|v| format!("{v:e}")));
        row.extend(rec.f.iter().map(|v| format!("{v:e}")));
        row.extend(rec.g.iter().map(|v| format!("{v:e}")));
        row.push(format!("{:e}", rec.cv));
        row.push(format!("{:?}", rec.status));
        for v in [
            100.0 * r.tfoil_saturation_fraction,
            100.0 * r.tab_saturation_fraction,
            r.tfoil_peak_deg,
            r.tab_peak_deg,
            r.induced_drag_n,
            r.appendage_drag_n,
        ] {
            row.push(format!("{v:e}"));
        }
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

/// The end-of-study outputs of a run of `config` on `problem` (scenario `scenario`, its
/// objectives at `scale`): the Pareto set (its designs re-evaluated for their responses, in
/// parallel on the caller's rayon pool: the same bits as in the search), the recommended
/// design, `pareto.json`, `pareto.csv`, `archive.csv` and the figures.
pub fn study_outputs<E: MotionEvaluator>(
    scenario: &str,
    evaluator: &'static str,
    scale: &'static str,
    problem: &RideControlProblem<E>,
    config: &Nsga2Config,
    result: &Nsga2Result,
) -> Result<StudyOutputs, String> {
    use rayon::prelude::*;
    let idx = pareto_set(&result.archive);
    let vars = problem.variable_names();
    let objs: Vec<String> = problem
        .objectives()
        .iter()
        .map(|o| o.name().to_string())
        .collect();
    let irregular = problem.evaluator().is_irregular();
    let labels: Vec<String> = problem
        .objectives()
        .iter()
        .map(|o| o.label(irregular).to_string())
        .collect();
    let cons = problem.constraint_names();
    debug_assert_eq!(cons.len(), problem.num_constraints());
    let front_f: Vec<Vec<f64>> = idx.iter().map(|&i| result.archive[i].f.clone()).collect();
    let pick = closest_to_utopia(&front_f);
    let front_designs: Vec<Design> = idx
        .iter()
        .map(|&i| problem.design(&result.archive[i].x))
        .collect();
    let front_responses: Vec<Response> = front_designs
        .par_iter()
        .map(|d| problem.evaluate_design(d).map(|(r, _)| r))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let pareto_csv = pareto_csv(
        (&vars, &objs, &cons),
        &idx,
        &result.archive,
        &front_designs,
        &front_responses,
    );
    let all: Vec<(&Record, usize)> = result
        .archive
        .iter()
        .enumerate()
        .map(|(i, r)| (r, i))
        .collect();
    let archive_csv = archive_rows_csv((&vars, &objs, &cons), &all);
    let sea = if irregular {
        "irregular sea, RMS values"
    } else {
        "regular waves, RAOs"
    };
    let figures = if objs.len() >= 2 {
        let feas: Vec<&Record> = result
            .archive
            .iter()
            .filter(|r| r.cv <= 0.0 && r.f.len() >= 2)
            .collect();
        let cloud: Vec<(f64, f64)> = feas.iter().map(|r| (r.f[0], r.f[1])).collect();
        let fr: Vec<(f64, f64)> = front_f.iter().map(|f| (f[0], f[1])).collect();
        let p = pick.map(|k| fr[k]);
        let objective_space = pareto_svg(
            &format!("Objective space ({sea}, {scale})"),
            (&labels[0], &labels[1]),
            &cloud,
            &fr,
            p,
        )?;
        let c3: Vec<[f64; 3]> = feas.iter().map(|r| [r.x[0], r.x[1], r.x[2]]).collect();
        let f3: Vec<[f64; 3]> = idx
            .iter()
            .map(|&i| {
                let x = &result.archive[i].x;
                [x[0], x[1], x[2]]
            })
            .collect();
        let design_space = design_space_svg(&c3, &f3, pick.map(|k| f3[k]))?;
        Some((objective_space, design_space))
    } else {
        None
    };
    let parallel = if idx.is_empty() {
        None
    } else {
        let mut axes: Vec<String> = vec!["l_T [m]".into(), "A_T [m²]".into(), "A_F [m²]".into()];
        axes.extend(GAIN_LABELS.iter().map(|s| s.to_string()));
        axes.extend(labels.iter().cloned());
        axes.push("T-foil saturation [% time]".into());
        axes.push("tab saturation [% time]".into());
        let rows: Vec<Vec<f64>> = front_designs
            .iter()
            .zip(&front_f)
            .zip(&front_responses)
            .map(|((dz, f), r)| {
                let mut v = vec![dz.l_t_m, dz.at_m2, dz.af_m2];
                v.extend(dz.gains.tunable());
                v.extend(f.iter().copied());
                v.push(100.0 * r.tfoil_saturation_fraction);
                v.push(100.0 * r.tab_saturation_fraction);
                v
            })
            .collect();
        Some(parallel_coordinates_svg(
            &format!("Pareto set: design, gains, objectives ({sea}, {scale})"),
            &axes,
            &rows,
            pick,
        )?)
    };
    let pareto = ParetoFile {
        scenario: scenario.to_string(),
        evaluator,
        scale,
        seed: config.seed,
        pop: config.pop_size,
        generations: result.generations,
        evaluations: result.evaluations,
        variables: vars,
        objectives: objs,
        constraints: cons,
        recommended: pick,
        recommendation_rule: RECOMMENDATION_RULE,
        points: idx
            .iter()
            .zip(&front_responses)
            .map(|(&i, r)| ParetoPoint {
                x: result.archive[i].x.clone(),
                f: result.archive[i].f.clone(),
                g: result.archive[i].g.clone(),
                archive_index: i,
                response: *r,
            })
            .collect(),
    };
    Ok(StudyOutputs {
        pareto_indices: idx,
        recommended: pick,
        pareto,
        pareto_csv,
        archive_csv,
        figures,
        parallel,
        front_designs,
        front_responses,
    })
}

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
