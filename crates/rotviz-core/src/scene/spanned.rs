//! A value of the scene file with where it was written, for the scene's raw (serde) types, and
//! the reading context that turns a position into an error's line and column. Below both the
//! scene reader (`raw.rs`) and the motions' readers (`motion/`).

use serde::Deserialize;

use super::SceneError;
use super::array::Array;

/// Three numbers, exactly.
pub(super) type F3 = Array<f64, 3>;

/// `toml::Spanned`, which the schema describes as the value it holds (the span is where the
/// value was read, not part of the format).
#[derive(Debug, Clone)]
pub(super) struct S<T>(toml::Spanned<T>);

impl<T> S<T> {
    /// `value`, as if read at `span`.
    pub(super) fn new(span: std::ops::Range<usize>, value: T) -> S<T> {
        S(toml::Spanned::new(span, value))
    }
}

impl<T> std::ops::Deref for S<T> {
    type Target = toml::Spanned<T>;

    fn deref(&self) -> &toml::Spanned<T> {
        &self.0
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for S<T> {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        toml::Spanned::deserialize(deserializer).map(S)
    }
}

impl<T: schemars::JsonSchema> schemars::JsonSchema for S<T> {
    fn inline_schema() -> bool {
        T::inline_schema()
    }

    fn schema_name() -> std::borrow::Cow<'static, str> {
        T::schema_name()
    }

    fn schema_id() -> std::borrow::Cow<'static, str> {
        T::schema_id()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        T::json_schema(generator)
    }
}

/// The scene file being read: what its errors need to say where they are.
pub(super) struct Context<'a> {
    pub(super) source: &'a str,
    pub(super) origin: &'a str,
    /// The scene file's folder (meshes are read beside it).
    pub(super) folder: Option<&'a std::path::Path>,
    /// What the scene is read with but reads oddly, each at its line (`Scene::warnings`).
    pub(super) warnings: std::cell::RefCell<Vec<String>>,
}

/// Longest message kept whole: a 50 MB string value must not be echoed back in full.
const MAX_MESSAGE_CHARS: usize = 2000;

/// `message`, cut short if it is very long.
pub(super) fn clip(message: String) -> String {
    crate::text::clip(&message, MAX_MESSAGE_CHARS)
}

impl Context<'_> {
    pub(super) fn at(&self, offset: usize, message: impl Into<String>) -> SceneError {
        SceneError {
            over_budget: false,
            origin: self.origin.into(),
            position: Some(line_col(self.source, offset)),
            message: clip(message.into()),
        }
    }

    /// Keeps a warning about what starts at `offset`, at its line.
    pub(super) fn warn(&self, offset: usize, message: impl Into<String>) {
        let (line, column) = line_col(self.source, offset);
        let message = clip(message.into());
        self.warnings
            .borrow_mut()
            .push(format!("{}:{line}:{column}: {message}", self.origin));
    }

    pub(super) fn spanned<T>(&self, value: &S<T>, message: impl Into<String>) -> SceneError {
        self.at(value.span().start, message)
    }

    pub(super) fn finite<const N: usize>(
        &self,
        key: &str,
        value: &S<Array<f64, N>>,
    ) -> Result<[f64; N], SceneError> {
        for v in &value.get_ref().0 {
            if !v.is_finite() {
                return Err(self.spanned(
                    value,
                    format!(
                        "`{key}` must be finite, got {}",
                        crate::text::short_number(*v)
                    ),
                ));
            }
        }
        Ok(value.get_ref().0)
    }

    pub(super) fn positive(&self, key: &str, value: &S<f64>) -> Result<f64, SceneError> {
        let v = *value.get_ref();
        if !(v.is_finite() && v > 0.0) {
            return Err(self.spanned(
                value,
                format!("`{key}` must be a positive finite number, got {v:?}"),
            ));
        }
        Ok(v)
    }
}

/// 1-based line and column (in characters) of a byte offset.
pub(super) fn line_col(source: &str, offset: usize) -> (usize, usize) {
    let before = &source[..offset.min(source.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |s| s.chars().count()) + 1;
    (line, col)
}
