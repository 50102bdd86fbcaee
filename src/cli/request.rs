//! The render and plot flags the subcommands share, mapped onto the pipeline's requests, and
//! the flags' spelling of the knobs in the pipeline's messages.

use crate::{Knob, PlotRequest, RenderRequest, RequestError};

/// The knobs of one render, as flags: each is read as text by the pipeline
/// ([`RenderRequest::set`]), which checks every rule once for every front. The doc comments
/// are the command line's help (`rotviz render --help`).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct RequestFlags {
    /// Render one frame at time T (seconds) instead of the sequence
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub still: Option<String>,
    /// A contact sheet instead: COLSxROWS frames evenly spanning the motion in one PNG, each
    /// tile --size (default 640 pixels wide) and captioned with its time (and φ θ ψ)
    #[arg(long, value_name = "CxR")]
    pub sheet: Option<String>,
    /// Render N frames spanning the scene's duration, first and last frame included
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub frames: Option<String>,
    /// Frames per second (frame k at t = k / fps)
    #[arg(long, value_name = "F", allow_negative_numbers = true)]
    pub fps: Option<String>,
    /// Image size, e.g. 1280x720
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// Multiply the image size, keeping the figure: line widths and text scale with it (a
    /// device-pixel ratio; --size 1920x1080 --scale 2 is the 1080p figure at 4K)
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub scale: Option<String>,
    /// Seconds the last frame of an animation is held before it loops (default 1 for sweeps,
    /// 0 otherwise)
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub hold: Option<String>,
    /// Plays of an APNG or GIF before it stops (default 0: forever); for .tex, 1 (once) or 0
    #[arg(long = "loop", value_name = "N", allow_negative_numbers = true)]
    pub loops: Option<String>,
    /// Video quality for .mp4/.webm/.mov, 0 (smallest) to 100 (near lossless); default 65
    #[arg(long, value_name = "Q", allow_negative_numbers = true)]
    pub quality: Option<String>,
    /// For .svg, .pdf and .tex: glyph outlines instead of text (for tools that lack DejaVu Sans;
    /// the text is then no longer searchable)
    #[arg(long)]
    pub text_as_paths: bool,
    /// With --still: cut the image to what it draws, with a margin of M pixels at 720 lines
    /// (default 12): PNG, SVG and PDF alike (the scene's `[output] crop = "content"`)
    #[arg(long, value_name = "M", num_args = 0..=1, default_missing_value = "")]
    pub crop: Option<String>,
    /// With --still: the printed width, e.g. 8cm (mm, cm, in, pt): the SVG's and PDF's page,
    /// the PNG's resolution; `label_size_pt` in the scene is then points on that page (at
    /// 96 dpi without it). For .tex, the animation's width on the page
    #[arg(long, value_name = "LENGTH")]
    pub width: Option<String>,
    /// Samples per pixel, 1 or 4 (default: the scene's, else 4 on a GPU and 1 on a software
    /// adapter, where lines and text are anti-aliased without it)
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub msaa: Option<String>,
    /// For .tex: the frame shown at time T (seconds) where the animation cannot play (viewers
    /// without JavaScript) and before it starts (default: the last frame of a sweep, the
    /// middle one otherwise)
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub poster: Option<String>,
    /// For .tex: a control bar beneath the animation (without it a click plays and pauses)
    #[arg(long)]
    pub controls: bool,
    /// For .tex: Beamer steps instead of an animation, one page at each time, e.g. 0,1.5,3
    #[arg(long, value_name = "T,T,…", allow_hyphen_values = true)]
    pub steps: Option<String>,
}

impl RequestFlags {
    /// The request these flags ask for; a value that cannot be read is an error worded with
    /// its flag.
    pub fn request(&self) -> Result<RenderRequest, String> {
        let mut request = RenderRequest {
            text_as_paths: self.text_as_paths,
            controls: self.controls,
            ..Default::default()
        };
        let given = [
            (Knob::Still, &self.still),
            (Knob::Sheet, &self.sheet),
            (Knob::Frames, &self.frames),
            (Knob::Fps, &self.fps),
            (Knob::Size, &self.size),
            (Knob::Scale, &self.scale),
            (Knob::Hold, &self.hold),
            (Knob::Loop, &self.loops),
            (Knob::Quality, &self.quality),
            (Knob::Crop, &self.crop),
            (Knob::Width, &self.width),
            (Knob::Msaa, &self.msaa),
            (Knob::Poster, &self.poster),
            (Knob::Steps, &self.steps),
        ];
        for (knob, text) in given {
            if let Some(text) = text {
                request.set(knob, text).map_err(|e| worded(&e))?;
            }
        }
        Ok(request)
    }
}

/// The knobs of a plot, as flags. The doc comments are the command line's help.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct PlotFlags {
    /// Comma-separated: omega, energy, euler, euler_parameters, cayley_klein
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub series: Option<Vec<String>>,
    /// Image size (default 1280 wide, 250 high per series, 300 to 1400 in all)
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// Text as glyph outlines in SVG or PDF, for tools without DejaVu Sans
    #[arg(long)]
    pub text_as_paths: bool,
}

impl PlotFlags {
    /// The plot these flags ask for.
    pub fn request(&self) -> Result<PlotRequest, String> {
        let size = match &self.size {
            Some(text) => {
                let mut r = RenderRequest::default();
                r.set(Knob::Size, text).map_err(|e| worded(&e))?;
                r.size
            }
            None => None,
        };
        Ok(PlotRequest {
            series: self.series.clone(),
            size,
            text_as_paths: self.text_as_paths,
        })
    }
}

/// A knob as the command line spells it.
pub fn flag(knob: Knob) -> String {
    match knob {
        Knob::TextAsPaths => "--text-as-paths".into(),
        Knob::AutoView => "--auto-view".into(),
        other => format!("--{}", other.name()),
    }
}

/// The pipeline's refusal in the command line's words.
pub fn worded(e: &RequestError) -> String {
    e.worded(&flag)
}
