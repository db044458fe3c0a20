//! Recordings taken apart and put back together for the tests: a file as its records (chunks opened), edited,
//! and written again with every length and CRC made right, so that a test can hand the reader a file that is
//! well formed and wrong (an edited sample, a missing attachment, a bomb) or simply damaged.

#![allow(dead_code)]

use std::io::Read;

/// MCAP's magic.
pub const MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// Opcodes.
pub const HEADER: u8 = 0x01;
pub const FOOTER: u8 = 0x02;
pub const SCHEMA: u8 = 0x03;
pub const CHANNEL: u8 = 0x04;
pub const MESSAGE: u8 = 0x05;
pub const CHUNK: u8 = 0x06;
pub const MESSAGE_INDEX: u8 = 0x07;
pub const CHUNK_INDEX: u8 = 0x08;
pub const ATTACHMENT: u8 = 0x09;
pub const ATTACHMENT_INDEX: u8 = 0x0A;
pub const METADATA: u8 = 0x0C;
pub const DATA_END: u8 = 0x0F;

/// One top-level record: a plain one, or a chunk with its records.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// Opcode and body.
    Record(u8, Vec<u8>),
    /// A chunk: its time range and records (opcode, body), compression chosen when written.
    Chunk {
        start_ns: u64,
        end_ns: u64,
        records: Vec<(u8, Vec<u8>)>,
    },
}

/// A recording as records, between the two magics.
#[derive(Debug, Clone, PartialEq)]
pub struct Craft {
    pub items: Vec<Item>,
}

fn u16_at(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes(b[at..at + 2].try_into().expect("2 bytes"))
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(b[at..at + 4].try_into().expect("4 bytes"))
}

fn u64_at(b: &[u8], at: usize) -> u64 {
    u64::from_le_bytes(b[at..at + 8].try_into().expect("8 bytes"))
}

/// The records of `bytes` (opcode, body), framing only.
pub fn records(mut bytes: &[u8]) -> Vec<(u8, Vec<u8>)> {
    let mut out = Vec::new();
    while !bytes.is_empty() {
        let op = bytes[0];
        let len = u64_at(bytes, 1) as usize;
        out.push((op, bytes[9..9 + len].to_vec()));
        bytes = &bytes[9 + len..];
    }
    out
}

/// Appends a string (u32 length, bytes).
pub fn put_string(out: &mut Vec<u8>, s: &str) {
    out.extend_from_slice(&(s.len() as u32).to_le_bytes());
    out.extend_from_slice(s.as_bytes());
}

fn frame(out: &mut Vec<u8>, op: u8, body: &[u8]) {
    out.push(op);
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(body);
}

/// A chunk's body with `records` compressed by `compression` ("", "zstd", "lz4").
pub fn chunk_body(start_ns: u64, end_ns: u64, records: &[u8], compression: &str) -> Vec<u8> {
    let data = match compression {
        "" => records.to_vec(),
        "zstd" => {
            ruzstd::encoding::compress_to_vec(records, ruzstd::encoding::CompressionLevel::Fastest)
        }
        "lz4" => {
            let mut encoder = lz4_flex::frame::FrameEncoder::new(Vec::new());
            std::io::Write::write_all(&mut encoder, records).expect("lz4");
            encoder.finish().expect("lz4")
        }
        other => panic!("no compression {other}"),
    };
    chunk_body_raw(
        start_ns,
        end_ns,
        records.len() as u64,
        crc32fast::hash(records),
        compression,
        &data,
    )
}

/// A chunk's body as given: sizes and CRC claimed, data stored.
pub fn chunk_body_raw(
    start_ns: u64,
    end_ns: u64,
    uncompressed_size: u64,
    crc: u32,
    compression: &str,
    data: &[u8],
) -> Vec<u8> {
    let mut body = Vec::new();
    body.extend_from_slice(&start_ns.to_le_bytes());
    body.extend_from_slice(&end_ns.to_le_bytes());
    body.extend_from_slice(&uncompressed_size.to_le_bytes());
    body.extend_from_slice(&crc.to_le_bytes());
    put_string(&mut body, compression);
    body.extend_from_slice(&(data.len() as u64).to_le_bytes());
    body.extend_from_slice(data);
    body
}

/// An attachment's body, with its CRC.
pub fn attachment_body(name: &str, media_type: &str, data: &[u8]) -> Vec<u8> {
    let mut body = Vec::new();
    body.extend_from_slice(&0_u64.to_le_bytes());
    body.extend_from_slice(&0_u64.to_le_bytes());
    put_string(&mut body, name);
    put_string(&mut body, media_type);
    body.extend_from_slice(&(data.len() as u64).to_le_bytes());
    body.extend_from_slice(data);
    let crc = crc32fast::hash(&body);
    body.extend_from_slice(&crc.to_le_bytes());
    body
}

/// An attachment body's name and data.
pub fn attachment_parts(body: &[u8]) -> (String, Vec<u8>) {
    let name_len = u32_at(body, 16) as usize;
    let name = String::from_utf8(body[20..20 + name_len].to_vec()).expect("name");
    let at = 20 + name_len;
    let media_len = u32_at(body, at) as usize;
    let at = at + 4 + media_len;
    let len = u64_at(body, at) as usize;
    (name, body[at + 8..at + 8 + len].to_vec())
}

/// A metadata body: name and string map.
pub fn metadata_body(name: &str, values: &[(&str, &str)]) -> Vec<u8> {
    let mut map = Vec::new();
    for (k, v) in values {
        put_string(&mut map, k);
        put_string(&mut map, v);
    }
    let mut body = Vec::new();
    put_string(&mut body, name);
    body.extend_from_slice(&(map.len() as u32).to_le_bytes());
    body.extend_from_slice(&map);
    body
}

/// A message body: channel, sequence, times, data.
pub fn message_body(channel: u16, sequence: u32, log_time_ns: u64, data: &[u8]) -> Vec<u8> {
    let mut body = Vec::new();
    body.extend_from_slice(&channel.to_le_bytes());
    body.extend_from_slice(&sequence.to_le_bytes());
    body.extend_from_slice(&log_time_ns.to_le_bytes());
    body.extend_from_slice(&log_time_ns.to_le_bytes());
    body.extend_from_slice(data);
    body
}

impl Craft {
    /// Takes a file of this program apart (its chunks decompressed).
    pub fn parse(bytes: &[u8]) -> Self {
        assert!(
            bytes.starts_with(MAGIC) && bytes.ends_with(MAGIC),
            "a whole recording"
        );
        let inner = &bytes[8..bytes.len() - 8];
        let items = records(inner)
            .into_iter()
            .map(|(op, body)| {
                if op != CHUNK {
                    return Item::Record(op, body);
                }
                let start_ns = u64_at(&body, 0);
                let end_ns = u64_at(&body, 8);
                let size = u64_at(&body, 16) as usize;
                let name_len = u32_at(&body, 28) as usize;
                let compression =
                    String::from_utf8(body[32..32 + name_len].to_vec()).expect("name");
                let at = 32 + name_len;
                let len = u64_at(&body, at) as usize;
                let data = &body[at + 8..at + 8 + len];
                let plain = match compression.as_str() {
                    "" => data.to_vec(),
                    "zstd" => {
                        let mut out = Vec::new();
                        ruzstd::decoding::StreamingDecoder::new(data)
                            .expect("zstd")
                            .read_to_end(&mut out)
                            .expect("zstd");
                        out
                    }
                    other => panic!("chunk compressed with {other}"),
                };
                assert_eq!(plain.len(), size);
                Item::Chunk {
                    start_ns,
                    end_ns,
                    records: records(&plain),
                }
            })
            .collect();
        Self { items }
    }

    /// The file again, chunks compressed with `compression`.
    pub fn write(&self, compression: &str) -> Vec<u8> {
        let mut out = MAGIC.to_vec();
        for item in &self.items {
            match item {
                Item::Record(op, body) => frame(&mut out, *op, body),
                Item::Chunk {
                    start_ns,
                    end_ns,
                    records,
                } => {
                    let mut plain = Vec::new();
                    for (op, body) in records {
                        frame(&mut plain, *op, body);
                    }
                    frame(
                        &mut out,
                        CHUNK,
                        &chunk_body(*start_ns, *end_ns, &plain, compression),
                    );
                }
            }
        }
        out.extend_from_slice(MAGIC);
        out
    }

    /// The id of the channel on `topic`.
    pub fn channel(&self, topic: &str) -> u16 {
        self.all_records()
            .find_map(|(op, body)| {
                if op != CHANNEL {
                    return None;
                }
                let len = u32_at(body, 4) as usize;
                (&body[8..8 + len] == topic.as_bytes()).then(|| u16_at(body, 0))
            })
            .unwrap_or_else(|| panic!("no channel {topic}"))
    }

    /// Every record, chunks' records in place.
    pub fn all_records(&self) -> impl Iterator<Item = (u8, &Vec<u8>)> {
        self.items.iter().flat_map(|item| match item {
            Item::Record(op, body) => vec![(*op, body)],
            Item::Chunk { records, .. } => records.iter().map(|(op, b)| (*op, b)).collect(),
        })
    }

    /// Calls `edit` on every message of `channel` (its body: header and data), in file order, with its index.
    pub fn edit_messages(&mut self, channel: u16, mut edit: impl FnMut(usize, &mut Vec<u8>)) {
        let mut k = 0;
        for item in &mut self.items {
            if let Item::Chunk { records, .. } = item {
                for (op, body) in records.iter_mut() {
                    if *op == MESSAGE && u16_at(body, 0) == channel {
                        edit(k, body);
                        k += 1;
                    }
                }
            }
        }
    }

    /// Removes the attachment `name` (record and index).
    pub fn remove_attachment(&mut self, name: &str) {
        self.items.retain(|item| match item {
            Item::Record(ATTACHMENT, body) => attachment_parts(body).0 != name,
            _ => true,
        });
    }

    /// Replaces the data of attachment `name` (its CRC recomputed).
    pub fn replace_attachment(&mut self, name: &str, data: &[u8]) {
        for item in &mut self.items {
            if let Item::Record(ATTACHMENT, body) = item
                && attachment_parts(body).0 == name
            {
                *body = attachment_body(name, "application/octet-stream", data);
            }
        }
    }

    /// Replaces the body of the first metadata record.
    pub fn replace_metadata(&mut self, body: Vec<u8>) {
        for item in &mut self.items {
            if let Item::Record(METADATA, old) = item {
                *old = body;
                return;
            }
        }
    }
}

/// A message's data (after its 22-byte header).
pub fn message_data(body: &[u8]) -> &[u8] {
    &body[22..]
}
