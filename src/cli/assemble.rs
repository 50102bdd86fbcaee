//! `rotviz assemble`: the frames that `render --shard I/N` runs wrote, checked and made whole.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use crate::shard::{AssembleError, Encoding};

#[derive(Args)]
#[command(
    after_help = "Exit status: 0 assembled, 1 a frame or a shard is missing, unfinished or does not match its shard's manifest (named), 2 bad input.\n\n\
Examples:\n  rotviz render --preset heavy-top --shard 2/4 --out frames/   (on each of 4 machines)\n  \
rotviz assemble frames/\n  rotviz assemble frames/ --out top.mp4"
)]
pub struct AssembleArgs {
    /// The folder the shards wrote into
    pub dir: PathBuf,
    /// Also encode the frames into this animation file (.apng .gif .mp4 .webm .mov)
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// The animation format, whatever the extension: apng, gif, mp4, webm, mov
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// Seconds the last frame is held before the loop restarts (default: what `render --out` holds
    /// for this scene, from the manifest: 1 for a sweep, else 0)
    #[arg(long, value_name = "S")]
    pub hold: Option<f64>,
    /// Plays of an APNG or GIF before it stops (default 0: forever)
    #[arg(long = "loop", value_name = "N")]
    pub r#loop: Option<u64>,
    /// Video quality for .mp4/.webm/.mov, 0 to 100; default 65
    #[arg(long, value_name = "Q")]
    pub quality: Option<u64>,
    /// Print nothing but errors
    #[arg(long)]
    pub quiet: bool,
}

/// Checks every frame against its shard's manifest and writes the whole manifest (and, with
/// `--out`, the animation): exit 0, 1 when a frame or a shard is missing or wrong, 2 for bad
/// input.
pub fn run(args: AssembleArgs) -> ExitCode {
    use super::request::worded;
    use crate::{Format, Sink};
    let fail = |code: u8, message: String| {
        note!("rotviz: {message}");
        ExitCode::from(code)
    };
    // Checked before any frame is read: a wrong --out or knob is a usage error.
    let target = match &args.out {
        None => None,
        Some(out) => {
            let format = args.format.as_deref().map(crate::parse_format).transpose();
            let routed =
                format.and_then(|f| Sink::route(Some(out), f, false, PathBuf::new(), false, None));
            let encoding =
                |format: Format| Encoding::new(format, args.hold, args.r#loop, args.quality, 0.0);
            match routed {
                Ok((Sink::File(path), Some(format))) => match encoding(format) {
                    Ok(_) => Some((path, format)),
                    Err(e) => return fail(2, worded(&e)),
                },
                Ok(_) => {
                    return fail(
                        2,
                        "--out for assemble is one animation file (.apng .gif .mp4 .webm .mov); the frames are already in the folder".into(),
                    );
                }
                Err(e) => return fail(2, worded(&e)),
            }
        }
    };
    if let Some(Err(e)) = args.hold.map(crate::check_hold) {
        return fail(2, worded(&e));
    }
    let exit = |e: AssembleError| match e {
        AssembleError::Incomplete(m) => fail(1, m),
        other => fail(2, other.to_string()),
    };
    let manifest = match crate::shard::assemble(&args.dir) {
        Ok(m) => m,
        Err(e) => return exit(e),
    };
    if !args.quiet {
        note!(
            "rotviz: {} frames of {} checked; wrote {}",
            manifest.frames.len(),
            manifest.scene,
            args.dir.join("manifest.json").display()
        );
    }
    if let Some((path, format)) = target {
        // The same file `render --out` would have written, unless told otherwise.
        let encoding = Encoding::new(
            format,
            args.hold,
            args.r#loop,
            args.quality,
            manifest.hold.unwrap_or(0.0),
        )
        .expect("checked above");
        if let Err(e) = crate::shard::encode_frames(&args.dir, &manifest, &path, encoding) {
            return exit(e);
        }
        if !args.quiet {
            note!("rotviz: wrote {}", path.display());
        }
    }
    ExitCode::SUCCESS
}
