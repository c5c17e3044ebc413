//! Where an animation goes: an animated GIF written to a temporary file and renamed at the end,
//! or a numbered PNG sequence written into a temporary folder and moved next to the named file at
//! the end. On any failure nothing is left behind (what was written or moved is removed).

use super::palette::{GifPalette, TRANSPARENT, delta};
use crate::{Error, Result};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// What a file name asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputKind {
    /// `*.gif`: one animated GIF (looping).
    Gif,
    /// `*.png`: `STEM_0001.png`, `STEM_0002.png`, … next to the named file.
    PngSequence,
}

impl OutputKind {
    /// The kind of `path` by its extension (`.gif` or `.png`, any case); anything else is an
    /// [`Error::Input`].
    pub fn of(path: &Path) -> Result<OutputKind> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("gif") => Ok(OutputKind::Gif),
            Some("png") => Ok(OutputKind::PngSequence),
            _ => Err(Error::input(
                path.display().to_string(),
                "expected a file name ending in .gif (animated GIF) or .png (numbered PNG sequence)",
            )),
        }
    }
}

/// Checks `path` before any work: a `.gif`/`.png` name, not a directory, in an existing
/// directory.
pub fn check_output(path: &Path) -> Result<OutputKind> {
    let kind = OutputKind::of(path)?;
    let shown = path.display().to_string();
    if path.is_dir() {
        return Err(Error::input(shown, "is a directory, expected a file name"));
    }
    let dir = parent(path);
    if !dir.is_dir() {
        return Err(Error::input(
            shown,
            format!(
                "cannot write there: directory {} does not exist",
                dir.display()
            ),
        ));
    }
    Ok(kind)
}

fn parent(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

fn io_err(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.display().to_string(),
        source,
    }
}

/// A temporary name next to `path`, unique in this process.
fn temporary(path: &Path, what: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    parent(path).join(format!(
        ".{name}.{what}{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ))
}

/// The names of a PNG sequence of `n` frames for `path` (`STEM_0001.png` …, at least four
/// digits).
pub fn sequence_names(path: &Path, n: usize) -> Vec<PathBuf> {
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    let digits = n.to_string().len().max(4);
    (1..=n)
        .map(|k| parent(path).join(format!("{stem}_{k:0digits$}.png")))
        .collect()
}

/// Time spent per stage, s (summed over the frames).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Scene building, rendering and readback to RGBA.
    pub render_s: f64,
    /// Caption drawing.
    pub caption_s: f64,
    /// Learning the palette and mapping the frames to it (GIF only).
    pub quantize_s: f64,
    /// LZW (GIF) or PNG encoding and writing.
    pub encode_s: f64,
}

/// An open output: frames are pushed in order, then [`Sink::finish`] or [`Sink::abort`].
pub enum Sink {
    /// An animated GIF being written to a temporary file.
    Gif {
        /// The final path.
        path: PathBuf,
        /// The temporary file.
        tmp: PathBuf,
        /// The file, until the encoder takes it on the first frame.
        file: Option<BufWriter<std::fs::File>>,
        /// The encoder and the palette (made on the first frame).
        enc: Option<Box<(gif::Encoder<BufWriter<std::fs::File>>, GifPalette)>>,
        /// Frames per second (for the delays).
        fps: f64,
        /// Frames written.
        written: usize,
        /// Index buffer, reused.
        idx: Vec<u8>,
        /// The previous frame's indices (what the GIF shows before this frame).
        prev: Vec<u8>,
        /// The changed part of the frame, reused.
        part: Vec<u8>,
    },
    /// A PNG sequence being written into a temporary folder.
    Png {
        /// The final names.
        names: Vec<PathBuf>,
        /// The temporary folder.
        tmp: PathBuf,
        /// Frames written.
        written: usize,
    },
}

impl Sink {
    /// Opens the output for `n` frames of `path` at `fps` (creating the temporary file or
    /// folder now, so an unwritable place fails before any rendering).
    pub fn create(path: &Path, n: usize, fps: f64) -> Result<Sink> {
        match check_output(path)? {
            OutputKind::Gif => {
                let tmp = temporary(path, "tmp");
                let file = std::fs::File::create(&tmp).map_err(|e| io_err(&tmp, e))?;
                Ok(Sink::Gif {
                    path: path.to_path_buf(),
                    tmp,
                    file: Some(BufWriter::with_capacity(1 << 20, file)),
                    enc: None,
                    fps,
                    written: 0,
                    idx: Vec::new(),
                    prev: Vec::new(),
                    part: Vec::new(),
                })
            }
            OutputKind::PngSequence => {
                let tmp = temporary(path, "frames");
                std::fs::create_dir(&tmp).map_err(|e| io_err(&tmp, e))?;
                Ok(Sink::Png {
                    names: sequence_names(path, n),
                    tmp,
                    written: 0,
                })
            }
        }
    }

    /// Adds the next frame (`w × h` RGBA8); adds its time to `times`.
    pub fn push(&mut self, w: u32, h: u32, rgba: &[u8], times: &mut StageTimes) -> Result<()> {
        match self {
            Sink::Gif {
                tmp,
                file,
                enc,
                fps,
                written,
                idx,
                prev,
                part,
                ..
            } => {
                let gif_err =
                    |e: gif::EncodingError| Error::input(tmp.display().to_string(), e.to_string());
                let t0 = Instant::now();
                if enc.is_none() {
                    let palette = GifPalette::learn(rgba);
                    let f = file
                        .take()
                        .ok_or_else(|| Error::input("gif", "file already closed"))?;
                    let (gw, gh) = (dim(w)?, dim(h)?);
                    let mut e = gif::Encoder::new(f, gw, gh, palette.rgb()).map_err(gif_err)?;
                    e.set_repeat(gif::Repeat::Infinite).map_err(gif_err)?;
                    *enc = Some(Box::new((e, palette)));
                }
                let (e, palette) = &mut **enc
                    .as_mut()
                    .ok_or_else(|| Error::input("gif", "no encoder"))?;
                palette.index_frame(rgba, idx);
                let t1 = Instant::now();
                times.quantize_s += (t1 - t0).as_secs_f64();
                // Delays in 1/100 s, rounded so that their sum follows the frame clock.
                let k = *written as f64;
                let delay = (100.0 * (k + 1.0) / *fps).round() - (100.0 * k / *fps).round();
                // After the first frame only the changed rectangle is stored, its unchanged
                // pixels transparent (kept from the previous frame): smaller, faster to encode.
                let (left, top, fw, fh, buffer, transparent) = if *written == 0 {
                    (0, 0, w as usize, h as usize, idx.as_slice(), None)
                } else {
                    let (x, y, rw, rh) = delta(prev, idx, w as usize, part);
                    (x, y, rw, rh, part.as_slice(), Some(TRANSPARENT))
                };
                let frame = gif::Frame {
                    left: dim(left as u32)?,
                    top: dim(top as u32)?,
                    width: dim(fw as u32)?,
                    height: dim(fh as u32)?,
                    delay: delay.clamp(1.0, 65535.0) as u16,
                    transparent,
                    dispose: gif::DisposalMethod::Keep,
                    buffer: std::borrow::Cow::Borrowed(buffer),
                    ..Default::default()
                };
                e.write_frame(&frame).map_err(gif_err)?;
                std::mem::swap(prev, idx);
                times.encode_s += t1.elapsed().as_secs_f64();
                *written += 1;
                Ok(())
            }
            Sink::Png {
                names,
                tmp,
                written,
            } => {
                let t0 = Instant::now();
                let name = names
                    .get(*written)
                    .and_then(|p| p.file_name())
                    .ok_or_else(|| Error::input("png sequence", "more frames than announced"))?;
                let png = crate::render::offscreen::encode_png(w, h, rgba)?;
                let p = tmp.join(name);
                std::fs::write(&p, png).map_err(|e| io_err(&p, e))?;
                times.encode_s += t0.elapsed().as_secs_f64();
                *written += 1;
                Ok(())
            }
        }
    }

    /// Completes the output: renames the GIF, or moves the PNG frames next to the named file.
    /// Returns the files written.
    pub fn finish(mut self) -> Result<Vec<PathBuf>> {
        // On failure, dropping `self` removes what is left ([`Sink::abort`]).
        self.try_finish()
    }

    fn try_finish(&mut self) -> Result<Vec<PathBuf>> {
        match self {
            Sink::Gif { path, tmp, enc, .. } => {
                let (e, _) = *enc
                    .take()
                    .ok_or_else(|| Error::input("animation", "no frame was rendered"))?;
                let mut w = e
                    .into_inner()
                    .map_err(|e| Error::input(tmp.display().to_string(), e.to_string()))?;
                w.flush().map_err(|e| io_err(tmp, e))?;
                drop(w);
                std::fs::rename(&*tmp, &*path).map_err(|e| io_err(path, e))?;
                Ok(vec![path.clone()])
            }
            Sink::Png {
                names,
                tmp,
                written,
            } => {
                if *written != names.len() {
                    return Err(Error::input(
                        "png sequence",
                        format!("{written} of {} frames written", names.len()),
                    ));
                }
                let mut moved = Vec::with_capacity(names.len());
                for name in names.iter() {
                    let from = tmp.join(name.file_name().unwrap_or_default());
                    if let Err(e) = std::fs::rename(&from, name) {
                        for m in &moved {
                            let _ = std::fs::remove_file(m);
                        }
                        return Err(io_err(name, e));
                    }
                    moved.push(name.clone());
                }
                let _ = std::fs::remove_dir(&*tmp);
                Ok(moved)
            }
        }
    }

    /// Removes everything written so far (the temporary file or folder).
    pub fn abort(&mut self) {
        match self {
            Sink::Gif { tmp, enc, file, .. } => {
                enc.take();
                file.take();
                let _ = std::fs::remove_file(&*tmp);
            }
            Sink::Png { tmp, .. } => {
                let _ = std::fs::remove_dir_all(&*tmp);
            }
        }
    }
}

impl Drop for Sink {
    /// An output dropped before [`Sink::finish`] (an error, a panic) leaves nothing behind; after
    /// it, the temporary names are gone already and this does nothing.
    fn drop(&mut self) {
        self.abort();
    }
}

fn dim(v: u32) -> Result<u16> {
    u16::try_from(v)
        .map_err(|_| Error::input("size", format!("{v} px is over the GIF limit of 65535")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_and_sequence_names() {
        assert_eq!(
            OutputKind::of(Path::new("a/b.GIF")).unwrap(),
            OutputKind::Gif
        );
        assert_eq!(
            OutputKind::of(Path::new("b.png")).unwrap(),
            OutputKind::PngSequence
        );
        assert!(OutputKind::of(Path::new("b.mp4")).is_err());
        assert!(OutputKind::of(Path::new("b")).is_err());
        let n = sequence_names(Path::new("out/walk.png"), 3);
        assert_eq!(n[0], Path::new("out/walk_0001.png"));
        assert_eq!(n[2], Path::new("out/walk_0003.png"));
        let n = sequence_names(Path::new("w.png"), 12345);
        assert_eq!(n[0], Path::new("./w_00001.png"));
    }

    #[test]
    fn an_aborted_sequence_leaves_nothing() {
        let d = std::env::temp_dir().join(format!("halfstep-anim-sink-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        for name in ["a.png", "a.gif"] {
            let mut s = Sink::create(&d.join(name), 2, 25.0).unwrap();
            let mut t = StageTimes::default();
            s.push(2, 2, &[200; 16], &mut t).unwrap();
            // One frame of two: finishing the sequence fails; the GIF is aborted by hand.
            if name.ends_with(".png") {
                assert!(s.finish().is_err());
            } else {
                s.abort();
            }
            assert_eq!(
                std::fs::read_dir(&d).unwrap().count(),
                0,
                "{name}: left files"
            );
        }
        let _ = std::fs::remove_dir_all(&d);
    }
}
