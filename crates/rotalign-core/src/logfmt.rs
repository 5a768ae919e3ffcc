//! The IMU log CSV text format: parse and write bytes (no file I/O here).
//!
//! A log is optional leading comment lines (`#`, kept as metadata), one header row, then one row
//! per sample. Columns (any order, names case-insensitive):
//!
//! | column | meaning | unit |
//! |---|---|---|
//! | `t` | end of the sample interval (t_{k−1}, t_k] | s |
//! | `dthx`, `dthy`, `dthz` | angle increments Δθ in the IMU frame (right-front-up) | rad |
//! | `dvx`, `dvy`, `dvz` | velocity increments Δv in the IMU frame | m/s |
//! | `theta` (optional) | encoder angle at t | rad |
//!
//! The header `t,wx,wy,wz,vx,vy,vz` written by PSINS-made tools is accepted as an alias
//! (w = angle increments, v = velocity increments, same units). Every value must be a finite
//! number; errors name the source, the line, the column and what was expected, in one line.
//!
//! Writing uses the shortest round-trip representation of each float (`ryu`), so identical logs
//! give identical bytes and `parse_csv(write_csv(log))` restores every value bit for bit.
//! Both directions split large inputs across the rayon pool.
//!
//! API: [`parse_csv`] → [`ParsedLog`], [`write_csv`], [`CANONICAL_HEADER`].

use crate::error::{CoreError, CoreResult};
use crate::truth::ImuLog;
use rayon::prelude::*;

/// The header rotalign writes, with the optional column in brackets.
pub const CANONICAL_HEADER: &str = "t,dthx,dthy,dthz,dvx,dvy,dvz[,theta]";
/// The PSINS-made alias header.
const ALIAS_HEADER: &str = "t,wx,wy,wz,vx,vy,vz";
/// Canonical names of the value slots, in slot order.
const SLOTS: [&str; 8] = ["t", "dthx", "dthy", "dthz", "dvx", "dvy", "dvz", "theta"];
/// PSINS alias names of slots 1..=6.
const ALIASES: [&str; 6] = ["wx", "wy", "wz", "vx", "vy", "vz"];
const THETA: usize = 7;
/// Below this many data bytes one thread is faster than splitting.
const PARALLEL_MIN_BYTES: usize = 1 << 18;
/// Rows per chunk when writing in parallel.
const WRITE_CHUNK_ROWS: usize = 1 << 14;

/// A parsed log with its metadata.
#[derive(Clone, Debug, PartialEq)]
pub struct ParsedLog {
    /// The samples; `t_start` is t[0] − (t[1] − t[0]) (a regular log's first interval).
    pub log: ImuLog,
    /// Text of the leading comment lines, without the `#` and one following space.
    pub comments: Vec<String>,
    /// Header names as written in the file.
    pub columns: Vec<String>,
    /// 1-based line number of the header row; sample i is on line `header_line + 1 + i`.
    pub header_line: usize,
}

impl ParsedLog {
    /// 1-based line number of sample `row` (0-based).
    pub fn line_of_row(&self, row: usize) -> usize {
        self.header_line + 1 + row
    }
}

/// What the header says: for each file column, the slot it fills.
struct Header {
    slots: Vec<usize>,
    names: Vec<String>,
    has_theta: bool,
}

fn parse_header(line: &str, source: &str, line_no: usize) -> CoreResult<Header> {
    let at = || format!("{source} line {line_no}");
    let names: Vec<String> = line.split(',').map(|s| s.trim().to_string()).collect();
    if names.first().is_some_and(|n| n.parse::<f64>().is_ok()) {
        return Err(CoreError::data(
            at(),
            format!("expected a header row {CANONICAL_HEADER}, got numbers (add the header)"),
        ));
    }
    let mut slots = Vec::with_capacity(names.len());
    let mut seen = [false; 8];
    let mut uses_alias = false;
    for name in &names {
        let lower = name.to_ascii_lowercase();
        let slot = SLOTS.iter().position(|s| *s == lower).or_else(|| {
            let a = ALIASES.iter().position(|s| *s == lower)?;
            uses_alias = true;
            Some(a + 1)
        });
        let Some(slot) = slot else {
            return Err(CoreError::data(at(), format!("unknown column '{name}' (expected header {CANONICAL_HEADER})")));
        };
        if seen[slot] {
            return Err(CoreError::data(at(), format!("duplicate column '{name}'")));
        }
        seen[slot] = true;
        slots.push(slot);
    }
    if let Some(missing) = (0..THETA).find(|&s| !seen[s]) {
        let (name, expected) = if uses_alias && missing > 0 {
            (ALIASES[missing - 1], ALIAS_HEADER)
        } else {
            (SLOTS[missing], CANONICAL_HEADER)
        };
        return Err(CoreError::data(at(), format!("missing column {name} (expected header {expected})")));
    }
    Ok(Header { slots, names, has_theta: seen[THETA] })
}

/// Columns of one chunk of rows.
#[derive(Default)]
struct Columns {
    t: Vec<f64>,
    dtheta: Vec<[f64; 3]>,
    dv: Vec<[f64; 3]>,
    theta: Vec<f64>,
}

impl Columns {
    fn with_capacity(n: usize, theta: bool) -> Self {
        Self {
            t: Vec::with_capacity(n),
            dtheta: Vec::with_capacity(n),
            dv: Vec::with_capacity(n),
            theta: if theta { Vec::with_capacity(n) } else { Vec::new() },
        }
    }
    fn append(&mut self, mut other: Columns) {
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
        Err(_) => Err(format!("expected a number, got '{s}'")),
    }
}

fn is_blank(b: u8) -> bool {
    b == b' ' || b == b'\t' || b == b'\r'
}

/// Fast path for one field at `chunk[i..]`: a finite number, optionally between blanks, that
/// ends at ',' or '\n' or the end of the chunk. Returns the value and the delimiter's index.
/// `lexical-core` reads the digits once and reports where it stopped, so the field is not
/// scanned first; it rounds correctly, like `str::parse` (twice as fast on 17-digit values).
fn fast_field(chunk: &[u8], mut i: usize) -> Option<(f64, usize)> {
    while i < chunk.len() && is_blank(chunk[i]) {
        i += 1;
    }
    let (v, used) = lexical_core::parse_partial::<f64>(&chunk[i..]).ok()?;
    if used == 0 || !v.is_finite() {
        return None;
    }
    let mut k = i + used;
    while k < chunk.len() && is_blank(chunk[k]) {
        k += 1;
    }
    (k >= chunk.len() || chunk[k] == b',' || chunk[k] == b'\n').then_some((v, k))
}

fn parse_rows(chunk: &[u8], header: &Header) -> Result<Columns, RowError> {
    let ncols = header.slots.len();
    // Capacity from the first row's length; a wrong guess only costs a reallocation.
    let first = chunk.iter().position(|&b| b == b'\n').unwrap_or(chunk.len()) + 1;
    let mut out = Columns::with_capacity(chunk.len() / first + 16, header.has_theta);
    let mut row = [0.0f64; 8];
    let len = chunk.len();
    let mut i = 0;
    let mut line = 0;
    // One pass over the bytes: each field ends at ',' or '\n' (a '\r' is trimmed with the
    // field's whitespace). Numbers take the fast path; anything it does not accept is parsed
    // again by the checked path, which decides the value or the message.
    while i < len || line == 0 {
        let mut n = 0;
        let mut blank = true;
        loop {
            let start = i;
            let fast = if n < ncols { fast_field(chunk, i) } else { None };
            let value = match fast {
                Some((v, end)) => {
                    i = end;
                    Some(v)
                }
                None => {
                    while i < len && chunk[i] != b',' && chunk[i] != b'\n' {
                        i += 1;
                    }
                    None
                }
            };
            let field = &chunk[start..i];
            let at_end = i >= len || chunk[i] == b'\n';
            blank &= at_end && n == 0 && value.is_none() && field.trim_ascii().is_empty();
            if n < ncols && !blank {
                row[header.slots[n]] = match value {
                    Some(v) => v,
                    None => parse_field(field).map_err(|message| RowError {
                        line_in_chunk: line,
                        column: Some(n),
                        message,
                    })?,
                };
            }
            n += 1;
            i += 1;
            if at_end {
                break;
            }
        }
        if blank {
            return Err(RowError {
                line_in_chunk: line,
                column: None,
                message: format!("empty line (expected {ncols} comma-separated fields)"),
            });
        }
        if n != ncols {
            return Err(RowError {
                line_in_chunk: line,
                column: None,
                message: format!("expected {ncols} fields, got {n}"),
            });
        }
        out.t.push(row[0]);
        out.dtheta.push([row[1], row[2], row[3]]);
        out.dv.push([row[4], row[5], row[6]]);
        if header.has_theta {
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

/// Parse a CSV log. `source` names the input in error messages (usually the file name).
pub fn parse_csv(bytes: &[u8], source: &str) -> CoreResult<ParsedLog> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let mut comments = Vec::new();
    let mut pos = 0;
    let mut line_no = 0;
    // Leading comment and blank lines, then the header.
    let header = loop {
        if pos >= bytes.len() {
            return Err(CoreError::data(source, format!("no header row (expected header {CANONICAL_HEADER})")));
        }
        let end = bytes[pos..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| pos + i);
        let raw = &bytes[pos..end];
        line_no += 1;
        pos = (end + 1).min(bytes.len());
        let text = std::str::from_utf8(raw)
            .map_err(|_| CoreError::data(format!("{source} line {line_no}"), "expected UTF-8 text"))?;
        let text = text.strip_suffix('\r').unwrap_or(text);
        let trimmed = text.trim_start();
        if let Some(c) = trimmed.strip_prefix('#') {
            comments.push(c.strip_prefix(' ').unwrap_or(c).to_string());
        } else if !trimmed.is_empty() {
            break parse_header(text, source, line_no)?;
        }
    };
    let header_line = line_no;
    let data = bytes[pos.min(bytes.len())..].trim_ascii_end();
    if data.is_empty() {
        return Err(CoreError::data(
            format!("{source} line {}", header_line + 1),
            "expected at least one sample row after the header",
        ));
    }
    let parts = if data.len() >= PARALLEL_MIN_BYTES { rayon::current_num_threads().max(1) } else { 1 };
    let ranges = split_at_newlines(data, parts);
    let results: Vec<Result<Columns, RowError>> =
        ranges.par_iter().map(|&(a, b)| parse_rows(&data[a..b], &header)).collect();
    let mut cols = Columns::default();
    for (&(a, _), r) in ranges.iter().zip(results) {
        match r {
            Ok(c) => cols.append(c),
            Err(e) => {
                // Lines are counted only on failure: the chunk start's line is the header's
                // plus one plus the newlines before the chunk.
                let before = data[..a].iter().filter(|&&b| b == b'\n').count();
                let line = header_line + 1 + before + e.line_in_chunk;
                let location = match e.column {
                    Some(c) => format!("{source} line {line}, column {}", header.names[c]),
                    None => format!("{source} line {line}"),
                };
                return Err(CoreError::data(location, e.message));
            }
        }
    }
    let t_start = match cols.t.as_slice() {
        [t0, t1, ..] => t0 - (t1 - t0),
        [t0] => *t0,
        [] => 0.0,
    };
    let log =
        ImuLog { t: cols.t, dtheta: cols.dtheta, dv: cols.dv, theta: header.has_theta.then_some(cols.theta), t_start };
    Ok(ParsedLog { log, comments, columns: header.names, header_line })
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

fn write_rows(log: &ImuLog, rows: std::ops::Range<usize>, out: &mut Vec<u8>) {
    let mut buf = ryu::Buffer::new();
    for k in rows {
        out.extend_from_slice(buf.format_finite(log.t[k]).as_bytes());
        for v in log.dtheta[k].iter().chain(log.dv[k].iter()) {
            out.push(b',');
            out.extend_from_slice(buf.format_finite(*v).as_bytes());
        }
        if let Some(th) = &log.theta {
            out.push(b',');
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
    head.extend_from_slice(SLOTS[..THETA].join(",").as_bytes());
    if log.theta.is_some() {
        head.extend_from_slice(b",theta");
    }
    head.push(b'\n');
    let chunks: Vec<Vec<u8>> = (0..n.div_ceil(WRITE_CHUNK_ROWS))
        .into_par_iter()
        .map(|c| {
            let rows = c * WRITE_CHUNK_ROWS..((c + 1) * WRITE_CHUNK_ROWS).min(n);
            let mut out = Vec::with_capacity(rows.len() * 180);
            write_rows(log, rows, &mut out);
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
            "LOG.csv line 1: missing column dvz (expected header t,dthx,dthy,dthz,dvx,dvy,dvz[,theta])"
        );
        assert_eq!(
            err("t,wx,wy,wz,vx,vy\n0.1,0,0,0,0,0\n"),
            "LOG.csv line 1: missing column vz (expected header t,wx,wy,wz,vx,vy,vz)"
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
            err("t,dthx,dthy,dthz,dvx,dvy,dvz,bias_radps\n"),
            "LOG.csv line 1: unknown column 'bias_radps' (expected header t,dthx,dthy,dthz,dvx,dvy,dvz[,theta])"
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
