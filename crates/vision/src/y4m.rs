//! A YUV4MPEG2 (Y4M) stream reader, so that any video reaches the camera processor through
//! `ffmpeg -i clip.mp4 -f yuv4mpegpipe -` without a native video library.
//!
//! It reads 8-bit 4:2:0 (`C420`, `C420jpeg`, `C420paldv`, `C420mpeg2`, the default), 4:2:2 and
//! 4:4:4 (`C422`, `C444`) and greyscale (`Cmono`) streams and converts each frame to RGB with
//! BT.601's studio-range matrix.

use std::io::{BufRead, Read};

/// What is wrong with a Y4M stream.
#[derive(Debug, thiserror::Error)]
pub enum Y4mError {
    /// Reading failed.
    #[error("reading the stream: {0}")]
    Io(#[from] std::io::Error),
    /// The stream does not start with a Y4M header.
    #[error("not a YUV4MPEG2 stream (it starts with {found:?}, not \"YUV4MPEG2 \")")]
    NotY4m {
        /// What it starts with.
        found: String,
    },
    /// A header parameter is missing or bad.
    #[error("the Y4M header's {what}: {detail}")]
    Header {
        /// Which parameter.
        what: &'static str,
        /// What is wrong.
        detail: String,
    },
    /// A frame does not start with `FRAME`.
    #[error("frame {frame}: expected a FRAME line, found {found:?}")]
    FrameMarker {
        /// The frame's index (from 0).
        frame: usize,
        /// What was there.
        found: String,
    },
    /// The stream ends inside a frame.
    #[error("frame {frame} is cut short: {got} of {expected} bytes")]
    Truncated {
        /// The frame's index (from 0).
        frame: usize,
        /// Bytes read.
        got: usize,
        /// Bytes a frame has.
        expected: usize,
    },
}

/// Longest header line read (the parameters are a few dozen bytes).
const MAX_LINE: usize = 4096;
/// Largest frame side accepted (8K is 7680).
const MAX_SIDE: u32 = 16_384;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Chroma {
    /// Chroma planes subsampled by (x, y).
    Sub(u32, u32),
    Mono,
}

/// A Y4M stream's frames, one RGB image at a time.
pub struct Y4mReader<R> {
    input: R,
    /// Frame width, pixels.
    pub width: u32,
    /// Frame height, pixels.
    pub height: u32,
    /// Frames per second (numerator, denominator), 25:1 where the header does not say.
    pub fps: (u32, u32),
    chroma: Chroma,
    index: usize,
    buf: Vec<u8>,
}

fn read_line<R: BufRead>(input: &mut R) -> Result<Option<String>, Y4mError> {
    let mut line = Vec::new();
    let n = input.by_ref().take(MAX_LINE as u64).read_until(b'\n', &mut line)?;
    if n == 0 {
        return Ok(None);
    }
    if line.last() == Some(&b'\n') {
        line.pop();
    }
    Ok(Some(String::from_utf8_lossy(&line).into_owned()))
}

impl<R: BufRead> Y4mReader<R> {
    /// Reads the stream's header.
    pub fn new(mut input: R) -> Result<Self, Y4mError> {
        let line = read_line(&mut input)?.unwrap_or_default();
        let Some(params) = line.strip_prefix("YUV4MPEG2 ") else {
            return Err(Y4mError::NotY4m {
                found: line.chars().take(16).collect(),
            });
        };
        let (mut width, mut height, mut fps, mut chroma) = (None, None, (25, 1), Chroma::Sub(2, 2));
        let side = |what: &'static str, v: &str| -> Result<u32, Y4mError> {
            v.parse::<u32>()
                .ok()
                .filter(|&s| s > 0 && s <= MAX_SIDE)
                .ok_or_else(|| Y4mError::Header {
                    what,
                    detail: format!("{v:?} is not a size from 1 to {MAX_SIDE}"),
                })
        };
        for p in params.split_ascii_whitespace() {
            let (tag, v) = p.split_at(1);
            match tag {
                "W" => width = Some(side("width", v)?),
                "H" => height = Some(side("height", v)?),
                "F" => {
                    let bad = || Y4mError::Header {
                        what: "frame rate",
                        detail: format!("{v:?} is not N:D with both above 0"),
                    };
                    let (n, d) = v.split_once(':').ok_or_else(bad)?;
                    let (n, d) = (
                        n.parse::<u32>().map_err(|_| bad())?,
                        d.parse::<u32>().map_err(|_| bad())?,
                    );
                    if n == 0 || d == 0 {
                        return Err(bad());
                    }
                    fps = (n, d);
                }
                "C" => {
                    chroma = match v {
                        "420" | "420jpeg" | "420paldv" | "420mpeg2" => Chroma::Sub(2, 2),
                        "422" => Chroma::Sub(2, 1),
                        "444" => Chroma::Sub(1, 1),
                        "mono" => Chroma::Mono,
                        other => {
                            return Err(Y4mError::Header {
                                what: "colour space",
                                detail: format!(
                                    "C{other} is not read (8-bit 420, 422, 444 or mono; ask ffmpeg for -pix_fmt yuv420p)"
                                ),
                            });
                        }
                    }
                }
                _ => {}
            }
        }
        let width = width.ok_or(Y4mError::Header {
            what: "width",
            detail: "no W parameter".into(),
        })?;
        let height = height.ok_or(Y4mError::Header {
            what: "height",
            detail: "no H parameter".into(),
        })?;
        Ok(Self {
            input,
            width,
            height,
            fps,
            chroma,
            index: 0,
            buf: Vec::new(),
        })
    }

    fn chroma_size(&self) -> (usize, usize) {
        match self.chroma {
            Chroma::Sub(sx, sy) => (self.width.div_ceil(sx) as usize, self.height.div_ceil(sy) as usize),
            Chroma::Mono => (0, 0),
        }
    }

    /// The next frame as RGB (three bytes a pixel, rows top to bottom), or `None` at the end.
    pub fn next_frame(&mut self) -> Result<Option<Vec<u8>>, Y4mError> {
        let Some(line) = read_line(&mut self.input)? else {
            return Ok(None);
        };
        if !line.starts_with("FRAME") {
            return Err(Y4mError::FrameMarker {
                frame: self.index,
                found: line.chars().take(16).collect(),
            });
        }
        let (w, h) = (self.width as usize, self.height as usize);
        let (cw, ch) = self.chroma_size();
        let expected = w * h + 2 * cw * ch;
        self.buf.resize(expected, 0);
        let mut got = 0;
        while got < expected {
            let n = self.input.read(&mut self.buf[got..])?;
            if n == 0 {
                return Err(Y4mError::Truncated {
                    frame: self.index,
                    got,
                    expected,
                });
            }
            got += n;
        }
        self.index += 1;
        let (y, uv) = self.buf.split_at(w * h);
        let (u, v) = uv.split_at(cw * ch);
        let mut rgb = Vec::with_capacity(w * h * 3);
        for row in 0..h {
            for col in 0..w {
                let luma = 1.164 * (f32::from(y[row * w + col]) - 16.0);
                let (cb, cr) = match self.chroma {
                    Chroma::Sub(sx, sy) => {
                        let k = (row / sy as usize) * cw + col / sx as usize;
                        (f32::from(u[k]) - 128.0, f32::from(v[k]) - 128.0)
                    }
                    Chroma::Mono => (0.0, 0.0),
                };
                let px = [luma + 1.596 * cr, luma - 0.392 * cb - 0.813 * cr, luma + 2.017 * cb];
                rgb.extend(px.map(|c| c.round().clamp(0.0, 255.0) as u8));
            }
        }
        Ok(Some(rgb))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stream(header: &str, frames: &[Vec<u8>]) -> Vec<u8> {
        let mut s = format!("YUV4MPEG2 {header}\n").into_bytes();
        for f in frames {
            s.extend_from_slice(b"FRAME\n");
            s.extend_from_slice(f);
        }
        s
    }

    #[test]
    fn a_420_stream_becomes_rgb_frames() {
        // 4 x 2 pixels: luma 16 (black) on the left half, 235 (white) on the right; grey chroma.
        let frame: Vec<u8> = [16, 16, 235, 235, 16, 16, 235, 235]
            .into_iter()
            .chain([128; 4])
            .collect();
        let data = stream("W4 H2 F30000:1001 Ip A1:1 C420jpeg", &[frame.clone(), frame]);
        let mut r = Y4mReader::new(&data[..]).expect("header");
        assert_eq!((r.width, r.height, r.fps), (4, 2, (30000, 1001)));
        for _ in 0..2 {
            let rgb = r.next_frame().expect("frame").expect("a frame");
            assert_eq!(&rgb[..3], &[0, 0, 0]);
            assert_eq!(&rgb[6..9], &[255, 255, 255]);
        }
        assert!(r.next_frame().expect("end").is_none());
    }

    #[test]
    fn bad_streams_are_typed_errors() {
        assert!(matches!(Y4mReader::new(&b"RIFF...."[..]), Err(Y4mError::NotY4m { .. })));
        assert!(matches!(
            Y4mReader::new(&b"YUV4MPEG2 W4 C420\n"[..]),
            Err(Y4mError::Header { what: "height", .. })
        ));
        assert!(matches!(
            Y4mReader::new(&b"YUV4MPEG2 W4 H2 C420p10\n"[..]),
            Err(Y4mError::Header {
                what: "colour space",
                ..
            })
        ));
        let cut = stream("W4 H2", &[vec![0; 5]]);
        let mut r = Y4mReader::new(&cut[..]).expect("header");
        assert!(matches!(
            r.next_frame(),
            Err(Y4mError::Truncated {
                frame: 0,
                got: 5,
                expected: 12
            })
        ));
    }
}
