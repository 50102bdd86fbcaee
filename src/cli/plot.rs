//! `rotviz plot`: the run's time series as a figure of their own.

use std::path::PathBuf;

use clap::Args;

use super::request::{PlotFlags, worded};
use super::{SceneSource, note};
use crate::{Adapter, Format, Pipeline, Sink, plot_format};

#[derive(Args)]
#[command(
    after_help = "Series: omega (ω₁ ω₂ ω₃ in body axes), energy (the energy and |L| over \
their values at t = 0, with the largest relative drift in the legend: flat where conserved), euler \
(φ θ ψ in degrees, unwrapped), euler_parameters (e₀ … e₃, continuous along the motion, so that a \
turn of 2π shows their change of sign), cayley_klein (Re and Im of α = e₀ + i e₃ and β = e₂ + \
i e₁). Default: the scene's [figure.panels] series, else \
omega,energy. The same panels drawn beside the view by [figure.panels].\n\n\
Examples:\n  rotviz plot --preset tennis-racket --out racket.png\n  \
rotviz plot --preset ex14-symmetric-box --series omega,energy --out ex14.pdf\n  \
rotviz plot scenes/heavy-top.toml --series euler --size 1000x400 --out top.svg"
)]
pub struct PlotArgs {
    #[command(flatten)]
    pub source: SceneSource,
    /// The file to write; .png, .svg or .pdf picks the format (or --format); - for standard
    /// output
    #[arg(long, value_name = "PATH")]
    pub out: PathBuf,
    /// png, svg or pdf, whatever the extension
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    #[command(flatten)]
    pub request: PlotFlags,
    /// Say nothing on success
    #[arg(long, short)]
    pub quiet: bool,
}

/// Plots the scene's series into `--out`.
pub fn run(args: PlotArgs) -> Result<(), String> {
    let pipeline = Pipeline::new(args.source.load(args.quiet)?);
    let to_stdout = args.out.as_os_str() == "-";
    let format = plot_format(&args.out, args.format.as_deref()).map_err(|e| worded(&e))?;
    let plan = pipeline
        .plan_plot(&args.request.request()?, format)
        .map_err(|e| worded(&e))?;
    let sink = if to_stdout {
        Sink::Stdout
    } else {
        args.source.refuse_overwriting(&args.out)?;
        Sink::File(args.out.clone())
    };
    pipeline.motion().map_err(|e| e.to_string())?;
    let mut adapter = if format == Format::Png {
        let adapter = Adapter::from_env(None).map_err(|e| e.to_string())?;
        if !args.quiet {
            note(&format!("rotviz: adapter {}", adapter.description()));
        }
        Some(adapter)
    } else {
        None
    };
    pipeline
        .render(&plan, &sink, adapter.as_mut())
        .map_err(|e| e.to_string())?;
    if !args.quiet && !to_stdout {
        note(&format!("rotviz: wrote {}", args.out.display()));
    }
    Ok(())
}
