//! `ridecontrol rao SCENARIO.json [--wavelength-over-length a:b:n | --omega-rad-s a:b:n |
//! --omega-e-rad-s a:b:n] [--method strip|2.5d|auto|strip,2.5d] [--format table|json|csv]
//! [--plot FILE.svg] [--force]`: heave and pitch RAOs of the naked hull, by one provider or
//! several (a comma list: one table each, a `method` column in csv and json, one colour per
//! method in the plot).
//!
//! Heave `|η3|/ζa`, pitch `|η5|/(kζa)`; phases relative to the wave crest at the LCG, pitch
//! phase reported for **bow-up positive** pitch (the hydrodynamics use bow-down).

use super::hydro::load_with_method;
use super::io::{check_overwrite, write_atomic};
use super::{CmdResult, Failure};
use anyhow::{anyhow, Result};
use plotters::prelude::*;
use ridecontrol::hydro::{
    database_at, default_rao_omegas, omega_from_encounter, omega_from_wavelength_ratio, raos,
    RaoPoint,
};
use ridecontrol::scenario::MethodSpec;
use std::path::PathBuf;

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Aligned text table.
    Table,
    /// JSON array.
    Json,
    /// Comma-separated values with a header.
    Csv,
}

/// Arguments of `rao`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("grid").args(["wavelength_over_length", "omega_rad_s", "omega_e_rad_s"])))]
pub struct RaoArgs {
    /// Scenario file (JSON).
    pub scenario: PathBuf,
    /// Grid of wavelength over waterline length, `first:last:count`, uniform in λ/L
    /// [default: λ/L 0.5 to 3.0 in 81 points uniform in wave frequency, which resolves the
    /// peaks and the short-wave end].
    #[arg(long)]
    pub wavelength_over_length: Option<String>,
    /// Grid of wave frequencies [rad/s], `first:last:count`.
    #[arg(long)]
    pub omega_rad_s: Option<String>,
    /// Grid of encounter frequencies [rad/s], `first:last:count`.
    #[arg(long)]
    pub omega_e_rad_s: Option<String>,
    /// Hydrodynamic provider(s), overriding the scenario's `hydro.method`: `strip`, `2.5d`,
    /// `auto`, or a comma list (`strip,2.5d`) to compute and compare each.
    #[arg(long)]
    pub method: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Also plot heave and pitch RAO amplitudes to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Overwrite the plot file if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Parse `first:last:count` (first, last > 0; count ≥ 1; count 1 = first only).
fn parse_grid(option: &str, text: &str) -> Result<Vec<f64>> {
    let bad = || {
        anyhow!("`--{option}` = \"{text}\": expected first:last:count with first, last finite and > 0 and count an integer in [1, 2000]")
    };
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        return Err(bad());
    }
    let a: f64 = parts[0].trim().parse().map_err(|_| bad())?;
    let b: f64 = parts[1].trim().parse().map_err(|_| bad())?;
    let n: usize = parts[2].trim().parse().map_err(|_| bad())?;
    if !(a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0) || n == 0 || n > 2000 {
        return Err(bad());
    }
    Ok(if n == 1 {
        vec![a]
    } else {
        (0..n)
            .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
            .collect()
    })
}

#[derive(Clone, Copy)]
enum Axis {
    Lambda,
    Omega,
    OmegaE,
}

fn x_of(axis: Axis, p: &RaoPoint) -> f64 {
    match axis {
        Axis::Lambda => p.wavelength_over_length,
        Axis::Omega => p.omega_rad_s,
        Axis::OmegaE => p.omega_e_rad_s,
    }
}

fn phase_deg(c: num_complex::Complex64) -> f64 {
    c.arg().to_degrees()
}

/// Parse `--method`: one provider or a comma list (duplicates dropped, order kept).
fn parse_methods(text: &str) -> Result<Vec<MethodSpec>> {
    let mut out: Vec<MethodSpec> = Vec::new();
    for part in text.split(',') {
        let m: MethodSpec = part
            .parse()
            .map_err(|e| anyhow!("`--method` = \"{text}\": {e} (or a comma list of them)"))?;
        if !out.contains(&m) {
            out.push(m);
        }
    }
    Ok(out)
}

/// Run `rao`.
pub fn run(args: RaoArgs) -> CmdResult {
    let methods: Vec<Option<MethodSpec>> = match &args.method {
        Some(t) => parse_methods(t)?.into_iter().map(Some).collect(),
        None => vec![None],
    };
    let mut scenarios = Vec::with_capacity(methods.len());
    for m in &methods {
        scenarios.push(load_with_method(&args.scenario, *m)?);
    }
    let mut scenario = scenarios[0].clone();
    // RAOs need the encounter-frequency coefficients only: no zero-speed radiation grid (it
    // serves the time-domain kernel fits)
    scenario.hydro.radiation_frequencies = 0;
    let g = scenario.water.g_m_s2;
    let l = scenario.vessel.hull.length_m();
    let (axis, omegas) = if let Some(t) = &args.omega_rad_s {
        (Axis::Omega, parse_grid("omega-rad-s", t)?)
    } else if let Some(t) = &args.omega_e_rad_s {
        let we = parse_grid("omega-e-rad-s", t)?;
        let mut om = Vec::with_capacity(we.len());
        for w in we {
            match omega_from_encounter(w, scenario.speed_mps, scenario.heading_rad, g) {
                Some(o) => om.push(o),
                None => {
                    return Err(anyhow!(
                        "`--omega-e-rad-s`: {w} rad/s is not reached by any wave at U = {:.3} m/s, heading {:.1} deg (following seas: expected <= g/(4 U cos beta))",
                        scenario.speed_mps,
                        scenario.heading_rad.to_degrees()
                    )
                    .into())
                }
            }
        }
        (Axis::OmegaE, om)
    } else {
        let omega_of = |r: f64| omega_from_wavelength_ratio(r, l, g);
        match &args.wavelength_over_length {
            Some(text) => {
                let r = parse_grid("wavelength-over-length", text)?;
                (Axis::Lambda, r.iter().map(|&r| omega_of(r)).collect())
            }
            None => (Axis::Lambda, default_rao_omegas(l, g)),
        }
    };
    if let Some(p) = &args.plot {
        check_overwrite(p, args.force)?;
    }
    let mut sets: Vec<(String, Vec<RaoPoint>)> = Vec::with_capacity(scenarios.len());
    for mut sc in scenarios {
        sc.hydro.radiation_frequencies = 0;
        let db = database_at(&sc.hydro_input(), &omegas).map_err(Failure::runtime)?;
        super::print_database_warnings(&db);
        let name = db
            .method
            .clone()
            .unwrap_or_else(|| sc.method.name().to_string());
        if sets.iter().any(|(n, _)| *n == name) {
            // `auto` resolved to a method already listed
            continue;
        }
        sets.push((name, raos(&db)));
    }
    let several = sets.len() > 1;
    print_points(&sets, args.format, several);
    if let Some(p) = &args.plot {
        let svg = plot_svg(&sets, axis, &scenario.name).map_err(Failure::runtime)?;
        write_atomic(p, svg.as_bytes())?;
        eprintln!("wrote `{}`", p.display());
    }
    Ok(())
}

fn print_points(sets: &[(String, Vec<RaoPoint>)], format: Format, several: bool) {
    match format {
        Format::Table => {
            for (i, (name, pts)) in sets.iter().enumerate() {
                if several {
                    if i > 0 {
                        println!();
                    }
                    println!("method: {name}");
                }
                print_table(pts);
            }
        }
        Format::Csv => {
            let m = if several { "method," } else { "" };
            println!("{m}wavelength_over_length,omega_rad_s,omega_e_rad_s,heave_rao_m_per_m,heave_phase_deg,pitch_rao_per_k,pitch_phase_bow_up_deg");
            for (name, pts) in sets {
                let m = if several {
                    format!("{name},")
                } else {
                    String::new()
                };
                for p in pts {
                    println!(
                        "{m}{},{},{},{},{},{},{}",
                        p.wavelength_over_length,
                        p.omega_rad_s,
                        p.omega_e_rad_s,
                        p.heave_amplitude,
                        phase_deg(p.heave),
                        p.pitch_amplitude,
                        phase_deg(-p.pitch)
                    );
                }
            }
        }
        Format::Json => {
            let v: Vec<serde_json::Value> = sets
                .iter()
                .flat_map(|(name, pts)| {
                    pts.iter().map(move |p| {
                        let mut o = serde_json::json!({
                            "wavelength_over_length": p.wavelength_over_length,
                            "omega_rad_s": p.omega_rad_s,
                            "omega_e_rad_s": p.omega_e_rad_s,
                            "heave_rao_m_per_m": p.heave_amplitude,
                            "heave_phase_deg": phase_deg(p.heave),
                            "pitch_rao_per_k": p.pitch_amplitude,
                            "pitch_phase_bow_up_deg": phase_deg(-p.pitch),
                        });
                        if several {
                            o["method"] = serde_json::Value::String(name.clone());
                        }
                        o
                    })
                })
                .collect();
            println!(
                "{}",
                serde_json::to_string_pretty(&v).unwrap_or_else(|_| "[]".into())
            );
        }
    }
}

fn print_table(pts: &[RaoPoint]) {
    {
        {
            println!(
                "{:>8} {:>10} {:>11} {:>9} {:>10} {:>9} {:>10}",
                "lambda/L", "omega", "omega_e", "heave", "heave_ph", "pitch", "pitch_ph"
            );
            println!(
                "{:>8} {:>10} {:>11} {:>9} {:>10} {:>9} {:>10}",
                "[-]", "[rad/s]", "[rad/s]", "[m/m]", "[deg]", "[-]", "[deg]"
            );
            for p in pts {
                println!(
                    "{:>8.3} {:>10.4} {:>11.4} {:>9.4} {:>10.1} {:>9.4} {:>10.1}",
                    p.wavelength_over_length,
                    p.omega_rad_s,
                    p.omega_e_rad_s,
                    p.heave_amplitude,
                    phase_deg(p.heave),
                    p.pitch_amplitude,
                    phase_deg(-p.pitch)
                );
            }
            println!("heave |eta3|/zeta_a; pitch |eta5|/(k zeta_a); phases vs the wave crest at the LCG, pitch bow-up positive");
        }
    }
}

fn plot_svg(sets: &[(String, Vec<RaoPoint>)], axis: Axis, title: &str) -> Result<String> {
    // one colour per method: heave solid, pitch dashed
    const COLOURS: [RGBColor; 4] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
    ];
    let several = sets.len() > 1;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("plot: {e}"))?;
        let all = || sets.iter().flat_map(|(_, p)| p.iter());
        let (x0, x1) = all()
            .map(|p| x_of(axis, p))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
        let (x0, x1) = if x1 > x0 {
            (x0, x1)
        } else {
            (x0 - 0.5, x0 + 0.5)
        };
        let ymax = all()
            .map(|p| p.heave_amplitude.max(p.pitch_amplitude))
            .fold(0.0, f64::max)
            .max(1e-3)
            * 1.1;
        let xlabel = match axis {
            Axis::Lambda => "wavelength / waterline length, lambda/L [-]",
            Axis::Omega => "wave frequency omega [rad/s]",
            Axis::OmegaE => "encounter frequency omega_e [rad/s]",
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("RAOs, {title}"), ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, 0.0..ymax)
            .map_err(|e| anyhow!("plot: {e}"))?;
        chart
            .configure_mesh()
            .x_desc(xlabel)
            .y_desc("heave |eta3|/zeta_a [m/m], pitch |eta5|/(k zeta_a) [-]")
            .draw()
            .map_err(|e| anyhow!("plot: {e}"))?;
        for (i, (name, pts)) in sets.iter().enumerate() {
            // a single method keeps the two-colour layout (heave blue, pitch red)
            let (ch, cp) = if several {
                (COLOURS[i % COLOURS.len()], COLOURS[i % COLOURS.len()])
            } else {
                (BLUE, RED)
            };
            let tag = if several {
                format!("{name}: ")
            } else {
                String::new()
            };
            let mut series: Vec<(f64, f64, f64)> = pts
                .iter()
                .map(|p| (x_of(axis, p), p.heave_amplitude, p.pitch_amplitude))
                .collect();
            series.sort_by(|a, b| a.0.total_cmp(&b.0));
            chart
                .draw_series(LineSeries::new(
                    series.iter().map(|s| (s.0, s.1)),
                    ch.stroke_width(2),
                ))
                .map_err(|e| anyhow!("plot: {e}"))?
                .label(format!("{tag}heave |eta3|/zeta_a [m/m]"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], ch.stroke_width(2))
                });
            let pitch = series.iter().map(|s| (s.0, s.2));
            if several {
                chart
                    .draw_series(DashedLineSeries::new(pitch, 6, 4, cp.stroke_width(2)))
                    .map_err(|e| anyhow!("plot: {e}"))?
            } else {
                chart
                    .draw_series(LineSeries::new(pitch, cp.stroke_width(2)))
                    .map_err(|e| anyhow!("plot: {e}"))?
            }
            .label(format!("{tag}pitch |eta5|/(k zeta_a) [-]"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 8, y)], cp.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE)
            .border_style(BLACK)
            .draw()
            .map_err(|e| anyhow!("plot: {e}"))?;
        root.present().map_err(|e| anyhow!("plot: {e}"))?;
    }
    Ok(svg)
}
