//! The window recorded as a video: frames pushed into ffmpeg by the wall clock (a slow frame repeats, a fast
//! one is skipped), at 30 frames per second, from the window image.

use crate::gpu::Gpu;
use mecanum_io::output::video::VideoWriter;
use std::path::Path;
use web_time::Instant;

/// Frames per second of a recording of the window.
pub const RECORD_FPS: f64 = 30.0;

/// Why a recording stopped or could not start.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// No frame to take yet.
    #[error("no frame has been drawn yet to record")]
    NothingDrawn,
    /// The window's size is not the video's.
    #[error("the window changed size; recording stopped")]
    Resized,
    /// The window image could not be read back.
    #[error(transparent)]
    Readback(#[from] mecanum_render::offscreen::OffscreenError),
    /// ffmpeg or the file.
    #[error(transparent)]
    Video(#[from] mecanum_io::output::video::VideoError),
}

/// A recording in progress.
pub struct Recording {
    writer: VideoWriter,
    started: Instant,
    frames: u64,
    path: std::path::PathBuf,
}

impl Recording {
    /// Starts recording a `size` window into `path`.
    ///
    /// # Errors
    /// [`RecordError::Video`]: the extension, ffmpeg, the path.
    pub fn start(path: &Path, size: (u32, u32)) -> Result<Self, RecordError> {
        let writer = VideoWriter::start("record", path, size, RECORD_FPS)?;
        Ok(Self {
            writer,
            started: Instant::now(),
            frames: 0,
            path: path.to_path_buf(),
        })
    }

    /// Where the video goes.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Adds the frames due by now from the window image.
    ///
    /// # Errors
    /// [`RecordError`]: the window changed size, a readback or ffmpeg failed (the recording is then over).
    pub fn add(&mut self, gpu: &Gpu) -> Result<(), RecordError> {
        let due = (self.started.elapsed().as_secs_f64() * RECORD_FPS).floor() as u64 + 1;
        let Some(image) = gpu.compositor.window_image() else {
            return Err(RecordError::NothingDrawn);
        };
        if image.size() != self.writer.frame_size() {
            return Err(RecordError::Resized);
        }
        let rgb = image.read_rgb(&gpu.ctx)?;
        while self.frames < due {
            self.writer.push(&rgb)?;
            self.frames += 1;
        }
        Ok(())
    }

    /// Finishes the video.
    ///
    /// # Errors
    /// [`RecordError::Video`]: ffmpeg's failure, a video that is not whole.
    pub fn finish(self) -> Result<u64, RecordError> {
        let frames = self.frames;
        self.writer.finish()?;
        Ok(frames)
    }
}
