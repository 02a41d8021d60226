//! `ridecontrol section`: heave added mass, damping and beam-sea excitation of one 2-D
//! section (one or several contours) by the Frank close-fit solver (`strip::section`).
//!
//! Shapes: `--shape semicircle --radius-m R`, `--shape twin-semicircle --radius-m R
//! --half-spacing-m P`, `--shape rectangle --beam-m B --draft-m T`, `--shape lewis --beam-m B
//! --draft-m T --area-coefficient S`, or `--contour FILE.json`:
//!
//! ```json
//! { "contours": [ { "points_m": [[0.6, 0.0], [0.5, -0.3], [0.0, -0.45], [-0.5, -0.3], [-0.6, 0.0]] } ] }
//! ```
//!
//! Points (y, z) [m], y to port, z up, z = 0 the waterline, each contour from one waterline end
//! around the keel to the other, in absolute y (a catamaran: two contours). Frequencies by
//! `--xi` (ξ = ω²R/g for the semicircle shapes, ω²(B/2)/g otherwise, B = total waterline
//! breadth) or `--omega-rad-s`, comma-separated. Output to stdout (or `--output FILE`,
//! written atomically) as a table, JSON or CSV. Complex excitation in e^{+iωt}, beam seas
//! (β = 90°, wave travelling towards +y), per unit length and unit wave amplitude.

use super::io::{read_json, write_atomic};
use super::CmdResult;
use anyhow::{anyhow, bail, Context, Result};
use ridecontrol::error::{positive, InvalidInput};
use ridecontrol::strip::{shapes, Contour, SectionOptions, SectionSolver, SolveFlag};
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;
use std::path::PathBuf;

/// Built-in section shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Shape {
    /// Semicircle of radius `--radius-m`.
    Semicircle,
    /// Two semicircles of radius `--radius-m` centred at y = ±`--half-spacing-m`.
    TwinSemicircle,
    /// Rectangle `--beam-m` × `--draft-m`.
    Rectangle,
    /// Lewis form of `--beam-m`, `--draft-m`, `--area-coefficient`.
    Lewis,
}

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Aligned text table.
    Table,
    /// JSON document.
    Json,
    /// Comma-separated values with a header.
    Csv,
}

/// Arguments of `section`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("geometry").required(true).args(["shape", "contour"])))]
#[command(group(clap::ArgGroup::new("frequencies").args(["xi", "omega_rad_s"])))]
pub struct SectionArgs {
    /// Built-in shape.
    #[arg(long, value_enum)]
    pub shape: Option<Shape>,
    /// Contour file (JSON, see the command's documentation).
    #[arg(long)]
    pub contour: Option<PathBuf>,
    /// Radius [m] (semicircle shapes).
    #[arg(long, allow_negative_numbers = true)]
    pub radius_m: Option<f64>,
    /// Half the centre spacing of the twin semicircles [m].
    #[arg(long, allow_negative_numbers = true)]
    pub half_spacing_m: Option<f64>,
    /// Beam [m] (rectangle, Lewis).
    #[arg(long, allow_negative_numbers = true)]
    pub beam_m: Option<f64>,
    /// Draft [m] (rectangle, Lewis).
    #[arg(long, allow_negative_numbers = true)]
    pub draft_m: Option<f64>,
    /// Area coefficient A/(B T) (Lewis).
    #[arg(long, allow_negative_numbers = true)]
    pub area_coefficient: Option<f64>,
    /// Panels per contour (shapes: default 64; contour files: refine each contour to about
    /// this many panels, default: the points as given).
    #[arg(long)]
    pub panels: Option<usize>,
    /// Switch the interior lid off (shows irregular frequencies).
    #[arg(long)]
    pub no_lid: bool,
    /// Solve each contour alone and sum (no hull interaction).
    #[arg(long)]
    pub no_interaction: bool,
    /// Non-dimensional frequencies ξ, comma-separated [default: the table 3.1 values].
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub xi: Option<Vec<f64>>,
    /// Frequencies [rad/s], comma-separated.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub omega_rad_s: Option<Vec<f64>>,
    /// Water density [kg/m³].
    #[arg(long, default_value_t = 1025.0, allow_negative_numbers = true)]
    pub rho_kg_m3: f64,
    /// Gravity [m/s²].
    #[arg(long, default_value_t = ridecontrol::units::G_M_S2, allow_negative_numbers = true)]
    pub g_m_s2: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write to this file (atomically) instead of stdout.
    #[arg(long)]
    pub output: Option<PathBuf>,
}

/// The contour file layout.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContourFile {
    contours: Vec<ContourEntry>,
}

/// One contour of the file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContourEntry {
    /// Points (y, z) [m].
    points_m: Vec<[f64; 2]>,
}

/// One frequency of the output.
#[derive(Debug, Serialize)]
struct Row {
    omega_rad_s: f64,
    xi: f64,
    a33_kg_m: f64,
    b33_kg_m_s: f64,
    b33_far_field_kg_m_s: f64,
    f3_re_n_m2: f64,
    f3_im_n_m2: f64,
    f3_abs_n_m2: f64,
    energy_residual: f64,
    haskind_residual: f64,
    excitation_residual: f64,
    flags: Vec<String>,
}

/// The JSON document.
#[derive(Debug, Serialize)]
struct Output {
    geometry: String,
    contours: usize,
    panels: usize,
    lid: bool,
    interaction: bool,
    rho_kg_m3: f64,
    g_m_s2: f64,
    xi_definition: String,
    length_scale_m: f64,
    area_m2: f64,
    waterline_breadth_m: f64,
    a33_infinite_kg_m: f64,
    convention: &'static str,
    frequencies: Vec<Row>,
}

const CONVENTION: &str = "e^{+i omega t}; a33, b33 per unit length of the whole section; f3 = Froude-Krylov + diffraction heave force per unit length and unit wave amplitude in beam seas (beta = 90 deg, wave travelling towards +y, zeta = cos(omega t - k y)); residuals relative, flagged above 0.01";

fn need(flag: &str, v: Option<f64>) -> Result<f64> {
    let v = v.ok_or_else(|| anyhow!("`--{flag}` is required for this shape"))?;
    Ok(positive(&format!("--{flag}"), v)?)
}

/// Contours, a description, the ξ length scale and its description.
fn geometry(args: &SectionArgs) -> Result<(Vec<Contour>, String, f64, String)> {
    if let Some(path) = &args.contour {
        let file: ContourFile = read_json(path)?;
        if file.contours.is_empty() {
            bail!(
                "invalid `{}`: `contours` is empty: expected at least one contour",
                path.display()
            );
        }
        let mut contours = Vec::new();
        for (k, c) in file.contours.into_iter().enumerate() {
            let contour = Contour::new(c.points_m).map_err(|e| {
                anyhow!(
                    "invalid `{}`: `contours[{k}].points_m`: {e}",
                    path.display()
                )
            })?;
            contours.push(match args.panels {
                Some(n) => contour.refined(n),
                None => contour,
            });
        }
        ridecontrol::strip::validate_contours(&contours)
            .map_err(|e| anyhow!("invalid `{}`: `contours`: {e}", path.display()))?;
        let b: f64 = contours.iter().map(Contour::waterline_breadth).sum();
        return Ok((
            contours,
            format!("contour file {}", path.display()),
            0.5 * b,
            format!("xi = omega^2 (B/2) / g, B = total waterline breadth = {b} m"),
        ));
    }
    let shape = args
        .shape
        .ok_or_else(|| anyhow!("give `--shape` or `--contour`"))?;
    let n = args.panels.unwrap_or(64);
    if n < 2 {
        return Err(InvalidInput::new("--panels", n, "an integer >= 2").into());
    }
    let strip = |e: ridecontrol::strip::StripError| anyhow!("{e}");
    Ok(match shape {
        Shape::Semicircle => {
            let r = need("radius-m", args.radius_m)?;
            (
                vec![shapes::semicircle(r, n, 0.0).map_err(strip)?],
                format!("semicircle R = {r} m"),
                r,
                format!("xi = omega^2 R / g, R = {r} m"),
            )
        }
        Shape::TwinSemicircle => {
            let r = need("radius-m", args.radius_m)?;
            let p = need("half-spacing-m", args.half_spacing_m)?;
            if p <= r {
                return Err(InvalidInput::new(
                    "--half-spacing-m",
                    p,
                    format!("a number > --radius-m = {r} (separate hulls)"),
                )
                .into());
            }
            (
                shapes::twin_semicircles(r, p, n).map_err(strip)?,
                format!("twin semicircles R = {r} m at y = ±{p} m"),
                r,
                format!("xi = omega^2 R / g, R = {r} m"),
            )
        }
        Shape::Rectangle => {
            let b = need("beam-m", args.beam_m)?;
            let t = need("draft-m", args.draft_m)?;
            (
                vec![shapes::rectangle(b, t, n).map_err(strip)?],
                format!("rectangle B = {b} m, T = {t} m"),
                0.5 * b,
                format!("xi = omega^2 (B/2) / g, B = {b} m"),
            )
        }
        Shape::Lewis => {
            let b = need("beam-m", args.beam_m)?;
            let t = need("draft-m", args.draft_m)?;
            let s = args
                .area_coefficient
                .ok_or_else(|| anyhow!("`--area-coefficient` is required for this shape"))?;
            let c = shapes::lewis(b, t, s, n)
                .map_err(|e| anyhow!("`--area-coefficient` = {s}: {e}"))?;
            (
                vec![c],
                format!("Lewis B = {b} m, T = {t} m, sigma = {s}"),
                0.5 * b,
                format!("xi = omega^2 (B/2) / g, B = {b} m"),
            )
        }
    })
}

fn check_list(flag: &str, v: &[f64]) -> Result<()> {
    if v.is_empty() {
        return Err(InvalidInput::new(
            flag,
            "(empty)",
            "one or more finite numbers > 0, comma-separated",
        )
        .into());
    }
    for &x in v {
        if !(x.is_finite() && x > 0.0) {
            return Err(InvalidInput::new(flag, x, "finite numbers > 0, comma-separated").into());
        }
    }
    Ok(())
}

/// Run `section`.
pub fn run(args: SectionArgs) -> CmdResult {
    let rho = positive("--rho-kg-m3", args.rho_kg_m3)?;
    let g = positive("--g-m-s2", args.g_m_s2)?;
    if let Some(v) = &args.xi {
        check_list("--xi", v)?;
    }
    if let Some(v) = &args.omega_rad_s {
        check_list("--omega-rad-s", v)?;
    }
    let (contours, description, length, xi_definition) = geometry(&args)?;
    let opts = SectionOptions {
        lid: !args.no_lid,
        interaction: !args.no_interaction,
        ..Default::default()
    };
    let solver = SectionSolver::new(&contours, &opts).map_err(|e| anyhow!("{e}"))?;
    let omegas: Vec<f64> = match (&args.omega_rad_s, &args.xi) {
        (Some(w), _) => w.clone(),
        (None, Some(xi)) => xi.iter().map(|x| (x * g / length).sqrt()).collect(),
        (None, None) => [
            0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.2, 1.5, 2.0, 2.5, 3.0,
        ]
        .iter()
        .map(|x: &f64| (x * g / length).sqrt())
        .collect(),
    };
    let solutions = solver
        .solve_all(&omegas, rho, g)
        .map_err(|e| anyhow!("{e}"))?;
    let rows: Vec<Row> = solutions
        .iter()
        .map(|s| {
            let f = s.excitation(s.omega_rad_s, FRAC_PI_2).total();
            Row {
                omega_rad_s: s.omega_rad_s,
                xi: s.omega_rad_s * s.omega_rad_s * length / g,
                a33_kg_m: s.a33,
                b33_kg_m_s: s.b33,
                b33_far_field_kg_m_s: s.b33_far_field,
                f3_re_n_m2: f.re,
                f3_im_n_m2: f.im,
                f3_abs_n_m2: f.norm(),
                energy_residual: s.energy_residual,
                haskind_residual: s.haskind_residual,
                excitation_residual: s.excitation_residual,
                flags: s
                    .flags
                    .iter()
                    .map(|f| match f {
                        SolveFlag::EnergyMismatch { .. } => "energy_mismatch".to_string(),
                        SolveFlag::HaskindMismatch { .. } => "haskind_mismatch".to_string(),
                        SolveFlag::ExcitationMismatch { .. } => "excitation_mismatch".to_string(),
                    })
                    .collect(),
            }
        })
        .collect();
    let out = Output {
        geometry: description,
        contours: contours.len(),
        panels: contours.iter().map(Contour::panels).sum(),
        lid: opts.lid,
        interaction: opts.interaction,
        rho_kg_m3: rho,
        g_m_s2: g,
        xi_definition,
        length_scale_m: length,
        area_m2: solver.area_m2(),
        waterline_breadth_m: solver.waterline_breadth_m(),
        a33_infinite_kg_m: solver.a33_infinite(rho).map_err(|e| anyhow!("{e}"))?,
        convention: CONVENTION,
        frequencies: rows,
    };
    let text = match args.format {
        Format::Json => serde_json::to_string_pretty(&out).context("cannot serialise JSON")? + "\n",
        Format::Csv => csv(&out),
        Format::Table => table(&out),
    };
    match &args.output {
        Some(path) => write_atomic(path, text.as_bytes())?,
        None => print!("{text}"),
    }
    Ok(())
}

fn csv(out: &Output) -> String {
    let mut s = String::from("omega_rad_s,xi,a33_kg_m,b33_kg_m_s,b33_far_field_kg_m_s,f3_re_n_m2,f3_im_n_m2,f3_abs_n_m2,energy_residual,haskind_residual,excitation_residual,flags\n");
    for r in &out.frequencies {
        s += &format!(
            "{},{},{},{},{},{},{},{},{},{},{},{}\n",
            r.omega_rad_s,
            r.xi,
            r.a33_kg_m,
            r.b33_kg_m_s,
            r.b33_far_field_kg_m_s,
            r.f3_re_n_m2,
            r.f3_im_n_m2,
            r.f3_abs_n_m2,
            r.energy_residual,
            r.haskind_residual,
            r.excitation_residual,
            r.flags.join(";")
        );
    }
    s
}

fn table(out: &Output) -> String {
    let mut s = format!(
        "# {}; {} contour(s), {} panels, lid {}, interaction {}\n# {}; rho = {} kg/m3, g = {} m/s2\n# area {:.6} m2, waterline breadth {:.6} m, a33(inf) = {:.6e} kg/m\n# {}\n",
        out.geometry,
        out.contours,
        out.panels,
        if out.lid { "on" } else { "off" },
        if out.interaction { "on" } else { "off" },
        out.xi_definition,
        out.rho_kg_m3,
        out.g_m_s2,
        out.area_m2,
        out.waterline_breadth_m,
        out.a33_infinite_kg_m,
        CONVENTION
    );
    s += &format!(
        "{:>12} {:>8} {:>13} {:>13} {:>13} {:>13} {:>13} {:>9} {:>9} {:>10}  flags\n",
        "omega_rad_s",
        "xi",
        "a33_kg_m",
        "b33_kg_m_s",
        "f3_re_n_m2",
        "f3_im_n_m2",
        "f3_abs_n_m2",
        "energy",
        "haskind",
        "excitation"
    );
    for r in &out.frequencies {
        s += &format!(
            "{:>12.5} {:>8.4} {:>13.6e} {:>13.6e} {:>13.6e} {:>13.6e} {:>13.6e} {:>9.2e} {:>9.2e} {:>10.2e}  {}\n",
            r.omega_rad_s, r.xi, r.a33_kg_m, r.b33_kg_m_s, r.f3_re_n_m2, r.f3_im_n_m2, r.f3_abs_n_m2, r.energy_residual, r.haskind_residual, r.excitation_residual, r.flags.join(",")
        );
    }
    s
}
