//! The crate's error types: each says what was wrong and where (token and byte offset,
//! JSON field path or line and column, CSV line number).

use std::path::PathBuf;

use thiserror::Error;

/// `text` as it may appear in a message: at most 80 characters; longer text is cut and its
/// length noted, so hostile input (a 5 MB field, a 10k-term notation) is not echoed whole.
pub fn clip(text: &str) -> String {
    const KEEP: usize = 80;
    if text.chars().count() <= KEEP {
        return text.to_string();
    }
    let head: String = text.chars().take(KEEP - 20).collect();
    format!("{head}... ({} bytes in all)", text.len())
}

/// An error and its causes as one line: each cause said once (typed errors that print their
/// source already are not followed by it again), and words longer than 80 characters clipped
/// ([`clip_words`]), so a hostile input is never echoed whole. What the binaries print and the C
/// ABI's last-error message say.
pub fn one_line(error: &(dyn std::error::Error + 'static)) -> String {
    let mut text = String::new();
    let mut cause = Some(error);
    while let Some(e) = cause {
        let s = e.to_string();
        if !s.is_empty() && !text.contains(&s) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&s);
        }
        cause = e.source();
    }
    clip_words(&text)
}

/// A parser's message with every word longer than 80 characters clipped (see [`clip`]), at
/// most 600 characters in all.
pub fn clip_words(message: &str) -> String {
    let joined = message.split(' ').map(clip).collect::<Vec<_>>().join(" ");
    if joined.chars().count() <= 600 {
        joined
    } else {
        let head: String = joined.chars().take(580).collect();
        format!("{head}... ({} bytes in all)", message.len())
    }
}

/// A name that is not in a fixed vocabulary (muscle, action unit, emotion, blendshape, ...).
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("unknown {kind} `{name}`")]
pub struct UnknownName {
    /// What kind of name was expected.
    pub kind: &'static str,
    /// The text that was given.
    pub name: String,
}

/// An error in FACS notation such as `R1+2B+4C`. Offsets are byte offsets into the input.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum NotationError {
    /// The input holds no action unit at all.
    #[error("empty notation: no action unit given")]
    Empty,
    /// The input is longer than any notation can be (see [`crate::notation::MAX_NOTATION_BYTES`]).
    #[error("notation of {bytes} bytes: longer than the limit of {limit} (a notation scores each action at most once)")]
    TooLong {
        /// Its length in bytes.
        bytes: usize,
        /// The limit in bytes.
        limit: usize,
    },
    /// A `+` with nothing after it (or before it).
    #[error("dangling '+' at byte {offset}")]
    DanglingPlus {
        /// Byte offset of the `+`.
        offset: usize,
    },
    /// Two `+` with nothing between them.
    #[error("double '+' at byte {offset}")]
    DoublePlus {
        /// Byte offset of the second `+`.
        offset: usize,
    },
    /// A term that is not of the form `[L|R|U]number[A-E]` nor an emotion name.
    #[error("cannot read `{token}` at byte {offset}: {reason}")]
    BadToken {
        /// The term as written.
        token: String,
        /// Byte offset of the term.
        offset: usize,
        /// What was expected.
        reason: &'static str,
    },
    /// A number that is not a FACS code (e.g. 3).
    #[error("unknown action unit `{token}` at byte {offset}")]
    UnknownAu {
        /// The term as written.
        token: String,
        /// Byte offset of the term.
        offset: usize,
    },
    /// An intensity letter other than A-E.
    #[error("bad intensity in `{token}` at byte {offset}: use A, B, C, D or E")]
    BadIntensity {
        /// The term as written.
        token: String,
        /// Byte offset of the term.
        offset: usize,
    },
    /// A side prefix on a code FACS scores only bilaterally (e.g. `L26`, `R51`).
    #[error("`{token}` at byte {offset}: this action cannot be scored on one side")]
    NotUnilateral {
        /// The term as written.
        token: String,
        /// Byte offset of the term.
        offset: usize,
    },
    /// The same action unit scored twice on the same side.
    #[error("`{token}` at byte {offset} repeats `{first}`")]
    Duplicate {
        /// The repeating term.
        token: String,
        /// Byte offset of the repeating term.
        offset: usize,
        /// The earlier term for the same action.
        first: String,
    },
    /// Two codes of which FACS allows only one (51+52, 61+62, 26+27, ...).
    #[error("`{token}` at byte {offset} excludes `{other}`: score only one of them")]
    MutuallyExclusive {
        /// The later term.
        token: String,
        /// Byte offset of the later term.
        offset: usize,
        /// The earlier, excluding term.
        other: String,
    },
    /// Two actions that cannot happen together on one face (e.g. 5 with 43).
    #[error("`{token}` at byte {offset} contradicts `{other}`: {reason}")]
    Contradictory {
        /// The later term.
        token: String,
        /// Byte offset of the later term.
        offset: usize,
        /// The earlier term.
        other: String,
        /// Why they cannot co-occur.
        reason: &'static str,
    },
}

/// An error reading one of the crate's JSON documents (muscle table, intensity scale, timeline).
#[derive(Debug, Error)]
pub enum JsonError {
    /// The file could not be read.
    #[error("cannot read {document} file {}: {source}", path.display())]
    Io {
        /// Which document was being read.
        document: &'static str,
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The text is not JSON.
    #[error("{document}: JSON syntax error at line {line}, column {column}: {message}")]
    Syntax {
        /// Which document was being read.
        document: &'static str,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the JSON reader said.
        message: String,
    },
    /// The JSON is well formed but a field is missing, unknown or has a bad value.
    #[error("{document}: field `{path}`: {message}")]
    Field {
        /// Which document was being read.
        document: &'static str,
        /// Where in the document, e.g. `events[2].apex_start` or `aus."12"[0].muscle`.
        path: String,
        /// What is wrong there.
        message: String,
    },
}

/// An error reading an OpenFace CSV file. Lines are 1-based; the header is line 1.
#[derive(Debug, Error)]
pub enum OpenFaceError {
    /// The file could not be read.
    #[error("cannot read OpenFace file {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// There is no header line.
    #[error("OpenFace CSV is empty: no header line")]
    Empty,
    /// A column the reader needs is not in the header.
    #[error("OpenFace CSV header lacks the `{column}` column")]
    MissingColumn {
        /// The column name.
        column: &'static str,
    },
    /// The header has more columns than the reader accepts.
    #[error("OpenFace CSV header has {found} columns, more than the limit of {limit}")]
    TooManyColumns {
        /// Columns in the header.
        found: usize,
        /// The limit.
        limit: usize,
    },
    /// A column appears twice in the header.
    #[error("OpenFace CSV header names `{column}` twice")]
    DuplicateColumn {
        /// The column name.
        column: String,
    },
    /// A data line has a different number of fields from the header.
    #[error("line {line}: {found} fields, the header has {expected}")]
    FieldCount {
        /// 1-based line number.
        line: usize,
        /// Fields in the header.
        expected: usize,
        /// Fields on this line.
        found: usize,
    },
    /// A field cannot be read as the number its column holds.
    #[error("line {line}, column `{column}`: cannot read `{value}` ({reason})")]
    BadValue {
        /// 1-based line number.
        line: usize,
        /// The column's header name.
        column: String,
        /// The field as written.
        value: String,
        /// What was expected.
        reason: &'static str,
    },
}

/// An error reading a muscle-status CSV row back.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum StatusError {
    /// The row has a different number of fields from [`crate::muscle_status_csv_header`].
    #[error("muscle status row has {found} fields, expected {expected}")]
    FieldCount {
        /// Fields expected.
        expected: usize,
        /// Fields found.
        found: usize,
    },
    /// A field is not a number in [0, 1].
    #[error("muscle status column `{column}`: `{value}` is not an activation in [0, 1]")]
    BadValue {
        /// The channel name.
        column: String,
        /// The field as written.
        value: String,
    },
    /// A serialised status names a channel that does not exist.
    #[error("unknown muscle status channel `{0}`")]
    UnknownChannel(String),
}

/// An invalid timeline event or track built in code.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum TimelineError {
    /// An event's times are not finite, negative, or out of order.
    #[error("event for AU {au}: {reason}")]
    InvalidEvent {
        /// The event's action unit number.
        au: u8,
        /// What is wrong.
        reason: &'static str,
    },
    /// A track's samples are not in strictly increasing time or not finite.
    #[error("track for AU {au}: {reason}")]
    InvalidTrack {
        /// The track's action unit number.
        au: u8,
        /// What is wrong.
        reason: &'static str,
    },
}

/// A timeline file ([`crate::load_timeline`]) that could not be read or parsed.
#[derive(Debug, Error)]
pub enum LoadError {
    /// The file could not be read: missing, not a regular file (a folder, device or pipe is never
    /// read), larger than [`crate::MAX_TIMELINE_FILE_BYTES`], or not UTF-8 text.
    #[error("{}: cannot read", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// An OpenFace CSV that does not parse.
    #[error("{}", path.display())]
    OpenFace {
        /// The file.
        path: PathBuf,
        /// What is wrong and where.
        #[source]
        source: OpenFaceError,
    },
    /// A facs JSON timeline that does not parse.
    #[error("{}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// What is wrong and where.
        #[source]
        source: JsonError,
    },
}
