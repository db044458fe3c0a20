//! What every reader of a recording accepts, on the desktop and in the page alike: the bounds that keep reading
//! any file, however crafted, within a known time and memory, and that `simulate --out run.mcap` checks its
//! prediction against before it runs, so that every recording it writes opens everywhere.

/// Most bytes of a recording file (the page fetches no more; the desktop reads no more).
pub const FILE_LIMIT_BYTES: u64 = 512 << 20;
/// Most bytes one chunk may decompress to (this program's chunks hold about 1 MiB).
pub const CHUNK_LIMIT_BYTES: u64 = 64 << 20;
/// Most bytes all of a recording's records may take once decompressed, chunks and the rest together.
pub const DECOMPRESSED_LIMIT_BYTES: u64 = 512 << 20;
/// Most samples of one robot (2¹⁹: 128 MiB of rows; the byte limit stops this program's recordings at about
/// 200,000, each sample's messages taking over 2 KiB).
pub const SAMPLES_LIMIT: usize = 1 << 19;
/// Most steps a recording's scenario (and its second robot's) may take: every reader simulates them again,
/// so this bounds the time a recording costs to open (10⁷, 2.8 h at 1 ms).
pub const STEPS_LIMIT: u64 = 10_000_000;
/// Most bytes of one attachment (a scenario is at most 1 MiB, its metrics a few KiB).
pub const ATTACHMENT_LIMIT_BYTES: u64 = 4 << 20;
/// Most event messages (the scenario's events for each of two robots, and a divergence each).
pub const EVENT_MESSAGES_LIMIT: usize = 2 * crate::scenario::MAX_EVENTS + 2;
/// Most bytes `simulate` lets a recording's records take, as predicted before it runs: below
/// [`DECOMPRESSED_LIMIT_BYTES`] by the margin that the summary, indexes and compression may add.
pub const WRITE_LIMIT_BYTES: u64 = 448 << 20;
