//! Results of a design optimisation: the Pareto set of the whole archive, the recommended
//! design (closest to the utopia point in normalised objectives), the SVG figures, and the
//! files `ridecontrol optimize` writes ([`study_outputs`]: the same bytes from every front end).

use super::problem::{MotionEvaluator, RideControlProblem};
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
}

/// `pareto.json`: the study's settings, names and Pareto set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParetoFile {
    /// Scenario name.
    pub scenario: String,
    /// `time-domain` or `frequency-domain`.
    pub evaluator: &'static str,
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

/// The end-of-study outputs of a run of `config` on `problem` (scenario `scenario`).
pub fn study_outputs<E: MotionEvaluator>(
    scenario: &str,
    evaluator: &'static str,
    problem: &RideControlProblem<E>,
    config: &Nsga2Config,
    result: &Nsga2Result,
) -> Result<StudyOutputs, String> {
    let idx = pareto_set(&result.archive);
    let vars = problem.variable_names();
    let objs: Vec<String> = problem
        .objectives()
        .iter()
        .map(|o| o.name().to_string())
        .collect();
    let cons = problem.constraint_names();
    debug_assert_eq!(cons.len(), problem.num_constraints());
    let front_f: Vec<Vec<f64>> = idx.iter().map(|&i| result.archive[i].f.clone()).collect();
    let pick = closest_to_utopia(&front_f);
    let rows: Vec<(&Record, usize)> = idx.iter().map(|&i| (&result.archive[i], i)).collect();
    let pareto_csv = archive_rows_csv((&vars, &objs, &cons), &rows);
    let all: Vec<(&Record, usize)> = result
        .archive
        .iter()
        .enumerate()
        .map(|(i, r)| (r, i))
        .collect();
    let archive_csv = archive_rows_csv((&vars, &objs, &cons), &all);
    let figures = if objs.len() >= 2 {
        let feas: Vec<&Record> = result
            .archive
            .iter()
            .filter(|r| r.cv <= 0.0 && r.f.len() >= 2)
            .collect();
        let cloud: Vec<(f64, f64)> = feas.iter().map(|r| (r.f[0], r.f[1])).collect();
        let fr: Vec<(f64, f64)> = front_f.iter().map(|f| (f[0], f[1])).collect();
        let p = pick.map(|k| fr[k]);
        let objective_space = pareto_svg((&objs[0], &objs[1]), &cloud, &fr, p)?;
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
    let pareto = ParetoFile {
        scenario: scenario.to_string(),
        evaluator,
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
            .map(|&i| ParetoPoint {
                x: result.archive[i].x.clone(),
                f: result.archive[i].f.clone(),
                g: result.archive[i].g.clone(),
                archive_index: i,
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

/// SVG of objective 0 against objective 1: feasible archive (grey), Pareto set (red), pick.
pub fn pareto_svg(
    names: (&str, &str),
    cloud: &[(f64, f64)],
    front: &[(f64, f64)],
    pick: Option<(f64, f64)>,
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        scatter(&root, "Objective space", names, cloud, front, pick)?;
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
