//! Progress bars for long stages (loading, rigging, frames, baking): indicatif's bar on a
//! terminal, plain lines at most every few seconds elsewhere (a log file, CI), nothing when quiet.

use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle, TermLike};

/// Shortest time between two plain progress lines.
pub const PLAIN_LINE_INTERVAL: Duration = Duration::from_secs(5);

/// A bar of `len` steps labelled `what` on stderr: drawn in place on a terminal, printed as
/// plain lines (the first at once, then at most one per [`PLAIN_LINE_INTERVAL`] when it has
/// changed) when stderr is not a terminal, hidden when `quiet`.
pub fn bar(len: usize, what: &str, quiet: bool) -> ProgressBar {
    use std::io::IsTerminal;
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = if std::io::stderr().is_terminal() {
        ProgressBar::new(len as u64)
    } else {
        let plain = PlainLines { last: Mutex::new(None) };
        ProgressBar::with_draw_target(
            Some(len as u64),
            ProgressDrawTarget::term_like_with_hz(Box::new(plain), 1),
        )
    };
    pb.set_style(
        ProgressStyle::with_template("{msg:>10} [{bar:30}] {pos}/{len} {elapsed_precise}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}

/// Whether a plain line `line` is due after the last one printed (`None`: none yet).
fn due(last: Option<&(Instant, String)>, line: &str, now: Instant) -> bool {
    last.is_none_or(|(at, text)| now.duration_since(*at) >= PLAIN_LINE_INTERVAL && text != line)
}

/// indicatif's drawing turned into plain stderr lines (no cursor movement, no escapes).
#[derive(Debug)]
struct PlainLines {
    last: Mutex<Option<(Instant, String)>>,
}

impl TermLike for PlainLines {
    fn width(&self) -> u16 {
        100
    }
    fn move_cursor_up(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_down(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_right(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn move_cursor_left(&self, _: usize) -> std::io::Result<()> {
        Ok(())
    }
    fn write_line(&self, s: &str) -> std::io::Result<()> {
        let line = s.trim();
        if line.is_empty() {
            return Ok(());
        }
        let mut last = self.last.lock().unwrap_or_else(|p| p.into_inner());
        let now = Instant::now();
        if due(last.as_ref(), line, now) {
            eprintln!("{line}");
            *last = Some((now, line.to_string()));
        }
        Ok(())
    }
    fn write_str(&self, s: &str) -> std::io::Result<()> {
        self.write_line(s)
    }
    fn clear_line(&self) -> std::io::Result<()> {
        Ok(())
    }
    fn flush(&self) -> std::io::Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_lines_print_the_first_then_changes_at_most_every_interval() {
        let t0 = Instant::now();
        assert!(due(None, "frames 0/10", t0));
        let last = (t0, "frames 0/10".to_string());
        assert!(!due(Some(&last), "frames 1/10", t0 + Duration::from_secs(1)));
        assert!(!due(Some(&last), "frames 0/10", t0 + PLAIN_LINE_INTERVAL));
        assert!(due(Some(&last), "frames 5/10", t0 + PLAIN_LINE_INTERVAL));
    }
}
