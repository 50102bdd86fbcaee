//! A log file where a scene is expected (`rotviz render flight.csv`): the scene that draws it,
//! which `rotviz scene LOG` prints to edit.

use std::path::Path;

use super::{Scene, SceneError};

/// The longest film a log given in place of a scene becomes (`Scene::for_log`), seconds.
pub const LOG_FILM_SECONDS: f64 = 20.0;

/// The scene that draws a log file, and what it chose.
#[derive(Debug, Clone)]
pub struct LogScene {
    /// The scene's text (`rotviz scene LOG` prints it).
    pub text: String,
    /// The scene.
    pub scene: Scene,
    /// Seconds of data a second of the film.
    pub speed: f64,
    /// Seconds from the log's first sample to its last.
    pub data_seconds: f64,
}

impl Scene {
    /// The scene that draws a log file given where a scene is expected (`rotviz render
    /// flight.csv`): a box body, the usual figure, the format's own conventions, and the whole
    /// log at a `speed` that makes it last at most [`LOG_FILM_SECONDS`]. `None` where `path`
    /// is not a log by its name (`.csv`, `.tum`, `.txt`, `.ulg`, `.mcap`, `.aem`).
    pub fn for_log(path: &Path) -> Option<Result<LogScene, SceneError>> {
        // By its name alone (CSV or EuRoC is told apart when the log is read).
        super::log_file::LogFormat::from_name(path, "")?;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let stem = path
            .file_stem()
            .map(|s| super::folder_name(&s.to_string_lossy()))
            .unwrap_or_else(|| "log".into());
        let folder = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => std::path::PathBuf::from("."),
        };
        let origin = path.display().to_string();
        let text = |speed: Option<f64>| {
            let mut text = format!(
                "# {name} drawn as rotviz draws a log given in place of a scene: edit and render this file.\n\
                 name = \"{stem}\"\n\n[body]\nhalf_extents = [0.6, 0.4, 0.15]\nmass = 1.0\n\n\
                 [motion]\ntype = \"recorded\"\nfile = {}\n",
                toml::Value::String(name.clone())
            );
            if let Some(speed) = speed {
                text += &format!(
                    "# seconds of data a second, so that the whole log lasts {LOG_FILM_SECONDS} s\nspeed = {speed:?}\n"
                );
            }
            text
        };
        let once = Self::parse_in(&text(None), &origin, &stem, &folder);
        Some(once.and_then(|scene| {
            let data_seconds = scene.duration;
            if data_seconds <= LOG_FILM_SECONDS {
                return Ok(LogScene {
                    text: text(None),
                    scene,
                    speed: 1.0,
                    data_seconds,
                });
            }
            let speed = data_seconds / LOG_FILM_SECONDS;
            let text = text(Some(speed));
            let scene = Self::parse_in(&text, &origin, &stem, &folder)?;
            Ok(LogScene {
                text,
                scene,
                speed,
                data_seconds,
            })
        }))
    }
}
