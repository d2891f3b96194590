//! Per-step statistics as CSV: a writer that appends every row whole, and a small reader for
//! numeric tables (our statistics, reference data).
//!
//! Crash safety of the writer: the header is written atomically (see
//! [`crate::write_file_atomic`]), which also replaces the file of an earlier run in one step.
//! Rewriting the whole file at every step would cost time quadratic in the steps, so rows are
//! appended instead, each with a single `write` call of the complete line (no user-space
//! buffer that could hold half a line), and [`CsvWriter::sync`] flushes them to disk (the
//! recorder calls it at every frame). A process that is killed therefore leaves whole lines
//! only; a write that fails part-way (a full disk) is cut back to the end of the previous
//! line; a power cut can at worst lose the rows since the last sync.

use std::fmt::Write as _;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::IoError;
use crate::fs::{read_file, write_file_atomic};

/// One value of a CSV row.
///
/// Build it with `.into()` from the integer and float types. Floats are written with the
/// shortest representation that parses back to the same value (`{:?}`), non-finite ones as
/// `NaN`, `inf`, `-inf` (which [`read_csv`], Python and pandas read back).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CsvValue {
    /// A signed integer.
    Int(i64),
    /// An unsigned integer.
    UInt(u64),
    /// A double-precision float.
    F64(f64),
    /// A single-precision float (written with the digits an f32 needs, not an f64's).
    F32(f32),
}

macro_rules! csv_from {
    ($variant:ident($target:ty): $($t:ty),*) => {$(
        impl From<$t> for CsvValue {
            fn from(v: $t) -> Self {
                CsvValue::$variant(<$target>::from(v))
            }
        }
    )*};
}
csv_from!(Int(i64): i8, i16, i32);
csv_from!(UInt(u64): u8, u16, u32);

impl From<i64> for CsvValue {
    fn from(v: i64) -> Self {
        CsvValue::Int(v)
    }
}

impl From<u64> for CsvValue {
    fn from(v: u64) -> Self {
        CsvValue::UInt(v)
    }
}

impl From<f64> for CsvValue {
    fn from(v: f64) -> Self {
        CsvValue::F64(v)
    }
}

impl From<f32> for CsvValue {
    fn from(v: f32) -> Self {
        CsvValue::F32(v)
    }
}

impl From<usize> for CsvValue {
    fn from(v: usize) -> Self {
        // usize is at most 64 bits on every supported target.
        CsvValue::UInt(v as u64)
    }
}

impl From<isize> for CsvValue {
    fn from(v: isize) -> Self {
        CsvValue::Int(v as i64)
    }
}

impl CsvValue {
    fn write_to(self, out: &mut String) {
        let _ = match self {
            CsvValue::Int(v) => write!(out, "{v}"),
            CsvValue::UInt(v) => write!(out, "{v}"),
            CsvValue::F64(v) => write!(out, "{v:?}"),
            CsvValue::F32(v) => write!(out, "{v:?}"),
        };
    }
}

/// Writes a CSV file row by row: a header of column names, then one line per
/// [`CsvWriter::write_row`], handed to the operating system whole at once, so that a run that
/// stops leaves a valid file up to its last row (see the module documentation).
#[derive(Debug)]
pub struct CsvWriter {
    path: PathBuf,
    out: File,
    columns: Vec<String>,
    line: usize,
    buffer: String,
    /// Length of the file after the last complete line.
    len: u64,
}

impl CsvWriter {
    /// Creates `path` with the header row, atomically replacing an existing file.
    ///
    /// Names must be non-empty, unique, and free of commas, quotes, line breaks and
    /// surrounding whitespace, and must not start with `#`.
    ///
    /// # Errors
    ///
    /// [`IoError::CsvHeader`] for invalid names, [`IoError::Io`] if the file cannot be
    /// created; both name `path`.
    pub fn create<S: AsRef<str>>(path: impl AsRef<Path>, columns: &[S]) -> Result<Self, IoError> {
        let path = path.as_ref().to_path_buf();
        let header_err = |reason: String| IoError::CsvHeader {
            path: path.clone(),
            reason,
        };
        if columns.is_empty() {
            return Err(header_err("no column names given".into()));
        }
        let columns: Vec<String> = columns.iter().map(|c| c.as_ref().to_string()).collect();
        for (i, name) in columns.iter().enumerate() {
            if name.is_empty() {
                return Err(header_err(format!("column {} has an empty name", i + 1)));
            }
            if name.trim() != name {
                return Err(header_err(format!(
                    "column name {name:?} has surrounding whitespace"
                )));
            }
            if let Some(c) = name
                .chars()
                .find(|&c| c == ',' || c == '"' || c.is_control())
            {
                return Err(header_err(format!(
                    "column name {name:?} contains {c:?}, which would break the CSV"
                )));
            }
            if name.starts_with('#') {
                return Err(header_err(format!(
                    "column name {name:?} starts with `#`, which marks comment lines"
                )));
            }
            if columns[..i].contains(name) {
                return Err(header_err(format!(
                    "column `{name}` appears more than once"
                )));
            }
        }
        let mut header = columns.join(",");
        header.push('\n');
        write_file_atomic(&path, header.as_bytes())?;
        let out = OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(|e| IoError::io(&path, "open the file for appending", e))?;
        Ok(CsvWriter {
            out,
            line: 1,
            len: header.len() as u64,
            buffer: header,
            columns,
            path,
        })
    }

    /// Continues the file `path` that a writer with the same `columns` wrote: keeps the header
    /// and the first `rows` data rows, removes the rest, and appends after them (a resumed run
    /// rewrites the rows after its checkpoint).
    ///
    /// # Errors
    ///
    /// [`IoError::CsvHeader`] if the file's header is not `columns`, [`IoError::Csv`] if it has
    /// fewer than `rows` complete rows, [`IoError::Io`] if it cannot be read or written; all
    /// name `path`.
    pub fn resume<S: AsRef<str>>(
        path: impl AsRef<Path>,
        columns: &[S],
        rows: usize,
    ) -> Result<Self, IoError> {
        let path = path.as_ref().to_path_buf();
        let text = read_file(&path)?;
        let columns: Vec<String> = columns.iter().map(|c| c.as_ref().to_string()).collect();
        let header = columns.join(",");
        let mut ends = text
            .iter()
            .enumerate()
            .filter(|&(_, &b)| b == b'\n')
            .map(|(i, _)| i + 1);
        let header_end = ends.next().unwrap_or(text.len());
        if text[..header_end].strip_suffix(b"\n") != Some(header.as_bytes()) {
            return Err(IoError::CsvHeader {
                path,
                reason: format!("the header is not `{header}`, so the file cannot be continued"),
            });
        }
        let keep = match rows {
            0 => header_end,
            _ => ends.nth(rows - 1).ok_or_else(|| IoError::Csv {
                path: path.clone(),
                line: 1 + rows,
                reason: format!("the file has fewer than the {rows} complete rows to keep"),
            })?,
        };
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .open(&path)
            .map_err(|e| IoError::io(&path, "open the file", e))?;
        file.set_len(keep as u64)
            .and_then(|()| std::io::Seek::seek(&mut file, std::io::SeekFrom::End(0)).map(|_| ()))
            .map_err(|e| IoError::io(&path, "cut the file after the rows kept", e))?;
        Ok(CsvWriter {
            out: file,
            len: keep as u64,
            line: 1 + rows,
            buffer: String::new(),
            columns,
            path,
        })
    }

    /// The path written to.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Number of data rows written so far.
    pub fn rows_written(&self) -> usize {
        self.line - 1
    }

    /// Appends one row, handing the whole line to the operating system in one call.
    ///
    /// ```
    /// # let path = std::env::temp_dir().join(format!("sph_io_csv_doc_{}.csv", std::process::id()));
    /// let mut csv = sph_io::CsvWriter::create(&path, &["step", "time", "kinetic_energy"])?;
    /// csv.write_row(&[10u64.into(), 0.01f64.into(), 2.5e-3f64.into()])?;
    /// let table = sph_io::read_csv(&path)?;
    /// assert_eq!(table.column("time"), Some(&[0.01][..]));
    /// # std::fs::remove_file(&path).unwrap();
    /// # Ok::<(), sph_io::IoError>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`IoError::Csv`] if the number of values differs from the number of columns (nothing
    /// is written then), [`IoError::Io`] if writing fails (the file is then cut back to its
    /// previous rows).
    pub fn write_row(&mut self, values: &[CsvValue]) -> Result<(), IoError> {
        if values.len() != self.columns.len() {
            return Err(IoError::Csv {
                path: self.path.clone(),
                line: self.line + 1,
                reason: format!(
                    "the row has {} values but the header has {} columns",
                    values.len(),
                    self.columns.len()
                ),
            });
        }
        self.buffer.clear();
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                self.buffer.push(',');
            }
            v.write_to(&mut self.buffer);
        }
        self.buffer.push('\n');
        self.flush_buffer()?;
        self.line += 1;
        Ok(())
    }

    /// Flushes the rows written so far to disk, so that they survive a power cut.
    ///
    /// # Errors
    ///
    /// [`IoError::Io`] naming the file.
    pub fn sync(&mut self) -> Result<(), IoError> {
        self.out
            .sync_data()
            .map_err(|e| IoError::io(&self.path, "flush the file to disk", e))
    }

    fn flush_buffer(&mut self) -> Result<(), IoError> {
        match self.out.write_all(self.buffer.as_bytes()) {
            Ok(()) => {
                self.len += self.buffer.len() as u64;
                Ok(())
            }
            Err(e) => {
                // Leave no partial line behind: a later reader sees the earlier rows only.
                let _ = self.out.set_len(self.len);
                Err(IoError::io(&self.path, "write to the file", e))
            }
        }
    }
}

/// A numeric table read by [`read_csv`]: column names and column-major values.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names from the header row.
    pub names: Vec<String>,
    /// One vector of values per column, in the order of `names`; all have the same length.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Whether the table has no data row.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values of the column `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// Row `i` (zero-based), one value per column.
    pub fn row(&self, i: usize) -> Option<Vec<f64>> {
        (i < self.len()).then(|| self.columns.iter().map(|c| c[i]).collect())
    }
}

/// Reads a numeric CSV file: a header row of names, then rows of numbers separated by commas.
///
/// Blank lines and lines starting with `#` (comments, also before the header) are skipped;
/// fields are trimmed; names may be enclosed in double quotes. Values are parsed as f64
/// (`NaN`, `inf`, `-inf` included).
///
/// # Errors
///
/// [`IoError::Io`] if the file cannot be read; [`IoError::Csv`] naming the file, the line and
/// the column for a missing header, empty or duplicate names, a row with the wrong number of
/// values, or a value that is not a number.
pub fn read_csv(path: impl AsRef<Path>) -> Result<Table, IoError> {
    let path = path.as_ref();
    let bytes = read_file(path)?;
    parse_csv(&bytes, path)
}

fn parse_csv(bytes: &[u8], path: &Path) -> Result<Table, IoError> {
    let err = |line: usize, reason: String| IoError::Csv {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let mut names: Option<Vec<String>> = None;
    let mut columns: Vec<Vec<f64>> = Vec::new();
    let mut last_line = 0;
    for (index, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let line_no = index + 1;
        last_line = line_no;
        let line = std::str::from_utf8(raw)
            .map_err(|_| err(line_no, "the line is not valid UTF-8 text".into()))?;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        match &names {
            None => {
                let mut header = Vec::new();
                for (i, field) in line.split(',').enumerate() {
                    let name = field.trim();
                    let name = name
                        .strip_prefix('"')
                        .and_then(|n| n.strip_suffix('"'))
                        .unwrap_or(name);
                    if name.is_empty() {
                        return Err(err(line_no, format!("column {} has an empty name", i + 1)));
                    }
                    if header.iter().any(|h| h == name) {
                        return Err(err(
                            line_no,
                            format!("column `{name}` appears more than once in the header"),
                        ));
                    }
                    header.push(name.to_string());
                }
                columns = vec![Vec::new(); header.len()];
                names = Some(header);
            }
            Some(header) => {
                let count = line.split(',').count();
                if count != header.len() {
                    return Err(err(
                        line_no,
                        format!(
                            "the row has {count} values but the header has {} columns",
                            header.len()
                        ),
                    ));
                }
                for (i, field) in line.split(',').enumerate() {
                    let field = field.trim();
                    let value: f64 = field.parse().map_err(|_| {
                        let what = if field.is_empty() {
                            "an empty value is not a number".to_string()
                        } else {
                            format!("cannot parse {field:?} as a number")
                        };
                        err(
                            line_no,
                            format!("column {} (`{}`): {what}", i + 1, header[i]),
                        )
                    })?;
                    columns[i].push(value);
                }
            }
        }
    }
    let names = names.ok_or_else(|| {
        err(
            last_line.max(1),
            "the file has no header row (it is empty or holds only comments)".into(),
        )
    })?;
    Ok(Table { names, columns })
}
