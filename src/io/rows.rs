//! CSV records read fast: a plain line (no quote, no carriage return) is split at its commas
//! directly, and from the first line that needs the full CSV grammar on, the `csv` crate reads
//! the rest. Records, their line numbers and the skipped empty lines are those the `csv` crate
//! gives for the whole input (default dialect: comma, double quote, `\n`, `\r` or `\r\n` ending
//! a record, empty lines skipped), only several times cheaper on the plain files tools write.

use std::io::{Chain, Cursor, Read};
use std::ops::Range;

use crate::error::SlipError;

/// Bytes asked of the input at a time: few system calls, flat memory.
const READ_BYTES: usize = 1 << 20;

/// One record as read: its fields are `bytes[range]` for each of `fields`.
pub(crate) struct Record<'a> {
    /// The line the `csv` crate reports for the record.
    pub line: u64,
    pub bytes: &'a [u8],
    pub fields: &'a [Range<usize>],
    /// The fields are `bytes` split at its commas, and none holds a quote or line break, so
    /// `bytes` is also the record as the `csv` crate writes it.
    pub plain: bool,
    /// `bytes` is ASCII (so valid UTF-8); `false` says nothing.
    pub ascii: bool,
}

/// Reads the records of a CSV input one after another.
pub(crate) struct RecordReader<R: Read> {
    plain: Plain<R>,
    /// Set from the first line that is not plain on.
    csv: Option<Csv<R>>,
    fields: Vec<Range<usize>>,
}

/// The input while every line so far was plain.
struct Plain<R> {
    /// `None` once handed to the `csv` crate.
    input: Option<R>,
    buffer: Vec<u8>,
    /// Unread bytes are `buffer[start..end]`.
    start: usize,
    end: usize,
    eof: bool,
    /// `buffer[start..plain_until]` holds no quote and no carriage return; `plain_until` is
    /// the first of them after, or the end of what has been searched.
    plain_until: usize,
    /// Line breaks consumed so far.
    newlines: u64,
    /// The line of the next record: the `csv` crate counts the lines up to the end of the
    /// previous record, not the empty lines after it.
    next_line: u64,
}

/// The rest of the input, from the first line that is not plain, read by the `csv` crate.
struct Csv<R: Read> {
    reader: csv::Reader<Chain<Cursor<Vec<u8>>, R>>,
    record: csv::ByteRecord,
    /// Lines before the part the `csv` crate reads.
    line_offset: u64,
    /// The line of its first record (whose position the crate gives as 1).
    first_line: Option<u64>,
}

fn read_error(e: std::io::Error) -> SlipError {
    SlipError::io("input", e)
}

impl<R: Read> RecordReader<R> {
    pub fn new(input: R) -> Self {
        RecordReader {
            plain: Plain {
                input: Some(input),
                buffer: vec![0; READ_BYTES],
                start: 0,
                end: 0,
                eof: false,
                plain_until: 0,
                newlines: 0,
                next_line: 1,
            },
            csv: None,
            fields: Vec::new(),
        }
    }

    /// The next record, or `None` at the end of the input.
    pub fn next_record(&mut self) -> Result<Option<Record<'_>>, SlipError> {
        if self.csv.is_none() {
            match self.plain.next_line(&mut self.fields)? {
                None => return Ok(None),
                Some(Line::Plain(range, ascii)) => {
                    let plain = &mut self.plain;
                    let bytes = &plain.buffer[range];
                    let line = plain.next_line;
                    plain.next_line = plain.newlines + 1;
                    return Ok(Some(Record {
                        line,
                        bytes,
                        fields: &self.fields,
                        plain: true,
                        ascii,
                    }));
                }
                Some(Line::Quoted(start)) => self.csv = Some(self.plain.hand_over(start)),
            }
        }
        let csv = self.csv.as_mut().expect("set above");
        if !csv
            .reader
            .read_byte_record(&mut csv.record)
            .map_err(|e| read_error(e.into()))?
        {
            return Ok(None);
        }
        let relative = csv.record.position().map_or(1, |p| p.line());
        let line = csv.first_line.take().unwrap_or(csv.line_offset + relative);
        self.fields.clear();
        self.fields
            .extend((0..csv.record.len()).filter_map(|i| csv.record.range(i)));
        Ok(Some(Record {
            line,
            bytes: csv.record.as_slice(),
            fields: &self.fields,
            plain: false,
            ascii: false,
        }))
    }
}

/// A non-empty line of the plain input.
enum Line {
    /// Its bytes in the buffer, without the line break, and whether they are ASCII (`false`:
    /// unknown).
    Plain(Range<usize>, bool),
    /// It starts at this offset in the buffer and holds a quote or carriage return: the
    /// `csv` crate must read from here on.
    Quoted(usize),
}

impl<R: Read> Plain<R> {
    /// The next non-empty line, and for a plain one its fields in `fields` (relative to the
    /// line's start).
    fn next_line(&mut self, fields: &mut Vec<Range<usize>>) -> Result<Option<Line>, SlipError> {
        loop {
            let unread = &self.buffer[self.start..self.end];
            let (end, ascii) = split_line(unread, fields);
            let (len, consumed) = match end {
                Some(i) => (i, i + 1),
                None if self.eof => (unread.len(), unread.len()),
                None => {
                    self.fill()?;
                    continue;
                }
            };
            if consumed == 0 {
                return Ok(None);
            }
            let range = self.start..self.start + len;
            if self.quoted(&range) {
                return Ok(Some(Line::Quoted(range.start)));
            }
            self.start += consumed;
            self.newlines += u64::from(consumed > len);
            if len > 0 {
                return Ok(Some(Line::Plain(range, ascii)));
            }
        }
    }

    /// Whether `line` of the buffer holds a quote or a carriage return: one search of the
    /// buffer serves all the lines up to the next such byte.
    fn quoted(&mut self, line: &Range<usize>) -> bool {
        if line.end > self.plain_until {
            let from = self.plain_until.max(line.start);
            self.plain_until = memchr::memchr2(b'"', b'\r', &self.buffer[from..self.end])
                .map_or(self.end, |i| from + i);
        }
        self.plain_until < line.end
    }

    /// The `csv` crate reading the rest of the input from `start` in the buffer on.
    fn hand_over(&mut self, start: usize) -> Csv<R> {
        let rest = self.buffer[start..self.end].to_vec();
        self.buffer = Vec::new();
        let input = self.input.take().expect("present until handed over");
        Csv {
            reader: csv::ReaderBuilder::new()
                .has_headers(false)
                .flexible(true)
                .from_reader(Cursor::new(rest).chain(input)),
            record: csv::ByteRecord::new(),
            line_offset: self.newlines,
            first_line: Some(self.next_line),
        }
    }

    /// Reads more input after the unread bytes, making room for a line longer than the buffer.
    fn fill(&mut self) -> Result<(), SlipError> {
        self.buffer.copy_within(self.start..self.end, 0);
        self.plain_until = self.plain_until.saturating_sub(self.start);
        self.end -= self.start;
        self.start = 0;
        if self.end == self.buffer.len() {
            self.buffer.resize(2 * self.buffer.len(), 0);
        }
        let input = self.input.as_mut().expect("present until handed over");
        loop {
            match input.read(&mut self.buffer[self.end..]) {
                Ok(0) => self.eof = true,
                Ok(n) => self.end += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(read_error(e)),
            }
            return Ok(());
        }
    }
}

/// Splits the line at the start of `bytes` at its commas into `fields` (ranges in `bytes`)
/// and returns the index of its line break, or `None` when `bytes` holds none (the fields then
/// cover all of `bytes`), and whether the line is ASCII (`false`: unknown). Sixteen bytes at a
/// time (SSE2, on x86-64), then eight: commas and line breaks are found, and the bytes' high
/// bits gathered, in one pass, instead of one search for the line break, another for the
/// commas and a third that checks the encoding.
fn split_line(bytes: &[u8], fields: &mut Vec<Range<usize>>) -> (Option<usize>, bool) {
    const ONES: u64 = 0x0101_0101_0101_0101;
    const LOW: u64 = 0x7F7F_7F7F_7F7F_7F7F;
    // The high bit of every zero byte of `v`: exact, since no sum carries between bytes.
    let zeros = |v: u64| !(((v & LOW) + LOW) | v) & !LOW;
    fields.clear();
    let mut start = 0;
    let mut i = 0;
    // Every byte read so far OR-ed together (the last block may reach past the line).
    let mut seen = 0u64;
    let end = 'line: {
        #[cfg(target_arch = "x86_64")]
        while let Some(block) = bytes.get(i..i + 16) {
            use std::arch::x86_64::{
                _mm_cmpeq_epi8, _mm_loadu_si128, _mm_movemask_epi8, _mm_or_si128, _mm_set1_epi8,
            };
            // SAFETY: x86-64 has SSE2; the load reads the 16 bytes of `block`.
            let (hits, high) = unsafe {
                let x = _mm_loadu_si128(block.as_ptr().cast());
                let breaks = _mm_or_si128(
                    _mm_cmpeq_epi8(x, _mm_set1_epi8(b',' as i8)),
                    _mm_cmpeq_epi8(x, _mm_set1_epi8(b'\n' as i8)),
                );
                (_mm_movemask_epi8(breaks), _mm_movemask_epi8(x))
            };
            seen |= u64::from(high != 0) << 7;
            // Bit k of `hits` is byte i + k.
            if let Some(j) = split_at(bytes, i, hits as u64, 0, &mut start, fields) {
                break 'line Some(j);
            }
            i += 16;
        }
        while let Some(word) = bytes.get(i..i + 8) {
            let x = u64::from_le_bytes(word.try_into().expect("eight bytes"));
            seen |= x;
            let hits = zeros(x ^ (ONES * u64::from(b','))) | zeros(x ^ (ONES * u64::from(b'\n')));
            // Bit 8k + 7 of `hits` is byte i + k.
            if let Some(j) = split_at(bytes, i, hits, 3, &mut start, fields) {
                break 'line Some(j);
            }
            i += 8;
        }
        for (j, &b) in bytes.iter().enumerate().skip(i) {
            seen |= u64::from(b);
            match b {
                b',' => {
                    fields.push(start..j);
                    start = j + 1;
                }
                b'\n' => {
                    fields.push(start..j);
                    break 'line Some(j);
                }
                _ => {}
            }
        }
        fields.push(start..bytes.len());
        None
    };
    (end, seen & !LOW == 0)
}

/// Ends a field at each comma among `hits`, the commas and line breaks of a block at `base`
/// (byte `base + (k >> scale)` for bit `k`), up to a line break, whose index it returns.
#[inline]
fn split_at(
    bytes: &[u8],
    base: usize,
    mut hits: u64,
    scale: u32,
    start: &mut usize,
    fields: &mut Vec<Range<usize>>,
) -> Option<usize> {
    while hits != 0 {
        let j = base + (hits.trailing_zeros() >> scale) as usize;
        fields.push(*start..j);
        if bytes[j] == b'\n' {
            return Some(j);
        }
        *start = j + 1;
        hits &= hits - 1;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Every record with its line, fields and plainness, read by ours from `input` handed
    /// over in pieces of `piece` bytes (to cross buffer refills).
    fn ours(input: &[u8], piece: usize) -> Vec<(u64, Vec<Vec<u8>>)> {
        struct Pieces<'a>(&'a [u8], usize);
        impl Read for Pieces<'_> {
            fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
                let n = self.0.len().min(self.1).min(buf.len());
                buf[..n].copy_from_slice(&self.0[..n]);
                self.0 = &self.0[n..];
                Ok(n)
            }
        }
        let mut reader = RecordReader::new(Pieces(input, piece));
        let mut out = Vec::new();
        while let Some(r) = reader.next_record().unwrap() {
            let fields: Vec<Vec<u8>> = r
                .fields
                .iter()
                .map(|f| r.bytes[f.clone()].to_vec())
                .collect();
            if r.ascii {
                assert!(r.bytes.is_ascii(), "{:?} is said to be ASCII", r.bytes);
            }
            if r.plain {
                assert_eq!(
                    r.bytes,
                    fields.join(&b','),
                    "a plain record is its fields joined"
                );
            }
            out.push((r.line, fields));
        }
        out
    }

    fn csv_crate(input: &[u8]) -> Vec<(u64, Vec<Vec<u8>>)> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(input);
        let mut record = csv::ByteRecord::new();
        let mut out = Vec::new();
        while reader.read_byte_record(&mut record).unwrap() {
            let line = record.position().unwrap().line();
            out.push((line, record.iter().map(<[u8]>::to_vec).collect()));
        }
        out
    }

    #[test]
    fn lines_are_counted_as_the_csv_crate_counts_them() {
        for input in [
            &b"h,i\n\n\n1,2\n\n3,4"[..],
            b"\n\nh,i\n1,2\n",
            b"h,i\n1,2\n\n\n\"a\nb\",2\n\n3,4\n",
            b"h,i\r\n1,2\r\n\r\n3,4\r\n",
            b"h,i\n1,2\n\n\r\n3,4\n",
            b"",
            b"\n\n",
            b"h",
        ] {
            for piece in [1, 3, 1000] {
                assert_eq!(ours(input, piece), csv_crate(input), "{input:?}");
            }
        }
    }

    /// [`split_line`]'s line end and fields found one byte at a time.
    fn naive_split(bytes: &[u8]) -> (Option<usize>, Vec<Range<usize>>) {
        let end = bytes.iter().position(|&b| b == b'\n');
        let line = &bytes[..end.unwrap_or(bytes.len())];
        let mut fields = Vec::new();
        let mut start = 0;
        for (j, &b) in line.iter().enumerate() {
            if b == b',' {
                fields.push(start..j);
                start = j + 1;
            }
        }
        fields.push(start..line.len());
        (end, fields)
    }

    /// [`split_line`] of `bytes` against [`naive_split`]. The ASCII flag promises only one
    /// direction: `true` means the line is ASCII. `false` may also come from a byte after the
    /// line break in the same block (every byte of a block is looked at), so it is checked only
    /// where nothing but ASCII was read: an input all ASCII is flagged, which is what lets the
    /// caller skip the UTF-8 check on the common input.
    fn check_split(bytes: &[u8]) {
        // Left over from an earlier line: cleared first.
        let mut fields = vec![3..7; 5];
        let (end, ascii) = split_line(bytes, &mut fields);
        let (naive_end, naive_fields) = naive_split(bytes);
        assert_eq!((end, &fields), (naive_end, &naive_fields), "{bytes:?}");
        let line = &bytes[..end.unwrap_or(bytes.len())];
        if ascii {
            assert!(line.is_ascii(), "{bytes:?}: said to be ASCII");
        }
        if bytes.is_ascii() {
            assert!(ascii, "{bytes:?}: all ASCII, not flagged");
        }
    }

    /// Every input up to 48 bytes long with its first line break at each offset or none (so
    /// at 7, 8, 15, 16, 17, 23, 24, 31, 32, 33 and a last line without one of 15, 16, 17
    /// bytes: each side of the 16-byte and 8-byte blocks and in the tail after them) and one
    /// byte 0x80 or 0xff at each offset or none, inside the line (which is then not ASCII) or
    /// after its break, in the same block or later; around commas of three patterns.
    #[test]
    fn split_line_finds_the_fields_and_line_break_a_byte_search_finds() {
        let patterns: [&[u8]; 3] = [b"a", b",", b"ab,c,,defg,h,ij,kl,mno,"];
        for pattern in patterns {
            for len in 0..=48 {
                let base: Vec<u8> = pattern.iter().copied().cycle().take(len).collect();
                for newline in (0..len).map(Some).chain([None]) {
                    for high in (0..len).map(Some).chain([None]) {
                        for value in [0x80, 0xff] {
                            let mut bytes = base.clone();
                            if let Some(i) = newline {
                                bytes[i] = b'\n';
                            }
                            if let Some(i) = high {
                                bytes[i] = value;
                            }
                            check_split(&bytes);
                            if high.is_some_and(|i| newline.is_none_or(|n| i < n)) {
                                let mut fields = Vec::new();
                                assert!(!split_line(&bytes, &mut fields).1, "{bytes:?}");
                            }
                        }
                    }
                }
            }
        }
    }

    proptest! {
        #[test]
        fn records_are_those_of_the_csv_crate(
            input in proptest::collection::vec(
                proptest::sample::select(&b"a1,,\n\n\"\r \xff"[..]), 0..200),
            piece in 1usize..64,
        ) {
            prop_assert_eq!(ours(&input, piece), csv_crate(&input));
        }
    }
}
