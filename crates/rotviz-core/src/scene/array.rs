//! A TOML array of exactly `N` values, for the scene's raw (serde) types.

use serde::Deserialize;

/// `N` values, exactly: serde's arrays from `toml` drop extra elements silently, so
/// `half_extents = [1, 1, 1, 4]` would lose its 4th value without a word.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Array<T, const N: usize>(pub [T; N]);

impl<'de, T: Deserialize<'de> + Copy + Default, const N: usize> Deserialize<'de> for Array<T, N> {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let values = Vec::<T>::deserialize(deserializer)?;
        if values.len() != N {
            return Err(serde::de::Error::custom(format!(
                "expected an array of {N} numbers, got {}",
                values.len()
            )));
        }
        let mut out = [T::default(); N];
        out.copy_from_slice(&values);
        Ok(Array(out))
    }
}

impl<T: schemars::JsonSchema, const N: usize> schemars::JsonSchema for Array<T, N> {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        format!("Array{N}_of_{}", T::schema_name()).into()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "type": "array",
            "items": generator.subschema_for::<T>(),
            "minItems": N,
            "maxItems": N,
        })
    }

    fn inline_schema() -> bool {
        true
    }
}
