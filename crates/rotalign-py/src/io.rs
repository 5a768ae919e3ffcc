//! The IMU log text formats over the core's `logfmt`: `parse_csv(bytes, source)`,
//! `write_csv(...)` and the streaming `TextParser(source, ...)` with `feed(bytes)` and
//! `finish()` (the file itself is read and written by Python, chunk by chunk).

use crate::errors::{input_error, to_py};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use rotalign_core::logfmt::{self, Delimiter, HeaderSpec, ParsedLog, TextFormat};
use rotalign_core::truth::ImuLog;

/// Parse CSV bytes; `source` names the input in errors. Returns a dict with the arrays t,
/// dtheta (n, 3), dv (n, 3), theta (or None), the float t_start, and comments (list of str),
/// columns (header names as written), header_line (1-based line of the header row).
#[pyfunction]
fn parse_csv<'py>(py: Python<'py>, data: &Bound<'py, PyBytes>, source: &str) -> PyResult<Bound<'py, PyDict>> {
    let bytes = data.as_bytes();
    let parsed = py.detach(|| logfmt::parse_csv(bytes, source)).map_err(to_py)?;
    parsed_to_dict(py, parsed)
}

fn parsed_to_dict<'py>(py: Python<'py>, parsed: ParsedLog) -> PyResult<Bound<'py, PyDict>> {
    // Vec -> numpy without copies; `t` may be empty (a format without a time column).
    let n = parsed.rows;
    let to2 =
        |v: Vec<[f64; 3]>| Array2::from_shape_vec((n, 3), v.into_flattened()).map_err(|e| input_error(e.to_string()));
    let log = parsed.log;
    let out = PyDict::new(py);
    out.set_item("t", log.t.into_pyarray(py))?;
    out.set_item("dtheta", to2(log.dtheta)?.into_pyarray(py))?;
    out.set_item("dv", to2(log.dv)?.into_pyarray(py))?;
    match log.theta {
        Some(th) => out.set_item("theta", th.into_pyarray(py))?,
        None => out.set_item("theta", py.None())?,
    }
    out.set_item("t_start", log.t_start)?;
    out.set_item("rows", parsed.rows)?;
    out.set_item("comments", parsed.comments)?;
    out.set_item("preamble", parsed.preamble)?;
    out.set_item("preamble_lines", parsed.preamble_lines)?;
    out.set_item("columns", parsed.columns)?;
    out.set_item("ignored", parsed.ignored)?;
    let d = match parsed.delimiter {
        Delimiter::Byte(b) => char::from(b).to_string(),
        Delimiter::Blanks => " ".to_string(),
    };
    out.set_item("delimiter", d)?;
    out.set_item("header_line", parsed.header_line)?;
    Ok(out)
}

/// A streaming text-log parser. `names`: the user's column names for slots (0 t, 1-3 dthx..z,
/// 4-6 dvx..z, 7 theta), or `positions`: a header-less log's slot per column (None skipped);
/// neither: rotalign's header. `delimiter`: ",", ";", "\t", " " (runs of blanks) or None
/// (detected). `comment_chars`: characters that start comment lines; `preamble_rows`: rows
/// returned as text before the header or data; `need_t`: whether a t column is required.
#[pyclass(module = "rotalign._core")]
struct TextParser {
    inner: Option<logfmt::TextParser>,
}

#[pymethods]
impl TextParser {
    #[new]
    #[pyo3(signature = (source, names=None, positions=None, delimiter=None, comment_chars="#", preamble_rows=0, need_t=true))]
    fn new(
        source: &str,
        names: Option<Vec<(String, usize)>>,
        positions: Option<Vec<Option<usize>>>,
        delimiter: Option<&str>,
        comment_chars: &str,
        preamble_rows: usize,
        need_t: bool,
    ) -> PyResult<Self> {
        let header = match (names, positions) {
            (Some(_), Some(_)) => return Err(input_error("text format: names or positions, not both")),
            (Some(n), None) => HeaderSpec::Named(n),
            (None, Some(p)) => HeaderSpec::Positional(p),
            (None, None) => HeaderSpec::Default,
        };
        let delimiter = match delimiter {
            None => None,
            Some(" ") => Some(Delimiter::Blanks),
            Some(d) if matches!(d, "," | ";" | "\t") => Some(Delimiter::Byte(d.as_bytes()[0])),
            Some(d) => return Err(input_error(format!("delimiter: expected ',', ';', tab or ' ', got {d:?}"))),
        };
        let format =
            TextFormat { header, delimiter, comment_chars: comment_chars.as_bytes().to_vec(), preamble_rows, need_t };
        Ok(Self { inner: Some(logfmt::TextParser::new(format, source)) })
    }

    /// Parse the next bytes of the input.
    fn feed(&mut self, py: Python<'_>, data: &Bound<'_, PyBytes>) -> PyResult<()> {
        let bytes = data.as_bytes();
        let p = self.inner.as_mut().ok_or_else(|| input_error("text parser: already finished"))?;
        py.detach(|| p.feed(bytes)).map_err(to_py)
    }

    /// The parsed log as a dict (as `parse_csv`, plus rows, preamble, ignored, delimiter).
    fn finish<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = self.inner.take().ok_or_else(|| input_error("text parser: already finished"))?;
        let parsed = py.detach(|| p.finish()).map_err(to_py)?;
        parsed_to_dict(py, parsed)
    }
}

fn rows3(name: &str, a: &PyReadonlyArray2<'_, f64>, n: usize) -> PyResult<Vec<[f64; 3]>> {
    let v = a.as_array();
    if v.dim() != (n, 3) {
        return Err(input_error(format!("{name}: expected shape ({n}, 3), got {:?}", v.shape())));
    }
    Ok(v.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect())
}

/// The log of the bindings' SI arrays: t (n,), dtheta and dv (n, 3), theta (n,) or None, and
/// `t_start` (the start of the first interval, s); each shape checked, naming the array.
pub(crate) fn log_from_arrays(
    t: &PyReadonlyArray1<'_, f64>,
    dtheta: &PyReadonlyArray2<'_, f64>,
    dv: &PyReadonlyArray2<'_, f64>,
    theta: Option<&PyReadonlyArray1<'_, f64>>,
    t_start: f64,
) -> PyResult<ImuLog> {
    let t = t.as_array().to_vec();
    let n = t.len();
    let theta = match theta {
        Some(th) if th.as_array().len() != n => {
            return Err(input_error(format!("theta: expected shape ({n},), got ({},)", th.as_array().len())))
        }
        Some(th) => Some(th.as_array().to_vec()),
        None => None,
    };
    Ok(ImuLog { t, dtheta: rows3("dtheta", dtheta, n)?, dv: rows3("dv", dv, n)?, theta, t_start })
}

/// CSV bytes of a log (SI arrays as in `parse_csv`) with `comments` as leading `# ` lines;
/// `delimiter` one of ",", ";", "\t", " " and `header` whether to write the header row.
#[pyfunction]
#[pyo3(signature = (t, dtheta, dv, theta, comments, delimiter=",", header=true))]
#[allow(clippy::too_many_arguments)]
fn write_csv<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    dtheta: PyReadonlyArray2<'py, f64>,
    dv: PyReadonlyArray2<'py, f64>,
    theta: Option<PyReadonlyArray1<'py, f64>>,
    comments: Vec<String>,
    delimiter: &str,
    header: bool,
) -> PyResult<Bound<'py, PyBytes>> {
    let delimiter = match delimiter {
        "," | ";" | "\t" | " " => delimiter.as_bytes()[0],
        d => return Err(input_error(format!("delimiter: expected ',', ';', tab or ' ', got {d:?}"))),
    };
    let log = log_from_arrays(&t, &dtheta, &dv, theta.as_ref(), 0.0)?;
    let bytes = py.detach(|| logfmt::write_text(&log, &comments, delimiter, header)).map_err(to_py)?;
    Ok(PyBytes::new(py, &bytes))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(parse_csv, m)?)?;
    m.add_function(wrap_pyfunction!(write_csv, m)?)?;
    m.add_class::<TextParser>()?;
    Ok(())
}
