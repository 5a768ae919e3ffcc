//! IMU log text formats: a streaming parser for delimited text and the CSV writer (bytes in and
//! out; no file I/O here).
//!
//! rotalign's own CSV is optional leading comment lines (`#`, kept as metadata), one header row,
//! then one row per sample. Columns (any order, names case-insensitive):
//!
//! | column | meaning | unit |
//! |---|---|---|
//! | `t` | end of the sample interval (t_{k−1}, t_k] | s |
//! | `dthx`, `dthy`, `dthz` | angle increments Δθ in the IMU frame (right-front-up) | rad |
//! | `dvx`, `dvy`, `dvz` | velocity increments Δv in the IMU frame | m/s |
//! | `theta` (optional) | encoder angle at t | rad |
//!
//! The header `t,wx,wy,wz,vx,vy,vz` written by PSINS-made tools is accepted as an alias
//! (w = angle increments, v = velocity increments, same units). Columns with other names (a
//! temperature, an unnamed pandas index) are skipped without being read and listed in
//! [`ParsedLog::ignored`].
//!
//! Other text logs are read by the same parser through a [`TextFormat`]: the user's own column
//! names ([`HeaderSpec::Named`]), or no header row at all with a slot per column position
//! ([`HeaderSpec::Positional`]: KF-GINS, PSINS `.imu`), other comment characters, a number of
//! preamble rows returned as text (the PSINS header rows), and the delimiter (comma, semicolon,
//! tab or runs of blanks), detected from the header (or first) row unless given. The parser is
//! fed the file in chunks ([`TextParser::feed`]), so a log is never held as text and as arrays
//! at once; each chunk's complete rows are split across the rayon pool.
//!
//! Every value read must be a finite number; errors name the source, the line, the column and
//! what was expected, in one line.
//!
//! Writing uses the shortest round-trip representation of each float (`ryu`), so identical logs
//! give identical bytes and `parse_csv(write_csv(log))` restores every value bit for bit.
//!
//! API: [`TextParser`] (with [`TextFormat`]) → [`ParsedLog`], [`parse_csv`], [`write_csv`],
//! [`CANONICAL_HEADER`], [`SLOTS`].

use crate::error::{CoreError, CoreResult};
use crate::truth::ImuLog;
use rayon::prelude::*;

/// The header rotalign writes, with the optional column in brackets.
pub const CANONICAL_HEADER: &str = "t,dthx,dthy,dthz,dvx,dvy,dvz[,theta]";
/// The PSINS-made alias header.
const ALIAS_HEADER: &str = "t,wx,wy,wz,vx,vy,vz";
/// Canonical names of the value slots, in slot order.
pub const SLOTS: [&str; 8] = ["t", "dthx", "dthy", "dthz", "dvx", "dvy", "dvz", "theta"];
/// PSINS alias names of slots 1..=6.
const ALIASES: [&str; 6] = ["wx", "wy", "wz", "vx", "vy", "vz"];
const THETA: usize = 7;
/// Below this many data bytes one thread is faster than splitting.
const PARALLEL_MIN_BYTES: usize = 1 << 18;
/// Rows per chunk when writing in parallel.
const WRITE_CHUNK_ROWS: usize = 1 << 14;

/// What separates the fields of a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Delimiter {
    /// One byte: `,`, `;` or a tab (blanks around a field are trimmed).
    Byte(u8),
    /// One or more blanks (spaces or tabs); leading blanks are skipped.
    Blanks,
}

impl Delimiter {
    /// The delimiter a header (or first) row uses: comma, else semicolon, else tab, else blanks.
    pub fn detect(line: &str) -> Self {
        [b',', b';', b'\t'].into_iter().find(|&d| line.as_bytes().contains(&d)).map_or(Self::Blanks, Self::Byte)
    }
    /// Its name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Self::Byte(b',') => "comma",
            Self::Byte(b';') => "semicolon",
            Self::Byte(b'\t') => "tab",
            Self::Byte(_) => "delimiter",
            Self::Blanks => "blank",
        }
    }
    fn split(self, line: &str) -> Vec<&str> {
        match self {
            Self::Byte(d) => line.split(char::from(d)).map(str::trim).collect(),
            Self::Blanks => line.split_ascii_whitespace().collect(),
        }
    }
}

/// How the columns of a text log are named.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum HeaderSpec {
    /// A header row with rotalign's names or the PSINS alias; other names are ignored.
    #[default]
    Default,
    /// A header row; the user's names (case-insensitive) for slots ([`SLOTS`] indices); every
    /// other column is ignored.
    Named(Vec<(String, usize)>),
    /// No header row: column i fills slot `slots[i]` (`None`: ignored).
    Positional(Vec<Option<usize>>),
}

/// The shape of a text log.
#[derive(Clone, Debug, PartialEq)]
pub struct TextFormat {
    /// How columns are named.
    pub header: HeaderSpec,
    /// The field delimiter; `None` detects it from the header (or first) row.
    pub delimiter: Option<Delimiter>,
    /// Bytes that start a comment line before the header (or first sample).
    pub comment_chars: Vec<u8>,
    /// Non-comment rows before the header (or first sample), returned as text.
    pub preamble_rows: usize,
    /// Whether the log must have a `t` column (a PSINS `.imu` has none: t follows from its
    /// header).
    pub need_t: bool,
}

impl Default for TextFormat {
    fn default() -> Self {
        Self { header: HeaderSpec::Default, delimiter: None, comment_chars: vec![b'#'], preamble_rows: 0, need_t: true }
    }
}

/// A parsed log with its metadata.
#[derive(Clone, Debug, PartialEq)]
pub struct ParsedLog {
    /// The samples; `t_start` is `t[0] − (t[1] − t[0])` (a regular log's first interval). `t` is
    /// empty when the format has no time column.
    pub log: ImuLog,
    /// Number of sample rows.
    pub rows: usize,
    /// Text of the leading comment lines, without the comment character and one following
    /// space.
    pub comments: Vec<String>,
    /// The preamble rows ([`TextFormat::preamble_rows`]), as written.
    pub preamble: Vec<String>,
    /// 1-based line number of each preamble row.
    pub preamble_lines: Vec<usize>,
    /// Header names as written in the file (empty without a header row).
    pub columns: Vec<String>,
    /// Names of the columns that were skipped (`""` for an unnamed column).
    pub ignored: Vec<String>,
    /// The delimiter used.
    pub delimiter: Delimiter,
    /// 1-based line number of the line before the first sample (the header row when there is
    /// one); sample i is on line `header_line + 1 + i`.
    pub header_line: usize,
}

impl ParsedLog {
    /// 1-based line number of sample `row` (0-based).
    pub fn line_of_row(&self, row: usize) -> usize {
        self.header_line + 1 + row
    }
}

/// What the header says: for each file column, the slot it fills (None: skipped).
#[derive(Clone, Debug)]
struct Header {
    slots: Vec<Option<usize>>,
    names: Vec<String>,
    has: [bool; 8],
    delimiter: Delimiter,
}

fn slot_names(slots: &[Option<usize>]) -> Vec<String> {
    slots.iter().map(|s| s.map_or_else(|| "(ignored)".to_string(), |s| SLOTS[s].to_string())).collect()
}

fn parse_header(line: &str, format: &TextFormat, delimiter: Delimiter, at: &str) -> CoreResult<Header> {
    let names: Vec<String> = delimiter.split(line).into_iter().map(str::to_string).collect();
    if names.iter().any(|n| !n.is_empty()) && names.iter().all(|n| n.is_empty() || n.parse::<f64>().is_ok()) {
        return Err(CoreError::data(
            at,
            format!("expected a header row {CANONICAL_HEADER}, got numbers (add the header)"),
        ));
    }
    let mut slots = Vec::with_capacity(names.len());
    let mut has = [false; 8];
    let mut uses_alias = false;
    for name in &names {
        let lower = name.to_ascii_lowercase();
        let slot = match &format.header {
            HeaderSpec::Named(map) => map.iter().find(|(n, _)| n.to_ascii_lowercase() == lower).map(|&(_, s)| s),
            _ => SLOTS.iter().position(|s| *s == lower).or_else(|| {
                let a = ALIASES.iter().position(|s| *s == lower)?;
                uses_alias = true;
                Some(a + 1)
            }),
        };
        if let Some(s) = slot {
            if has[s] {
                return Err(CoreError::data(at, format!("duplicate column '{name}'")));
            }
            has[s] = true;
        }
        slots.push(slot);
    }
    let first = usize::from(!format.need_t);
    if let Some(missing) = (first..THETA).find(|&s| !has[s]) {
        let found = names.join(",");
        let msg = match &format.header {
            HeaderSpec::Named(map) => {
                let want = map.iter().find(|&&(_, s)| s == missing).map_or("", |(n, _)| n.as_str());
                if want.is_empty() {
                    format!("the column map names no column for {} (found columns {found})", SLOTS[missing])
                } else {
                    format!("missing column '{want}' for {} (found columns {found})", SLOTS[missing])
                }
            }
            _ => {
                let (name, expected) = if uses_alias && missing > 0 {
                    (ALIASES[missing - 1], ALIAS_HEADER)
                } else {
                    (SLOTS[missing], CANONICAL_HEADER)
                };
                format!("missing column {name} (expected header {expected}; found columns {found})")
            }
        };
        return Err(CoreError::data(at, msg));
    }
    Ok(Header { slots, names, has, delimiter })
}

fn positional_header(slots: &[Option<usize>], format: &TextFormat, delimiter: Delimiter) -> CoreResult<Header> {
    let mut has = [false; 8];
    for s in slots.iter().flatten() {
        if *s >= SLOTS.len() || has[*s] {
            return Err(CoreError::invalid("text format", "each slot at most once, below 8"));
        }
        has[*s] = true;
    }
    let first = usize::from(!format.need_t);
    if (first..THETA).any(|s| !has[s]) {
        return Err(CoreError::invalid("text format", "a column for each of t (when needed), dthx..dvz"));
    }
    Ok(Header { slots: slots.to_vec(), names: slot_names(slots), has, delimiter })
}

/// Columns of one chunk of rows.
#[derive(Default)]
struct Columns {
    rows: usize,
    t: Vec<f64>,
    dtheta: Vec<[f64; 3]>,
    dv: Vec<[f64; 3]>,
    theta: Vec<f64>,
}

impl Columns {
    fn with_capacity(n: usize, header: &Header) -> Self {
        let cap = |on: bool| if on { Vec::with_capacity(n) } else { Vec::new() };
        Self {
            rows: 0,
            t: cap(header.has[0]),
            dtheta: Vec::with_capacity(n),
            dv: Vec::with_capacity(n),
            theta: cap(header.has[THETA]),
        }
    }
    fn append(&mut self, mut other: Columns) {
        self.rows += other.rows;
        self.t.append(&mut other.t);
        self.dtheta.append(&mut other.dtheta);
        self.dv.append(&mut other.dv);
        self.theta.append(&mut other.theta);
    }
}

/// A row error inside a chunk: the 0-based line within the chunk, the column (if one), and
/// the message.
struct RowError {
    line_in_chunk: usize,
    column: Option<usize>,
    message: String,
}

/// Parse one number field; the error says what was expected and what was found.
fn parse_field(field: &[u8]) -> Result<f64, String> {
    let f = field.trim_ascii();
    let shown = || String::from_utf8_lossy(f).into_owned();
    let s = std::str::from_utf8(f).map_err(|_| format!("expected a number, got '{}'", shown()))?;
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("expected a finite number, got '{s}'")),
        Err(_) if s.is_empty() => Err("expected a number, got an empty field".to_string()),
        Err(_) => Err(format!("expected a number, got '{s}'")),
    }
}

fn is_blank(b: u8) -> bool {
    b == b' ' || b == b'\t' || b == b'\r'
}

/// Where a field ends: `(end of the field text, start of the next field, row ended)`.
#[inline(always)]
/// `BLANKS`: fields are separated by runs of blanks; else by the byte `b`.
fn field_end<const BLANKS: bool>(chunk: &[u8], mut i: usize, b: u8) -> (usize, usize, bool) {
    let len = chunk.len();
    if BLANKS {
        while i < len && !is_blank(chunk[i]) && chunk[i] != b'\n' {
            i += 1;
        }
        let end = i;
        while i < len && is_blank(chunk[i]) {
            i += 1;
        }
        (end, i + usize::from(i < len && chunk[i] == b'\n'), i >= len || chunk[i] == b'\n')
    } else {
        while i < len && chunk[i] != b && chunk[i] != b'\n' {
            i += 1;
        }
        (i, i + 1, i >= len || chunk[i] == b'\n')
    }
}

/// Fast path for one field at `chunk[i..]`: a finite number, optionally between blanks, that
/// ends at the delimiter, a newline or the end of the chunk. Returns the value and
/// `(next field start, row ended)`. `lexical-core` reads the digits once and reports where it
/// stopped, so the field is not scanned first; it rounds correctly, like `str::parse`.
#[inline(always)]
fn fast_field<const BLANKS: bool>(chunk: &[u8], mut i: usize, b: u8) -> Option<(f64, usize, bool)> {
    while i < chunk.len() && is_blank(chunk[i]) {
        i += 1;
    }
    let (v, used) = lexical_core::parse_partial::<f64>(&chunk[i..]).ok()?;
    if used == 0 || !v.is_finite() {
        return None;
    }
    let end = i + used;
    let mut k = end;
    while k < chunk.len() && is_blank(chunk[k]) {
        k += 1;
    }
    if k >= chunk.len() {
        return Some((v, k, true));
    }
    let c = chunk[k];
    if c == b'\n' {
        Some((v, k + 1, true))
    } else if !BLANKS && c == b {
        Some((v, k + 1, false))
    } else if BLANKS && k > end {
        Some((v, k, false))
    } else {
        None
    }
}

fn parse_rows(chunk: &[u8], header: &Header) -> Result<Columns, RowError> {
    // One copy of the loop per delimiter kind, so the comma case carries no blank-run tests.
    match header.delimiter {
        Delimiter::Byte(b) => parse_rows_with::<false>(chunk, header, b),
        Delimiter::Blanks => parse_rows_with::<true>(chunk, header, b' '),
    }
}

fn parse_rows_with<const BLANKS: bool>(chunk: &[u8], header: &Header, b: u8) -> Result<Columns, RowError> {
    let ncols = header.slots.len();
    let d = header.delimiter;
    // Capacity from the first row's length; a wrong guess only costs a reallocation.
    let first = chunk.iter().position(|&b| b == b'\n').unwrap_or(chunk.len()) + 1;
    let mut out = Columns::with_capacity(chunk.len() / first + 16, header);
    let mut row = [0.0f64; 8];
    let len = chunk.len();
    let mut i = 0;
    let mut line = 0;
    // One pass over the bytes. Numbers take the fast path; anything it does not accept is
    // parsed again by the checked path, which decides the value or the message. Skipped
    // columns are only tokenised.
    while i < len || line == 0 {
        if BLANKS {
            while i < len && is_blank(chunk[i]) {
                i += 1;
            }
        }
        let line_start = i;
        let mut n = 0;
        loop {
            let start = i;
            let slot = header.slots.get(n).copied().flatten();
            let fast = if slot.is_some() { fast_field::<BLANKS>(chunk, i, b) } else { None };
            let (value, end, next, at_end) = match fast {
                Some((v, next, at_end)) => (Some(v), next, next, at_end),
                None => {
                    let (end, next, at_end) = field_end::<BLANKS>(chunk, i, b);
                    (None, end, next, at_end)
                }
            };
            if at_end && n == 0 && value.is_none() && chunk[line_start..end].trim_ascii().is_empty() {
                return Err(RowError {
                    line_in_chunk: line,
                    column: None,
                    message: format!("empty line (expected {ncols} {}-separated fields)", d.name()),
                });
            }
            if let Some(s) = slot {
                row[s] = match value {
                    Some(v) => v,
                    None => parse_field(&chunk[start..end]).map_err(|message| RowError {
                        line_in_chunk: line,
                        column: Some(n),
                        message,
                    })?,
                };
            }
            n += 1;
            i = next;
            if at_end {
                break;
            }
        }
        if n != ncols {
            return Err(RowError {
                line_in_chunk: line,
                column: None,
                message: format!("expected {ncols} fields, got {n}"),
            });
        }
        out.rows += 1;
        if header.has[0] {
            out.t.push(row[0]);
        }
        out.dtheta.push([row[1], row[2], row[3]]);
        out.dv.push([row[4], row[5], row[6]]);
        if header.has[THETA] {
            out.theta.push(row[THETA]);
        }
        line += 1;
    }
    Ok(out)
}

/// Split `data` into about `parts` pieces at newline boundaries; returns byte ranges.
fn split_at_newlines(data: &[u8], parts: usize) -> Vec<(usize, usize)> {
    let mut ranges = Vec::with_capacity(parts);
    let mut start = 0;
    for k in 1..parts {
        let guess = (data.len() * k / parts).max(start);
        let Some(nl) = data[guess..].iter().position(|&b| b == b'\n') else {
            break;
        };
        let end = guess + nl;
        if end > start {
            ranges.push((start, end));
            start = end + 1;
        }
    }
    ranges.push((start, data.len()));
    ranges
}

/// A streaming text-log parser: [`feed`](Self::feed) it the bytes in chunks of any size, then
/// [`finish`](Self::finish). Only the unfinished last line of a chunk is kept between calls.
pub struct TextParser {
    format: TextFormat,
    source: String,
    pending: Vec<u8>,
    /// Whether a leading byte-order mark has been looked for.
    fed: bool,
    lines: usize,
    comments: Vec<String>,
    preamble: Vec<String>,
    preamble_lines: Vec<usize>,
    header: Option<Header>,
    header_line: usize,
    cols: Columns,
}

impl TextParser {
    /// A parser for `format`; `source` names the input in errors (usually the file name).
    pub fn new(format: TextFormat, source: &str) -> Self {
        Self {
            format,
            source: source.to_string(),
            pending: Vec::new(),
            fed: false,
            lines: 0,
            comments: Vec::new(),
            preamble: Vec::new(),
            preamble_lines: Vec::new(),
            header: None,
            header_line: 0,
            cols: Columns::default(),
        }
    }

    fn at(&self, line: usize) -> String {
        format!("{} line {line}", self.source)
    }

    /// Parse the next bytes of the input.
    pub fn feed(&mut self, chunk: &[u8]) -> CoreResult<()> {
        let joined: Vec<u8>;
        let mut data = chunk;
        if !self.pending.is_empty() {
            if self.header.is_some() {
                // Complete the unfinished line with as little of the chunk as needed; the
                // rest is parsed in place, without a copy.
                let take = chunk.iter().position(|&b| b == b'\n').map_or(chunk.len(), |p| p + 1);
                self.pending.extend_from_slice(&chunk[..take]);
                let pending = std::mem::take(&mut self.pending);
                let used = self.parse_block(&pending, false)?;
                if used < pending.len() {
                    // Blank or unfinished lines are left: they go with the rest of the chunk.
                    joined = [&pending[used..], &chunk[take..]].concat();
                    data = &joined;
                } else {
                    data = &chunk[take..];
                }
            } else {
                // A prelude that spans chunks (rare: chunks are megabytes).
                joined = [std::mem::take(&mut self.pending).as_slice(), chunk].concat();
                data = &joined;
            }
        }
        if self.header.is_none() {
            let used = self.read_prelude(data, false)?;
            data = &data[used..];
            if self.header.is_none() {
                self.pending.extend_from_slice(data);
                return Ok(());
            }
        }
        let used = self.parse_block(data, false)?;
        self.pending.extend_from_slice(&data[used..]);
        Ok(())
    }

    /// Comment, blank and preamble lines, then the header (or the first row, which tells the
    fn read_prelude(&mut self, data: &[u8], last: bool) -> CoreResult<usize> {
        const BOM: &[u8] = b"\xEF\xBB\xBF";
        let mut pos = 0;
        if !self.fed {
            // A UTF-8 byte-order mark may arrive split across chunks.
            if !last && data.len() < BOM.len() && BOM.starts_with(data) {
                return Ok(0);
            }
            if data.starts_with(BOM) {
                pos = BOM.len();
            }
            self.fed = true;
        }
        while self.header.is_none() {
            let Some(end) = data[pos..]
                .iter()
                .position(|&b| b == b'\n')
                .map(|i| pos + i)
                .or_else(|| (last && pos < data.len()).then_some(data.len()))
            else {
                break;
            };
            let line_no = self.lines + 1;
            let text = std::str::from_utf8(&data[pos..end])
                .map_err(|_| CoreError::data(self.at(line_no), "expected UTF-8 text"))?;
            let text = text.strip_suffix('\r').unwrap_or(text);
            let trimmed = text.trim_start();
            if let HeaderSpec::Positional(slots) = &self.format.header {
                if self.preamble.len() == self.format.preamble_rows
                    && !trimmed.is_empty()
                    && !trimmed.starts_with(|c: char| self.format.comment_chars.contains(&(c as u8)))
                {
                    // The first sample row: not consumed, it is parsed as data.
                    let d = self.format.delimiter.unwrap_or_else(|| Delimiter::detect(text));
                    self.header = Some(positional_header(slots, &self.format, d)?);
                    self.header_line = self.lines;
                    break;
                }
            }
            self.lines += 1;
            pos = (end + 1).min(data.len());
            if trimmed.is_empty() {
                continue;
            }
            if let Some(c) = trimmed.strip_prefix(|c: char| self.format.comment_chars.contains(&(c as u8))) {
                if self.preamble.is_empty() {
                    self.comments.push(c.strip_prefix(' ').unwrap_or(c).to_string());
                    continue;
                }
            }
            if self.preamble.len() < self.format.preamble_rows {
                self.preamble.push(text.to_string());
                self.preamble_lines.push(line_no);
                continue;
            }
            let d = self.format.delimiter.unwrap_or_else(|| Delimiter::detect(text));
            self.header = Some(parse_header(text, &self.format, d, &self.at(line_no))?);
            self.header_line = line_no;
        }
        Ok(pos)
    }

    /// Parse the complete rows of `data` (all of it when `last`), leaving trailing blank lines
    /// (they may be the end of the file) and the unfinished line; returns the bytes consumed.
    fn parse_block(&mut self, data: &[u8], last: bool) -> CoreResult<usize> {
        let Some(header) = self.header.as_ref() else {
            return Ok(0);
        };
        let cut = if last { data.len() } else { data.iter().rposition(|&b| b == b'\n').unwrap_or(0) };
        let body = data[..cut].trim_ascii_end();
        if body.is_empty() {
            return Ok(0);
        }
        let next = data[body.len()..].iter().position(|&b| b == b'\n').map_or(data.len(), |p| body.len() + p + 1);
        let parts = if body.len() >= PARALLEL_MIN_BYTES { rayon::current_num_threads().max(1) } else { 1 };
        let ranges = split_at_newlines(body, parts);
        let results: Vec<Result<Columns, RowError>> =
            ranges.par_iter().map(|&(a, b)| parse_rows(&body[a..b], header)).collect();
        let first_line = self.header_line + 1 + self.cols.rows;
        let mut done = 0;
        for r in results {
            match r {
                Ok(c) => {
                    done += c.rows;
                    self.cols.append(c);
                }
                Err(e) => {
                    let line = first_line + done + e.line_in_chunk;
                    let location = match e.column {
                        Some(c) => format!("{} line {line}, column {}", self.source, header.names[c]),
                        None => self.at(line),
                    };
                    return Err(CoreError::data(location, e.message));
                }
            }
        }
        Ok(next)
    }

    /// The log: everything fed, checked to the end.
    pub fn finish(mut self) -> CoreResult<ParsedLog> {
        let mut pending = std::mem::take(&mut self.pending);
        if self.header.is_none() {
            let used = self.read_prelude(&pending, true)?;
            pending.drain(..used);
        }
        let Some(header) = self.header.clone() else {
            let what = match self.format.header {
                _ if self.preamble.len() < self.format.preamble_rows => {
                    format!("expected {} header rows, got {}", self.format.preamble_rows, self.preamble.len())
                }
                HeaderSpec::Positional(_) => "expected at least one sample row".to_string(),
                _ => format!("no header row (expected header {CANONICAL_HEADER})"),
            };
            return Err(CoreError::data(self.source, what));
        };
        self.parse_block(&pending, true)?;
        if self.cols.rows == 0 {
            return Err(CoreError::data(
                self.at(self.header_line + 1),
                "expected at least one sample row after the header",
            ));
        }
        let cols = std::mem::take(&mut self.cols);
        let t_start = match cols.t.as_slice() {
            [t0, t1, ..] => t0 - (t1 - t0),
            [t0] => *t0,
            [] => 0.0,
        };
        let ignored =
            header.slots.iter().zip(&header.names).filter(|(s, _)| s.is_none()).map(|(_, n)| n.clone()).collect();
        let columns = if matches!(self.format.header, HeaderSpec::Positional(_)) { Vec::new() } else { header.names };
        let log = ImuLog {
            t: cols.t,
            dtheta: cols.dtheta,
            dv: cols.dv,
            theta: header.has[THETA].then_some(cols.theta),
            t_start,
        };
        Ok(ParsedLog {
            log,
            rows: cols.rows,
            comments: self.comments,
            preamble: self.preamble,
            preamble_lines: self.preamble_lines,
            columns,
            ignored,
            delimiter: header.delimiter,
            header_line: self.header_line,
        })
    }
}

/// Parse a whole CSV log in rotalign's format (delimiter detected). `source` names the input
/// in error messages (usually the file name).
pub fn parse_csv(bytes: &[u8], source: &str) -> CoreResult<ParsedLog> {
    let mut p = TextParser::new(TextFormat::default(), source);
    p.feed(bytes)?;
    p.finish()
}

fn check_finite(log: &ImuLog) -> CoreResult<()> {
    for k in 0..log.len() {
        let mut values = [0.0; 8];
        values[0] = log.t[k];
        values[1..4].copy_from_slice(&log.dtheta[k]);
        values[4..7].copy_from_slice(&log.dv[k]);
        values[7] = log.theta.as_ref().map_or(0.0, |th| th[k]);
        if let Some(j) = values.iter().position(|v| !v.is_finite()) {
            return Err(CoreError::data(
                format!("sample {k}"),
                format!("{} is {}, expected a finite number", SLOTS[j], values[j]),
            ));
        }
    }
    Ok(())
}

fn write_rows(log: &ImuLog, rows: std::ops::Range<usize>, delimiter: u8, out: &mut Vec<u8>) {
    let mut buf = ryu::Buffer::new();
    for k in rows {
        out.extend_from_slice(buf.format_finite(log.t[k]).as_bytes());
        for v in log.dtheta[k].iter().chain(log.dv[k].iter()) {
            out.push(delimiter);
            out.extend_from_slice(buf.format_finite(*v).as_bytes());
        }
        if let Some(th) = &log.theta {
            out.push(delimiter);
            out.extend_from_slice(buf.format_finite(th[k]).as_bytes());
        }
        out.push(b'\n');
    }
}

/// Write a log as CSV bytes: each comment as a `# ` line (a comment containing newlines
/// becomes several lines), the header, then one row per sample.
///
/// Fails, naming the sample and column, on a non-finite value or on columns of unequal length.
pub fn write_csv(log: &ImuLog, comments: &[String]) -> CoreResult<Vec<u8>> {
    write_text(log, comments, b',', true)
}

/// Write a log as delimited text: as [`write_csv`] with the field delimiter `delimiter` and,
/// when `header` is false, no header row (a header-less KF-GINS file: t, Δθ, Δv by position).
pub fn write_text(log: &ImuLog, comments: &[String], delimiter: u8, header: bool) -> CoreResult<Vec<u8>> {
    let n = log.len();
    if log.dtheta.len() != n || log.dv.len() != n || log.theta.as_ref().is_some_and(|th| th.len() != n) {
        return Err(CoreError::invalid("log", "t, dtheta, dv (and theta) of equal length"));
    }
    check_finite(log)?;
    let mut head = Vec::new();
    for c in comments {
        for line in c.lines() {
            head.extend_from_slice(b"# ");
            head.extend_from_slice(line.as_bytes());
            head.push(b'\n');
        }
        if c.is_empty() {
            head.extend_from_slice(b"#\n");
        }
    }
    if header {
        let mut names = SLOTS[..THETA].to_vec();
        if log.theta.is_some() {
            names.push(SLOTS[THETA]);
        }
        head.extend_from_slice(names.join(char::from(delimiter).to_string().as_str()).as_bytes());
        head.push(b'\n');
    }
    let chunks: Vec<Vec<u8>> = (0..n.div_ceil(WRITE_CHUNK_ROWS))
        .into_par_iter()
        .map(|c| {
            let rows = c * WRITE_CHUNK_ROWS..((c + 1) * WRITE_CHUNK_ROWS).min(n);
            let mut out = Vec::with_capacity(rows.len() * 180);
            write_rows(log, rows, delimiter, &mut out);
            out
        })
        .collect();
    let mut out = Vec::with_capacity(head.len() + chunks.iter().map(Vec::len).sum::<usize>());
    out.extend_from_slice(&head);
    for c in chunks {
        out.extend_from_slice(&c);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse_csv(text.as_bytes(), "LOG.csv").unwrap_err().to_string()
    }

    /// A log whose values exercise the hard cases of float printing: subnormals, powers of
    /// ten, negative zero, 17-significant-digit values and large exponents.
    fn awkward_log(n: usize, theta: bool) -> ImuLog {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            // xorshift64*: any bit pattern, mapped to a finite float.
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            let bits = x.wrapping_mul(0x2545_F491_4F6C_DD1D);
            let v = f64::from_bits(bits);
            if v.is_finite() {
                v
            } else {
                f64::from_bits(bits >> 2)
            }
        };
        let special = [0.0, -0.0, 5e-324, 1e-7, 0.1, 1e22, -2.2250738585072014e-308, 0.01 * 3.0];
        let mut log = ImuLog { theta: theta.then(Vec::new), ..ImuLog::default() };
        for k in 0..n {
            log.t.push((k + 1) as f64 * 0.01);
            let s = special[k % special.len()];
            log.dtheta.push([next(), s, next()]);
            log.dv.push([next(), next(), -s]);
            if let Some(th) = log.theta.as_mut() {
                th.push(next());
            }
        }
        log.t_start = 0.0;
        log
    }

    fn same_bits(a: &ImuLog, b: &ImuLog) -> bool {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let flat = |v: &[[f64; 3]]| bits(&v.concat());
        bits(&a.t) == bits(&b.t)
            && flat(&a.dtheta) == flat(&b.dtheta)
            && flat(&a.dv) == flat(&b.dv)
            && a.theta.as_deref().map(bits) == b.theta.as_deref().map(bits)
    }

    // The contract: parse(write(x)) == x bit for bit (ryu prints the shortest string that
    // reads back to the same double). Large enough to take the parallel paths of both.
    #[test]
    fn round_trip_is_bit_exact_serial_and_parallel() {
        for (n, theta) in [(37, false), (50_000, true)] {
            let log = awkward_log(n, theta);
            let comments = vec!["seed = 7".to_string(), "two\nlines".to_string(), String::new()];
            let bytes = write_csv(&log, &comments).unwrap();
            if n > 1000 {
                assert!(bytes.len() > PARALLEL_MIN_BYTES, "the parallel parse path must run");
            }
            let parsed = parse_csv(&bytes, "x.csv").unwrap();
            assert!(same_bits(&parsed.log, &log));
            assert_eq!(parsed.comments, ["seed = 7", "two", "lines", ""]);
            assert_eq!(parsed.header_line, 5);
            // Same input, same bytes.
            assert_eq!(write_csv(&parsed.log, &parsed.comments).unwrap(), write_csv(&log, &parsed.comments).unwrap());
        }
    }

    #[test]
    fn reads_alias_header_crlf_bom_and_reordered_columns() {
        let text = "\u{feff}# made by PSINS\r\nt,wx,wy,wz,vx,vy,vz\r\n0.01,1,2,3,4,5,6\r\n0.02,7,8,9,10,11,12\r\n\r\n";
        let p = parse_csv(text.as_bytes(), "p.csv").unwrap();
        assert_eq!(p.log.t, [0.01, 0.02]);
        assert_eq!(p.log.dtheta[1], [7.0, 8.0, 9.0]);
        assert_eq!(p.log.dv[0], [4.0, 5.0, 6.0]);
        assert!(p.log.theta.is_none());
        assert_eq!(p.comments, ["made by PSINS"]);
        // t_start extends the first interval backwards: 0.02 is exactly 2 × 0.01 in binary, so
        // 0.01 − (0.02 − 0.01) is exactly 0.
        assert_eq!(p.log.t_start, 0.0);
        let q = parse_csv(b"theta, dvz,dvy,dvx,dthz,dthy,dthx,T\n9, 6,5,4,3,2,1, 0.5\n", "q.csv").unwrap();
        assert_eq!((q.log.t[0], q.log.dtheta[0], q.log.dv[0]), (0.5, [1.0, 2.0, 3.0], [4.0, 5.0, 6.0]));
        assert_eq!(q.log.theta, Some(vec![9.0]));
        assert_eq!(q.line_of_row(0), 2);
    }

    // The exact messages users see (docs/formats.md): source, line, column, expectation.
    #[test]
    fn broken_logs_name_line_column_and_expectation() {
        let head = "# c\nt,dthx,dthy,dthz,dvx,dvy,dvz\n";
        assert_eq!(
            err(&format!("{head}0.1,0,0,0,0,abc,0\n")),
            "LOG.csv line 3, column dvy: expected a number, got 'abc'"
        );
        assert_eq!(
            err("t,dthx,dthy,dthz,dvx,dvy\n0.1,0,0,0,0,0\n"),
            "LOG.csv line 1: missing column dvz (expected header t,dthx,dthy,dthz,dvx,dvy,dvz[,theta]; found columns t,dthx,dthy,dthz,dvx,dvy)"
        );
        assert_eq!(
            err("t,wx,wy,wz,vx,vy\n0.1,0,0,0,0,0\n"),
            "LOG.csv line 1: missing column vz (expected header t,wx,wy,wz,vx,vy,vz; found columns t,wx,wy,wz,vx,vy)"
        );
        assert_eq!(err(&format!("{head}0.1,0,0,0,0,0,0\n0.2,0,0,0,0,0\n")), "LOG.csv line 4: expected 7 fields, got 6");
        assert_eq!(err(&format!("{head}0.1,0,0,0,0,0,0,0\n")), "LOG.csv line 3: expected 7 fields, got 8");
        assert_eq!(
            err(&format!("{head}0.1,0,0,NaN,0,0,0\n")),
            "LOG.csv line 3, column dthz: expected a finite number, got 'NaN'"
        );
        assert_eq!(
            err(&format!("{head}0.1,0,0,0,0,0,0\n\n0.2,0,0,0,0,0,0\n")),
            "LOG.csv line 4: empty line (expected 7 comma-separated fields)"
        );
        assert_eq!(
            err("time,gyro_x,dthy,dthz,dvx,dvy,dvz\n1,2,3,4,5,6,7\n"),
            "LOG.csv line 1: missing column t (expected header t,dthx,dthy,dthz,dvx,dvy,dvz[,theta]; found columns time,gyro_x,dthy,dthz,dvx,dvy,dvz)"
        );
        assert_eq!(err("t,dthx,dthx,dthz,dvx,dvy,dvz\n"), "LOG.csv line 1: duplicate column 'dthx'");
        assert_eq!(
            err("0.1,0,0,0,0,0,0\n"),
            "LOG.csv line 1: expected a header row t,dthx,dthy,dthz,dvx,dvy,dvz[,theta], got numbers (add the header)"
        );
        assert_eq!(err("# only\n"), "LOG.csv: no header row (expected header t,dthx,dthy,dthz,dvx,dvy,dvz[,theta])");
        assert_eq!(
            err("t,dthx,dthy,dthz,dvx,dvy,dvz\n"),
            "LOG.csv line 2: expected at least one sample row after the header"
        );
    }

    // Line numbers must stay right when the error sits in the second parallel chunk.
    #[test]
    fn error_lines_are_exact_in_later_chunks() {
        let mut text = String::from("# a\n# b\nt,dthx,dthy,dthz,dvx,dvy,dvz\n");
        let rows = 20_000;
        for k in 0..rows {
            text.push_str(&format!("{},{k},0.000001,0,0,0,9.8\n", k as f64 * 0.01));
        }
        assert!(text.len() > PARALLEL_MIN_BYTES);
        let bad_row = rows - 3;
        let needle = format!(",{bad_row},");
        let text = text.replacen(&needle, &format!(",{bad_row}x,"), 1);
        // Row r (0-based) sits on line header_line + 1 + r = 3 + 1 + r.
        assert_eq!(
            err(&text),
            format!("LOG.csv line {}, column dthx: expected a number, got '{bad_row}x'", 4 + bad_row)
        );
    }

    #[test]
    fn writer_rejects_non_finite_and_ragged_logs() {
        let mut log = awkward_log(3, false);
        log.dv[1][2] = f64::NAN;
        assert_eq!(write_csv(&log, &[]).unwrap_err().to_string(), "sample 1: dvz is NaN, expected a finite number");
        let mut log = awkward_log(3, true);
        log.t.pop();
        assert!(write_csv(&log, &[]).is_err());
    }

    // The fast path (lexical-core) must give exactly what std's correctly rounded parser gives,
    // for every spelling a user's tool may write: long mantissas (past 19 digits), exponents
    // near the subnormal and overflow edges, signs, bare points, blanks around the value.
    #[test]
    fn fast_path_agrees_with_std_parse_bit_for_bit() {
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut fields = vec![
            "+1.5".to_string(),
            ".5".into(),
            "5.".into(),
            "1E3".into(),
            " 2.5 ".into(),
            "\t-0.0".into(),
            "4.9406564584124654e-324".into(),
            "2.4703282292062328e-324".into(),
            "1.7976931348623157e308".into(),
            "0.1000000000000000055511151231257827".into(),
            "9007199254740993".into(),
        ];
        for _ in 0..20_000 {
            let digits = 1 + (next() % 25) as usize;
            let mantissa: String = (0..digits).map(|_| char::from(b'0' + (next() % 10) as u8)).collect();
            let point = (next() as usize) % (digits + 1);
            let exp = (next() % 640) as i64 - 330;
            let sign = if next() % 2 == 0 { "-" } else { "" };
            fields.push(format!("{sign}{}.{}e{exp}", &mantissa[..point], &mantissa[point..]));
        }
        let mut text = String::from("t,dthx,dthy,dthz,dvx,dvy,dvz\n");
        let mut expected = Vec::new();
        for f in &fields {
            let v: f64 = f.trim().parse().unwrap();
            if v.is_finite() {
                text.push_str(&format!("0,{f},0,0,0,0,0\n"));
                expected.push(v.to_bits());
            }
        }
        let p = parse_csv(text.as_bytes(), "x.csv").unwrap();
        let got: Vec<u64> = p.log.dtheta.iter().map(|r| r[0].to_bits()).collect();
        assert_eq!(got, expected);
        // A value that only starts like a number goes to the checked path and its message.
        assert_eq!(
            err("t,dthx,dthy,dthz,dvx,dvy,dvz\n0,1.5e,0,0,0,0,0\n"),
            "LOG.csv line 2, column dthx: expected a number, got '1.5e'"
        );
    }

    // Extra columns (a pandas index with an empty name, a temperature) are skipped unread, even
    // when they hold text; the semicolon, the tab and runs of blanks are detected.
    #[test]
    fn skips_unknown_columns_and_detects_delimiters() {
        for (d, head) in [(",", ",t,dthx,dthy,dthz,dvx,dvy,dvz,temp_c"), (";", " ;t;dthx;dthy;dthz;dvx;dvy;dvz;temp_c")]
        {
            let text =
                format!("{head}\n0{d}0.01{d}1{d}2{d}3{d}4{d}5{d}6{d}NA\n1{d}0.02{d}7{d}8{d}9{d}10{d}11{d}12{d}21.5\n");
            let p = parse_csv(text.as_bytes(), "u.csv").unwrap();
            assert_eq!(p.log.t, [0.01, 0.02]);
            assert_eq!(p.log.dv[1], [10.0, 11.0, 12.0]);
            assert_eq!(p.ignored, ["", "temp_c"]);
        }
        let tab = parse_csv(b"t\tdthx\tdthy\tdthz\tdvx\tdvy\tdvz\n1\t2\t3\t4\t5\t6\t7\n", "t.tsv").unwrap();
        assert_eq!((tab.delimiter, tab.log.dv[0]), (Delimiter::Byte(b'\t'), [5.0, 6.0, 7.0]));
        let sp =
            parse_csv(b"  t  dthx dthy dthz dvx dvy   dvz\n  1 2  3 4 5 6 7  \r\n1.5 2 3 4 5 6 7\n", "s.txt").unwrap();
        assert_eq!(
            (sp.delimiter, sp.log.t.clone(), sp.log.dtheta[0]),
            (Delimiter::Blanks, vec![1.0, 1.5], [2.0, 3.0, 4.0])
        );
        assert_eq!(
            parse_csv(b"t dthx dthy dthz dvx dvy dvz\n1 2 3 4 5 6\n", "s.txt").unwrap_err().to_string(),
            "s.txt line 2: expected 7 fields, got 6"
        );
        assert_eq!(
            parse_csv(b"t;dthx;dthy;dthz;dvx;dvy;dvz\n1;2;3;4;;6;7\n", "s.csv").unwrap_err().to_string(),
            "s.csv line 2, column dvx: expected a number, got an empty field"
        );
    }

    fn feed_in_pieces(text: &[u8], format: &TextFormat, piece: usize) -> CoreResult<ParsedLog> {
        let mut p = TextParser::new(format.clone(), "x");
        for c in text.chunks(piece.max(1)) {
            p.feed(c)?;
        }
        p.finish()
    }

    // Streaming must not depend on where the chunks end: every cut (inside a number, a CRLF, the
    // BOM's line, a run of trailing blank lines) gives the whole-input result, errors included.
    #[test]
    fn any_chunking_gives_the_same_result() {
        let text = "\u{feff}# c\r\nt,dthx,dthy,dthz,dvx,dvy,dvz\r\n0.01,1,2,3,4,5,6\r\n0.02,7,8,9,10,11,12\r\n\r\n\n";
        let whole = parse_csv(text.as_bytes(), "x").unwrap();
        for piece in 1..text.len() {
            assert_eq!(feed_in_pieces(text.as_bytes(), &TextFormat::default(), piece).unwrap(), whole, "piece {piece}");
        }
        let bad = "t,dthx,dthy,dthz,dvx,dvy,dvz\n0.01,1,2,3,4,5,6\n\n0.03,1,2,3,4,5,6\n";
        for piece in 1..bad.len() {
            let e = feed_in_pieces(bad.as_bytes(), &TextFormat::default(), piece).unwrap_err().to_string();
            assert_eq!(e, "x line 3: empty line (expected 7 comma-separated fields)", "piece {piece}");
        }
    }

    // A PSINS-like log: `%` comments, preamble rows returned as text, no header, no t column;
    // and a user's own names mapped to slots.
    #[test]
    fn positional_and_named_formats() {
        let format = TextFormat {
            header: HeaderSpec::Positional(vec![Some(1), Some(2), Some(3), Some(4), Some(5), Some(6)]),
            comment_chars: b"%".to_vec(),
            preamble_rows: 2,
            need_t: false,
            ..TextFormat::default()
        };
        let text = "% made by PSINS\n\n1 2 3\n4 5 6\n 0 0 2 0 0 80\n-1 0 7 0 2 80\n";
        let p = feed_in_pieces(text.as_bytes(), &format, 5).unwrap();
        assert_eq!(
            (p.preamble.clone(), p.comments.clone(), p.rows),
            (vec!["1 2 3".to_string(), "4 5 6".into()], vec!["made by PSINS".to_string()], 2)
        );
        assert!(p.log.t.is_empty());
        assert_eq!((p.log.dtheta[1], p.log.dv[1]), ([-1.0, 0.0, 7.0], [0.0, 2.0, 80.0]));
        assert_eq!(p.line_of_row(1), 6);
        let e = feed_in_pieces(b"%\n1\n2\n0 0 2 0 x 80\n", &format, 3).unwrap_err().to_string();
        assert_eq!(e, "x line 4, column dvy: expected a number, got 'x'");
        let named = TextFormat {
            header: HeaderSpec::Named(vec![
                ("Time".into(), 0),
                ("gx".into(), 1),
                ("gy".into(), 2),
                ("gz".into(), 3),
                ("ax".into(), 4),
                ("ay".into(), 5),
                ("az".into(), 6),
            ]),
            ..TextFormat::default()
        };
        let p = feed_in_pieces(b"time,az,ay,ax,gz,gy,gx,t\n1,2,3,4,5,6,7,8\n", &named, 4).unwrap();
        assert_eq!((p.log.t[0], p.log.dtheta[0], p.log.dv[0]), (1.0, [7.0, 6.0, 5.0], [4.0, 3.0, 2.0]));
        assert_eq!(p.ignored, ["t"]);
        let e = feed_in_pieces(b"time,az,ay,ax,gz,gy\n1,2,3,4,5,6\n", &named, 4).unwrap_err().to_string();
        assert_eq!(e, "x line 1: missing column 'gx' for dthx (found columns time,az,ay,ax,gz,gy)");
    }

    // KF-GINS text as `write_text` makes it (blanks, no header) reads back bit for bit through
    // the header-less blank-separated parser.
    #[test]
    fn headerless_blank_text_round_trips() {
        let log = awkward_log(300, false);
        let bytes = write_text(&log, &[], b' ', false).unwrap();
        let format = TextFormat { header: HeaderSpec::Positional((0..7).map(Some).collect()), ..TextFormat::default() };
        let p = feed_in_pieces(&bytes, &format, 777).unwrap();
        assert_eq!(p.delimiter, Delimiter::Blanks);
        assert!(same_bits(&p.log, &log));
        assert_eq!(p.header_line, 0);
    }

    #[test]
    fn splitting_covers_every_byte_once() {
        let data = b"aa\nbbb\nc\ndddd\ne";
        for parts in 1..8 {
            let r = split_at_newlines(data, parts);
            let joined: Vec<u8> = r.iter().map(|&(a, b)| &data[a..b]).collect::<Vec<_>>().join(&b'\n');
            assert_eq!(joined, data, "parts = {parts}");
        }
    }
}
