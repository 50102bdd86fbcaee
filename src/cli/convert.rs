//! `rotviz convert`: one rotation in every representation.

use clap::Args;

use super::emit;
use rotviz_core::convert::{RotationInput, summarize};
use rotviz_core::rotation::Convention;

#[derive(Args)]
#[command(group(clap::ArgGroup::new("input").required(true).args(["euler", "matrix", "quaternion"])))]
#[command(
    after_help = "Conventions: the book's default zxz-passive (A = B(ψ)C(θ)D(φ), x_body = A·x_space); \
any of the 12 sequences (zxz, zyz, xyx, zyx, xyz, ...), optionally -intrinsic (default) or -extrinsic, \
then -passive (default) or -active, e.g. zyx-active or xyz-extrinsic-passive.\n\n\
Examples:\n  rotviz convert --euler 60 40 75 --degrees\n  rotviz convert --euler -0.5 1 -2 --json\n  \
rotviz convert --matrix 1 0 0 0 0.5 0.8660254037844386 0 -0.8660254037844386 0.5\n  rotviz convert --quaternion 1 0 0 0"
)]
pub struct ConvertArgs {
    /// Euler angles φ θ ψ (radians unless --degrees)
    #[arg(long, num_args = 3, value_names = ["PHI", "THETA", "PSI"], allow_hyphen_values = true)]
    pub euler: Option<Vec<f64>>,
    /// The passive matrix A, row by row (orthogonal within 1e-9, det +1)
    #[arg(long, num_args = 9, value_names = ["A11", "A12", "A13", "A21", "A22", "A23", "A31", "A32", "A33"], allow_hyphen_values = true)]
    pub matrix: Option<Vec<f64>>,
    /// Euler parameters e0 e1 e2 e3 (unit norm within 1e-9)
    #[arg(long, num_args = 4, value_names = ["E0", "E1", "E2", "E3"], allow_hyphen_values = true)]
    pub quaternion: Option<Vec<f64>>,
    /// Read --euler in degrees
    #[arg(long)]
    pub degrees: bool,
    /// Euler-angle convention for input and output angles
    #[arg(long, default_value = "zxz-passive", value_parser = parse_convention)]
    pub convention: Convention,
    /// Print one JSON object instead of a table (radians, space coordinates)
    #[arg(long)]
    pub json: bool,
}

fn parse_convention(s: &str) -> Result<Convention, String> {
    s.parse()
        .map_err(|e: rotviz_core::rotation::RotationError| e.to_string())
}

/// Converts the rotation given and prints it, as a table or one JSON object.
pub fn run(args: ConvertArgs) -> Result<(), String> {
    use rotviz_core::convert::InputError;
    let (kind, values) = match (&args.euler, &args.matrix, &args.quaternion) {
        (Some(v), _, _) => ("euler", v),
        (_, Some(v), _) => ("matrix", v),
        (_, _, Some(v)) => ("quaternion", v),
        _ => unreachable!("clap requires one input"),
    };
    let input = RotationInput::from_values(kind, values, args.degrees).map_err(|e| match e {
        InputError::DegreesNotEuler => "--degrees applies to --euler only".to_string(),
        other => other.to_string(),
    })?;
    let summary = summarize(input, args.convention).map_err(|e| e.to_string())?;
    if args.json {
        emit(&format!("{}\n", summary.to_json()))
    } else {
        emit(&summary.table())
    }
}
