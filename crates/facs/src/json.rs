//! Helpers that read the crate's JSON documents in two steps: syntax (line and column), then
//! structure (the path of the offending field), so every error says where it is.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::error::JsonError;

/// Parses text as JSON, reporting syntax errors with line and column.
pub(crate) fn parse_value(document: &'static str, text: &str) -> Result<Value, JsonError> {
    serde_json::from_str(text).map_err(|e| JsonError::Syntax {
        document,
        line: e.line(),
        column: e.column(),
        message: crate::error::clip_words(&e.to_string()),
    })
}

/// Largest file the crate's readers accept (JSON documents, OpenFace CSVs): 256 MiB.
pub(crate) const MAX_FILE_BYTES: u64 = 256 << 20;

/// Reads a regular file of at most [`MAX_FILE_BYTES`] as UTF-8 text (never a device, pipe or
/// folder, which could block or never end).
pub(crate) fn read_text(path: &Path) -> std::io::Result<String> {
    use std::io::Read;
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(std::io::Error::other(
            "not a regular file (a folder, device or pipe is never read)",
        ));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(std::io::Error::other(format!("larger than {MAX_FILE_BYTES} bytes")));
    }
    String::from_utf8(bytes).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text (at byte {})", e.utf8_error().valid_up_to()),
        )
    })
}

/// Reads a file to a string (see [`read_text`]), reporting the path on failure.
pub(crate) fn read_file(document: &'static str, path: &Path) -> Result<String, JsonError> {
    read_text(path).map_err(|source| JsonError::Io {
        document,
        path: path.to_path_buf(),
        source,
    })
}

/// Deserialises one value found at `path`, reporting serde's message under that path.
pub(crate) fn from_value<T: DeserializeOwned>(
    document: &'static str,
    path: &str,
    value: &Value,
) -> Result<T, JsonError> {
    T::deserialize(value).map_err(|e| field(document, path, e.to_string()))
}

/// A field error at `path`.
pub(crate) fn field(document: &'static str, path: &str, message: impl Into<String>) -> JsonError {
    JsonError::Field {
        document,
        path: if path.is_empty() {
            "(top level)".to_string()
        } else {
            crate::error::clip(path)
        },
        message: crate::error::clip_words(&message.into()),
    }
}

/// The object at `path`, or an error naming it.
pub(crate) fn object<'a>(
    document: &'static str,
    path: &str,
    value: &'a Value,
) -> Result<&'a serde_json::Map<String, Value>, JsonError> {
    value
        .as_object()
        .ok_or_else(|| field(document, path, format!("expected an object, found {}", kind(value))))
}

/// Rejects keys of `map` that are not in `allowed` (the hand-written twin of `deny_unknown_fields`).
pub(crate) fn deny_unknown(
    document: &'static str,
    path: &str,
    map: &serde_json::Map<String, Value>,
    allowed: &[&str],
) -> Result<(), JsonError> {
    match map.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(k) => Err(field(
            document,
            &join(path, k),
            format!("unknown field, expected one of {}", allowed.join(", ")),
        )),
        None => Ok(()),
    }
}

/// `path.key`, or `key` at the top level.
pub(crate) fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

/// A JSON type's name for messages.
pub(crate) fn kind(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}
