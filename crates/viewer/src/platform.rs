//! What the UI must know of the platform under it, given by the host: in a browser the keys F1 and F12 are
//! the browser's (help, developer tools), files are the file picker and downloads, and there is no ffmpeg to
//! record with or file system to open a sweep from.

/// The platform under the viewer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Platform {
    /// A desktop window: F1 help, F12 screenshot, files by path, recording through ffmpeg.
    #[default]
    Desktop,
    /// A browser page: H help, S screenshot, the file picker and downloads.
    Browser,
}

impl Platform {
    /// Whether it is a browser.
    pub fn is_browser(self) -> bool {
        self == Self::Browser
    }

    /// The help key and its name.
    pub fn help_key(self) -> (egui::Key, &'static str) {
        match self {
            Self::Desktop => (egui::Key::F1, "F1"),
            Self::Browser => (egui::Key::H, "H"),
        }
    }

    /// The screenshot key and its name.
    pub fn screenshot_key(self) -> (egui::Key, &'static str) {
        match self {
            Self::Desktop => (egui::Key::F12, "F12"),
            Self::Browser => (egui::Key::S, "S"),
        }
    }

    /// Whether the window can be recorded as a video (ffmpeg is a desktop program).
    pub fn can_record(self) -> bool {
        self == Self::Desktop
    }

    /// Whether a sweep can be opened from a path.
    pub fn opens_paths(self) -> bool {
        self == Self::Desktop
    }
}
