//! `diff.toml` beside the expected frames: regions to ignore and tolerances by file name, so
//! that a caption or a clock does not fail a run.
//!
//! ```toml
//! [[mask]]                    # every file, or those matching `files`
//! rect = [0, 0, 200, 30]      # x, y, width, height in pixels
//! [[mask]]
//! files = "frame_000*.png"
//! fraction = [0.0, 0.9, 1.0, 0.1]   # x, y, width, height as fractions of the image
//! [[tolerance]]
//! files = "frame_01*.png"     # the first matching entry wins
//! flip_mean = 0.04
//! flip_pixels = 200
//! ```

use std::path::Path;

use serde::Deserialize;

use super::{Rect, Tolerance};

/// The file's name, looked for in the expected directory.
pub(crate) const CONFIG_FILE: &str = "diff.toml";

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DiffConfig {
    #[serde(default)]
    pub(crate) mask: Vec<MaskEntry>,
    #[serde(default)]
    pub(crate) tolerance: Vec<ToleranceEntry>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MaskEntry {
    /// A glob (`*`, `?`) of file names; every file when absent.
    pub(crate) files: Option<String>,
    pub(crate) rect: Option<[u32; 4]>,
    pub(crate) fraction: Option<[f64; 4]>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ToleranceEntry {
    pub(crate) files: String,
    pub(crate) flip_mean: Option<f64>,
    pub(crate) flip_level: Option<f64>,
    pub(crate) flip_pixels: Option<u64>,
    pub(crate) threshold: Option<u8>,
    pub(crate) exact: Option<bool>,
}

impl DiffConfig {
    /// Reads `path`, checking every entry.
    pub(crate) fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        let config: DiffConfig = toml::from_str(&text).map_err(|e| {
            let at = e
                .span()
                .map(|s| {
                    let before = &text[..s.start.min(text.len())];
                    format!(":{}", before.matches('\n').count() + 1)
                })
                .unwrap_or_default();
            format!("{}{at}: {}", path.display(), e.message())
        })?;
        for (i, m) in config.mask.iter().enumerate() {
            let fine = match (&m.rect, &m.fraction) {
                (Some(_), None) => true,
                (None, Some(f)) => f.iter().all(|v| (0.0..=1.0).contains(v)),
                _ => false,
            };
            if !fine {
                return Err(format!(
                    "{}: mask {} needs `rect` (pixels) or `fraction` (0 to 1), not both",
                    path.display(),
                    i + 1
                ));
            }
        }
        for t in &config.tolerance {
            let bad = |v: Option<f64>| v.is_some_and(|v| !(v.is_finite() && v >= 0.0));
            if bad(t.flip_mean) || bad(t.flip_level) {
                return Err(format!(
                    "{}: tolerance for {:?}: flip_mean and flip_level must be non-negative",
                    path.display(),
                    t.files
                ));
            }
        }
        Ok(config)
    }

    /// The tolerance for `name`: the first matching entry over `base`.
    pub(crate) fn tolerance_for(&self, name: &str, base: &Tolerance) -> Tolerance {
        let Some(t) = self.tolerance.iter().find(|t| glob_match(&t.files, name)) else {
            return *base;
        };
        Tolerance {
            flip_mean: t.flip_mean.unwrap_or(base.flip_mean),
            flip_level: t.flip_level.unwrap_or(base.flip_level),
            flip_pixels: t.flip_pixels.or(base.flip_pixels),
            channel_threshold: t.threshold.unwrap_or(base.channel_threshold),
            exact: t.exact.unwrap_or(base.exact),
        }
    }

    /// The masked rectangles of `name`, in pixels of an image `size`.
    pub(crate) fn mask_for(&self, name: &str, size: (u32, u32)) -> Vec<Rect> {
        let (w, h) = (size.0 as f64, size.1 as f64);
        self.mask
            .iter()
            .filter(|m| m.files.as_deref().is_none_or(|g| glob_match(g, name)))
            .filter_map(|m| match (m.rect, m.fraction) {
                (Some(r), _) => Some(r),
                (None, Some([x, y, fw, fh])) => Some([
                    (x * w).floor() as u32,
                    (y * h).floor() as u32,
                    (fw * w).ceil() as u32,
                    (fh * h).ceil() as u32,
                ]),
                _ => None,
            })
            .collect()
    }
}

/// Whether `name` matches `pattern`, where `*` is any run of characters and `?` any one.
pub(crate) fn glob_match(pattern: &str, name: &str) -> bool {
    let (p, n): (Vec<char>, Vec<char>) = (pattern.chars().collect(), name.chars().collect());
    // Greedy with one backtrack point: the classic linear wildcard match.
    let (mut i, mut j, mut star, mut mark) = (0, 0, None, 0);
    while j < n.len() {
        if i < p.len() && (p[i] == '?' || p[i] == n[j]) {
            i += 1;
            j += 1;
        } else if i < p.len() && p[i] == '*' {
            star = Some(i);
            mark = j;
            i += 1;
        } else if let Some(s) = star {
            i = s + 1;
            mark += 1;
            j = mark;
        } else {
            return false;
        }
    }
    while i < p.len() && p[i] == '*' {
        i += 1;
    }
    i == p.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globs() {
        assert!(glob_match("frame_*.png", "frame_00012.png"));
        assert!(glob_match("*", "x"));
        assert!(glob_match("frame_0001?.png", "frame_00012.png"));
        assert!(!glob_match("frame_0001?.png", "frame_00112.png"));
        assert!(!glob_match("*.png", "a.apng.json"));
        assert!(glob_match("a*b*c", "aXXbYYc"));
        assert!(!glob_match("a*b*c", "aXXbYY"));
    }

    #[test]
    fn masks_and_tolerances_by_name() {
        let config: DiffConfig = toml::from_str(
            "[[mask]]\nrect = [0, 0, 10, 5]\n[[mask]]\nfiles = \"b*\"\nfraction = [0.5, 0.5, 0.5, 0.5]\n\
             [[tolerance]]\nfiles = \"b*\"\nflip_pixels = 99\n",
        )
        .unwrap();
        assert_eq!(config.mask_for("a.png", (100, 50)), vec![[0, 0, 10, 5]]);
        assert_eq!(
            config.mask_for("b.png", (100, 50)),
            vec![[0, 0, 10, 5], [50, 25, 50, 25]]
        );
        let base = Tolerance::default();
        assert_eq!(config.tolerance_for("b.png", &base).flip_pixels, Some(99));
        assert_eq!(config.tolerance_for("a.png", &base), base);
    }
}
