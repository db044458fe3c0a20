//! A fuzzer of recordings: valid recordings of this program mutated thousands of ways with fixed seeds (bytes
//! flipped, cut, repeated; records' lengths, claimed sizes, strings, offsets and indexes of the summary set to
//! extremes; chunks rewritten with their CRC made right, so that the mutation reaches past the checks), each
//! read by the reader every front end uses. No input may panic, take long or hold much memory: an allocator
//! that counts bytes in use measures the peak of each read. At most 60 s (fewer cases in a slow build).

mod common;
#[path = "support/mcap_craft.rs"]
mod mcap_craft;

use mcap_craft::{Craft, Item};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// The system allocator, counting the bytes in use and their peak.
struct Counting;

static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is passed on to the system allocator unchanged; the counters only observe it.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as the caller's contract for `alloc`.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = IN_USE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        // SAFETY: as the caller's contract for `dealloc`.
        unsafe { System.dealloc(p, layout) };
        IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
    }

    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: as the caller's contract for `realloc`.
        let q = unsafe { System.realloc(p, layout, new_size) };
        if !q.is_null() {
            if new_size >= layout.size() {
                let now = IN_USE.fetch_add(new_size - layout.size(), Ordering::Relaxed)
                    + (new_size - layout.size());
                PEAK.fetch_max(now, Ordering::Relaxed);
            } else {
                IN_USE.fetch_sub(layout.size() - new_size, Ordering::Relaxed);
            }
        }
        q
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// xorshift64*: fixed seeds, the same cases every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    /// A number a length field should never hold, or a plausible one.
    fn extreme(&mut self) -> u64 {
        const CHOICES: [u64; 10] = [
            0,
            1,
            7,
            u32::MAX as u64,
            u32::MAX as u64 + 1,
            u64::MAX,
            u64::MAX - 8,
            1 << 40,
            64 << 20,
            (64 << 20) + 1,
        ];
        if self.below(3) == 0 {
            self.next() % 100_000
        } else {
            CHOICES[self.below(CHOICES.len())]
        }
    }
}

/// Writes `value` little-endian at a random 8-, 4- or 2-byte field of `body`.
fn poke(rng: &mut Rng, body: &mut [u8]) {
    if body.is_empty() {
        return;
    }
    let value = rng.extreme();
    let width = [8, 4, 2, 1][rng.below(4)].min(body.len());
    let at = rng.below(body.len() - width + 1);
    body[at..at + width].copy_from_slice(&value.to_le_bytes()[..width]);
}

/// One mutant of `good` (a recording taken apart as `craft`).
fn mutant(rng: &mut Rng, good: &[u8], craft: &Craft) -> Vec<u8> {
    match rng.below(8) {
        // Bytes flipped anywhere (CRCs then stop most of them at the chunk).
        0 => {
            let mut bytes = good.to_vec();
            for _ in 0..1 + rng.below(8) {
                let at = rng.below(bytes.len());
                bytes[at] ^= 1 << rng.below(8);
            }
            bytes
        }
        // Cut, or a slice repeated.
        1 => {
            let mut bytes = good.to_vec();
            if rng.below(2) == 0 {
                bytes.truncate(rng.below(bytes.len()));
            } else {
                let at = rng.below(bytes.len());
                let len = rng.below(4096).min(bytes.len() - at);
                let copy = bytes[at..at + len].to_vec();
                let to = rng.below(bytes.len());
                bytes.splice(to..to, copy);
            }
            bytes
        }
        // A field of a top-level record (summary indexes included) set to an extreme.
        2 | 3 => {
            let mut c = craft.clone();
            let plain: Vec<usize> = (0..c.items.len())
                .filter(|&i| matches!(c.items[i], Item::Record(..)))
                .collect();
            let i = plain[rng.below(plain.len())];
            if let Item::Record(_, body) = &mut c.items[i] {
                poke(rng, body);
            }
            c.write("zstd")
        }
        // A field of a record inside a chunk, the chunk's sizes and CRC made right.
        4 | 5 => {
            let mut c = craft.clone();
            let chunks: Vec<usize> = (0..c.items.len())
                .filter(|&i| matches!(c.items[i], Item::Chunk { .. }))
                .collect();
            let i = chunks[rng.below(chunks.len())];
            if let Item::Chunk { records, .. } = &mut c.items[i] {
                let k = rng.below(records.len());
                poke(rng, &mut records[k].1);
                if rng.below(4) == 0 {
                    records[k].0 = rng.below(20) as u8;
                }
            }
            let compression = ["zstd", "lz4", ""][rng.below(3)];
            c.write(compression)
        }
        // A chunk's header (its claimed sizes, CRC, compression) set to an extreme.
        6 => {
            let bytes = craft.write("zstd");
            let mut c = Craft {
                items: mcap_craft::records(&bytes[8..bytes.len() - 8])
                    .into_iter()
                    .map(|(op, body)| Item::Record(op, body))
                    .collect(),
            };
            let chunks: Vec<usize> = (0..c.items.len())
                .filter(|&i| matches!(c.items[i], Item::Record(mcap_craft::CHUNK, _)))
                .collect();
            let i = chunks[rng.below(chunks.len())];
            if let Item::Record(_, body) = &mut c.items[i] {
                let header = body.len().min(48);
                poke(rng, &mut body[..header]);
            }
            c.write("zstd")
        }
        // Records of one kind removed, or one repeated.
        _ => {
            let mut c = craft.clone();
            let i = rng.below(c.items.len());
            if rng.below(2) == 0 {
                c.items.remove(i);
            } else {
                let copy = c.items[i].clone();
                c.items.insert(i, copy);
            }
            c.write("zstd")
        }
    }
}

#[test]
fn no_mutated_recording_panics_hangs_or_holds_much_memory() {
    let d = tempfile::tempdir().expect("dir");
    // A second robot and an event, so that every kind of message is there to be mutated.
    let pushed = d.path().join("pushed.toml");
    std::fs::write(
        &pushed,
        "name = \"pushed\"\n[sim]\nduration = 1.5\n[compare]\nset = { \"controller.adapt\" = false }\n\
         [[events]]\nat = 1.0\nlabel = \"push\"\nimpulse = [5.0, 0.0, 0.0]\n",
    )
    .expect("write");
    let pushed = pushed.to_str().expect("utf-8");
    let mut goods = Vec::new();
    for (name, args) in [
        (
            "one.mcap",
            &["-s", "paper-slope", "--set", "sim.duration=1"][..],
        ),
        ("two.mcap", &["-s", pushed, "--compare"][..]),
    ] {
        let path = d.path().join(name);
        common::ok(
            common::bin()
                .arg("simulate")
                .args(args)
                .arg("--out")
                .arg(&path)
                .output()
                .expect("runs"),
        );
        let bytes = std::fs::read(&path).expect("read");
        mecanum_mrac::recording::read::parse(&bytes).expect("the valid file reads");
        let craft = Craft::parse(&bytes);
        goods.push((bytes, craft));
    }
    let started = Instant::now();
    let budget = Duration::from_secs(50);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let (mut cases, mut read, mut slowest) = (0, 0, Duration::ZERO);
    let mut peak_bytes = 0;
    while cases < 20_000 && started.elapsed() < budget {
        let (good, craft) = &goods[cases % goods.len()];
        let bytes = mutant(&mut rng, good, craft);
        let base = IN_USE.load(Ordering::Relaxed);
        PEAK.store(base, Ordering::Relaxed);
        let t = Instant::now();
        let result = mecanum_mrac::recording::read::parse(&bytes);
        slowest = slowest.max(t.elapsed());
        peak_bytes = peak_bytes.max(PEAK.load(Ordering::Relaxed).saturating_sub(base));
        if let Err(e) = &result {
            // Every refusal is a sentence: no debug output, no empty reason.
            let text = mecanum_mrac::error_text(e);
            assert!(
                text.len() > 10 && !text.contains("Error {"),
                "case {cases}: {text}"
            );
        } else {
            read += 1;
        }
        cases += 1;
    }
    eprintln!(
        "{cases} mutants in {:.1} s ({read} read as valid), slowest {:.0} ms, peak {} MiB above the file",
        started.elapsed().as_secs_f64(),
        slowest.as_secs_f64() * 1e3,
        peak_bytes >> 20
    );
    assert!(cases >= 500, "only {cases} cases in the time");
    assert!(
        slowest < Duration::from_secs(5),
        "one read took {slowest:?}"
    );
    assert!(
        peak_bytes < 512 << 20,
        "one read held {} MiB",
        peak_bytes >> 20
    );
}
