//! Particle frames as binary little-endian PLY files, readable by Houdini, Blender and
//! ParaView, and a reader for such files.
//!
//! A frame file looks like this (the payload follows `end_header` as packed little-endian
//! records, one per particle, in the order of the properties):
//!
//! ```text
//! ply
//! format binary_little_endian 1.0
//! comment time 0.125
//! element vertex 1000
//! property float x
//! property float y
//! property float z
//! property float vx
//! property float vy
//! property float vz
//! property float density
//! property float pressure
//! property float viscosity      <- extra scalar fields, in the order given
//! property int id
//! end_header
//! ```

use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};

use sph_kernels::math::{Real, Vector};

use crate::IoError;
use crate::fs::{read_file, write_file_atomic};

/// Property names written for every frame; extra scalar fields may not use them.
pub const RESERVED_PLY_NAMES: [&str; 10] = [
    "x", "y", "z", "vx", "vy", "vz", "density", "pressure", "id", "material",
];

/// Name used in errors of [`write_ply_to`] and [`encode_ply`], which have no file.
const NO_FILE: &str = "<writer>";

/// One particle frame, borrowed from the simulation's arrays.
///
/// All slices must have the same length (one entry per particle); [`write_ply`] checks this
/// and the names, and reports problems as [`IoError::InvalidFrame`]. Non-finite values are
/// written as they are.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// Simulated time in seconds, written as `comment time <t>` with full precision.
    pub time: f64,
    /// Particle positions (`x`, `y`, `z`).
    pub position: &'a [Vector],
    /// Particle velocities (`vx`, `vy`, `vz`).
    pub velocity: &'a [Vector],
    /// Particle densities (`density`).
    pub density: &'a [Real],
    /// Particle pressures (`pressure`).
    pub pressure: &'a [Real],
    /// Particle ids (`id`, written as PLY `int`, so each must be at most `i32::MAX`).
    pub id: &'a [u32],
    /// Extra named scalar fields (e.g. `viscosity`, `shear_rate`, `temperature`,
    /// `surface`), written after `pressure` in this order. Names must be ASCII letters,
    /// digits and `_`, not start with a digit, be unique and not be one of
    /// [`RESERVED_PLY_NAMES`].
    pub scalars: &'a [(&'a str, &'a [Real])],
    /// Material index of each particle in the scene's material table, if written
    /// (`material`, PLY `int`, after `id`).
    pub material: Option<&'a [u16]>,
    /// Further header comments, written after the time comment. Each must be a single line
    /// without control characters and must not start with the word `time`.
    pub comments: &'a [&'a str],
}

impl<'a> Frame<'a> {
    /// A frame with the mandatory fields, no extra scalar fields and no extra comments.
    pub fn new(
        time: f64,
        position: &'a [Vector],
        velocity: &'a [Vector],
        density: &'a [Real],
        pressure: &'a [Real],
        id: &'a [u32],
    ) -> Self {
        Frame {
            time,
            position,
            velocity,
            density,
            pressure,
            id,
            scalars: &[],
            material: None,
            comments: &[],
        }
    }

    /// The same frame with these extra scalar fields.
    pub fn with_scalars(self, scalars: &'a [(&'a str, &'a [Real])]) -> Self {
        Frame { scalars, ..self }
    }

    /// The same frame with the material index of each particle.
    pub fn with_material(self, material: &'a [u16]) -> Self {
        Frame {
            material: Some(material),
            ..self
        }
    }

    /// The same frame with these extra header comments.
    pub fn with_comments(self, comments: &'a [&'a str]) -> Self {
        Frame { comments, ..self }
    }

    /// Number of particles (the length of `position`).
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether the frame has no particle.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Checks lengths, names, comments and ids; the reason of the first problem found.
    fn validate(&self) -> Result<(), String> {
        self.validate_fields()?;
        self.validate_ply_extras()
    }

    /// Checks the slice lengths and the names of the extra scalar fields (what every format
    /// needs); the reason of the first problem found.
    pub(crate) fn validate_fields(&self) -> Result<(), String> {
        let n = self.position.len();
        let lengths = [
            ("velocity", self.velocity.len()),
            ("density", self.density.len()),
            ("pressure", self.pressure.len()),
            ("id", self.id.len()),
            ("material", self.material.map_or(n, |m| m.len())),
        ];
        for (name, len) in lengths {
            if len != n {
                return Err(format!("`{name}` has {len} values but `position` has {n}"));
            }
        }
        for (k, (name, values)) in self.scalars.iter().enumerate() {
            check_field_name(name)?;
            if self.scalars[..k].iter().any(|(other, _)| other == name) {
                return Err(format!("scalar field `{name}` appears more than once"));
            }
            if values.len() != n {
                return Err(format!(
                    "scalar field `{name}` has {} values but `position` has {n}",
                    values.len()
                ));
            }
        }
        Ok(())
    }

    /// Checks the header comments and the ids for PLY.
    fn validate_ply_extras(&self) -> Result<(), String> {
        for comment in self.comments {
            if let Some(c) = comment.chars().find(|c| c.is_control()) {
                return Err(format!(
                    "comment {comment:?} contains the control character {c:?} (comments are single lines)"
                ));
            }
            if comment.split_whitespace().next() == Some("time") {
                return Err(format!(
                    "comment {comment:?} starts with `time`, which is reserved for the simulated time"
                ));
            }
        }
        if let Some((i, id)) = self
            .id
            .iter()
            .enumerate()
            .find(|(_, id)| i32::try_from(**id).is_err())
        {
            return Err(format!(
                "id {id} of particle {i} does not fit the PLY `int` property (at most {})",
                i32::MAX
            ));
        }
        Ok(())
    }
}

fn check_field_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("a scalar field has an empty name".into());
    }
    if name.chars().any(char::is_whitespace) {
        return Err(format!("scalar field name {name:?} contains whitespace"));
    }
    let mut chars = name.chars();
    let first_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    if !first_ok || !chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(format!(
            "scalar field name {name:?} is not a valid PLY property name \
             (use ASCII letters, digits and `_`, not starting with a digit)"
        ));
    }
    if RESERVED_PLY_NAMES.contains(&name) {
        return Err(format!(
            "scalar field name `{name}` is reserved for a built-in property"
        ));
    }
    Ok(())
}

#[allow(clippy::unnecessary_cast)] // a no-op with the `f32` precision
#[inline(always)]
fn to_f32(v: Real) -> f32 {
    v as f32
}

#[inline(always)]
fn put(record: &mut [u8], offset: usize, bytes: [u8; 4]) {
    record[offset..offset + 4].copy_from_slice(&bytes);
}

/// Encodes `frame` as a complete binary little-endian PLY file in memory.
///
/// # Errors
///
/// [`IoError::InvalidFrame`] (naming `<writer>` as the file) when the frame is inconsistent.
pub fn encode_ply(frame: &Frame<'_>) -> Result<Vec<u8>, IoError> {
    encode(frame).map_err(|reason| IoError::InvalidFrame {
        path: PathBuf::from(NO_FILE),
        reason,
    })
}

fn encode(frame: &Frame<'_>) -> Result<Vec<u8>, String> {
    frame.validate()?;
    let n = frame.len();
    let mut header = String::with_capacity(512);
    header.push_str("ply\nformat binary_little_endian 1.0\n");
    // `{:?}` is the shortest representation that parses back to the same f64.
    let _ = writeln!(header, "comment time {:?}", frame.time);
    for comment in frame.comments {
        let _ = writeln!(header, "comment {comment}");
    }
    let _ = writeln!(header, "element vertex {n}");
    for name in ["x", "y", "z", "vx", "vy", "vz", "density", "pressure"] {
        let _ = writeln!(header, "property float {name}");
    }
    for (name, _) in frame.scalars {
        let _ = writeln!(header, "property float {name}");
    }
    header.push_str("property int id\n");
    if frame.material.is_some() {
        header.push_str("property int material\n");
    }
    header.push_str("end_header\n");

    let k = frame.scalars.len();
    let ints = if frame.material.is_some() { 2 } else { 1 };
    let stride = 4 * (8 + k) + 4 * ints;
    let payload = n
        .checked_mul(stride)
        .and_then(|p| p.checked_add(header.len()))
        .ok_or_else(|| format!("{n} particles are too many for one file"))?;
    let mut bytes = Vec::with_capacity(payload);
    bytes.extend_from_slice(header.as_bytes());
    let start = bytes.len();
    bytes.resize(payload, 0);

    let records = bytes[start..].chunks_exact_mut(stride);
    let fields = frame
        .position
        .iter()
        .zip(frame.velocity)
        .zip(frame.density.iter().zip(frame.pressure))
        .zip(frame.id);
    for (i, (record, (((p, v), (rho, pr)), id))) in records.zip(fields).enumerate() {
        put(record, 0, to_f32(p.x).to_le_bytes());
        put(record, 4, to_f32(p.y).to_le_bytes());
        put(record, 8, to_f32(p.z).to_le_bytes());
        put(record, 12, to_f32(v.x).to_le_bytes());
        put(record, 16, to_f32(v.y).to_le_bytes());
        put(record, 20, to_f32(v.z).to_le_bytes());
        put(record, 24, to_f32(*rho).to_le_bytes());
        put(record, 28, to_f32(*pr).to_le_bytes());
        for (j, (_, values)) in frame.scalars.iter().enumerate() {
            put(record, 32 + 4 * j, to_f32(values[i]).to_le_bytes());
        }
        // validate() checked that every id fits an i32.
        put(record, 32 + 4 * k, (*id as i32).to_le_bytes());
        if let Some(material) = frame.material {
            put(record, 36 + 4 * k, i32::from(material[i]).to_le_bytes());
        }
    }
    Ok(bytes)
}

/// Writes `frame` to `path` as a binary little-endian PLY file, atomically.
///
/// The file is encoded in memory, written to a temporary file in the same folder and renamed
/// into place, so that a crash never leaves a half-written frame and a viewer never reads
/// one. An existing file is replaced. The folder must exist (see [`crate::ensure_dir`]).
///
/// # Errors
///
/// [`IoError::InvalidFrame`] when the slices differ in length, a field name is empty, not a
/// plain identifier, duplicated or reserved, a comment is not a plain line, or an id does not
/// fit a PLY `int`; [`IoError::Io`] when the file cannot be written. Every error names
/// `path`; no temporary file is left behind.
///
/// # Example
///
/// ```
/// use sph_io::{Frame, read_ply, write_ply};
/// use sph_kernels::math::vector;
///
/// let position = [vector(0.0, 0.0, 0.0), vector(0.1, 0.0, 0.0)];
/// let velocity = [vector(0.0, -1.0, 0.0); 2];
/// let density = [1000.0, 1001.0];
/// let pressure = [0.0, 12.5];
/// let id = [0, 1];
/// let viscosity = [1e-3, 1e-3];
/// let scalars = [("viscosity", &viscosity[..])];
/// let frame = Frame::new(0.25, &position, &velocity, &density, &pressure, &id)
///     .with_scalars(&scalars);
///
/// let path = std::env::temp_dir().join(format!("sph_io_doc_{}.ply", std::process::id()));
/// write_ply(&path, &frame)?;
///
/// let data = read_ply(&path)?;
/// assert_eq!(data.time, Some(0.25));
/// assert_eq!(data.vertex_count, 2);
/// assert_eq!(data.column("pressure"), Some(&[0.0, 12.5][..]));
/// assert_eq!(data.ids.as_deref(), Some(&[0, 1][..]));
/// std::fs::remove_file(&path).unwrap();
/// # Ok::<(), sph_io::IoError>(())
/// ```
pub fn write_ply(path: impl AsRef<Path>, frame: &Frame<'_>) -> Result<(), IoError> {
    let path = path.as_ref();
    let bytes = encode(frame).map_err(|reason| IoError::InvalidFrame {
        path: path.to_path_buf(),
        reason,
    })?;
    write_file_atomic(path, &bytes)
}

/// Writes `frame` as a binary little-endian PLY file to `writer` (encoded in memory first,
/// then written with a single `write_all`, and flushed).
///
/// # Errors
///
/// As [`write_ply`], naming `<writer>` as the file.
pub fn write_ply_to<W: Write>(mut writer: W, frame: &Frame<'_>) -> Result<(), IoError> {
    let bytes = encode_ply(frame)?;
    writer
        .write_all(&bytes)
        .and_then(|()| writer.flush())
        .map_err(|e| IoError::io(NO_FILE, "write the PLY data", e))
}

/// Scalar types of PLY properties.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlyScalarType {
    /// `char` / `int8`: i8.
    Char,
    /// `uchar` / `uint8`: u8.
    UChar,
    /// `short` / `int16`: i16.
    Short,
    /// `ushort` / `uint16`: u16.
    UShort,
    /// `int` / `int32`: i32.
    Int,
    /// `uint` / `uint32`: u32.
    UInt,
    /// `float` / `float32`: f32.
    Float,
    /// `double` / `float64`: f64.
    Double,
}

impl PlyScalarType {
    /// Parses a PLY type name (both the classic and the sized spellings).
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Self::Char,
            "uchar" | "uint8" => Self::UChar,
            "short" | "int16" => Self::Short,
            "ushort" | "uint16" => Self::UShort,
            "int" | "int32" => Self::Int,
            "uint" | "uint32" => Self::UInt,
            "float" | "float32" => Self::Float,
            "double" | "float64" => Self::Double,
            _ => return None,
        })
    }

    /// The classic PLY name (`char`, `uchar`, ..., `float`, `double`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Char => "char",
            Self::UChar => "uchar",
            Self::Short => "short",
            Self::UShort => "ushort",
            Self::Int => "int",
            Self::UInt => "uint",
            Self::Float => "float",
            Self::Double => "double",
        }
    }

    /// Size of one value in bytes.
    pub fn size(self) -> usize {
        match self {
            Self::Char | Self::UChar => 1,
            Self::Short | Self::UShort => 2,
            Self::Int | Self::UInt | Self::Float => 4,
            Self::Double => 8,
        }
    }

    /// Whether the type is an integer type.
    pub fn is_integer(self) -> bool {
        !matches!(self, Self::Float | Self::Double)
    }

    /// Decodes one little-endian value; `bytes` has exactly [`Self::size`] bytes.
    fn decode_le(self, b: &[u8]) -> f64 {
        match self {
            Self::Char => f64::from(b[0] as i8),
            Self::UChar => f64::from(b[0]),
            Self::Short => f64::from(i16::from_le_bytes([b[0], b[1]])),
            Self::UShort => f64::from(u16::from_le_bytes([b[0], b[1]])),
            Self::Int => f64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            Self::UInt => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            Self::Float => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            Self::Double => f64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]),
        }
    }
}

/// A property of the `vertex` element, as declared in the header.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlyProperty {
    /// Property name.
    pub name: String,
    /// Its scalar type.
    pub ty: PlyScalarType,
}

/// A named column of vertex values, converted to f64 (exactly: every PLY scalar type fits).
#[derive(Debug, Clone, PartialEq)]
pub struct PlyColumn {
    /// Property name.
    pub name: String,
    /// One value per vertex.
    pub values: Vec<f64>,
}

/// The content of a PLY particle file, as returned by [`read_ply`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlyData {
    /// The simulated time from the `comment time <t>` line, if there is one.
    pub time: Option<f64>,
    /// The other header comments, in order, without the `comment ` keyword.
    pub comments: Vec<String>,
    /// Number of vertices (particles).
    pub vertex_count: usize,
    /// All properties of the `vertex` element in file order, `id` included.
    pub properties: Vec<PlyProperty>,
    /// The values of every vertex property except `id`, in file order.
    pub columns: Vec<PlyColumn>,
    /// The values of the integer property `id`, if there is one.
    pub ids: Option<Vec<u32>>,
}

impl PlyData {
    /// The values of the property `name` (not `id`, see [`PlyData::ids`]).
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.values.as_slice())
    }

    /// The declared type of the property `name`.
    pub fn property_type(&self, name: &str) -> Option<PlyScalarType> {
        self.properties
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.ty)
    }

    /// `(x, y, z)` per vertex, if the three columns exist.
    pub fn positions(&self) -> Option<Vec<[f64; 3]>> {
        self.vectors("x", "y", "z")
    }

    /// `(vx, vy, vz)` per vertex, if the three columns exist.
    pub fn velocities(&self) -> Option<Vec<[f64; 3]>> {
        self.vectors("vx", "vy", "vz")
    }

    /// Three columns zipped into vectors, if all three exist.
    pub fn vectors(&self, x: &str, y: &str, z: &str) -> Option<Vec<[f64; 3]>> {
        let (x, y, z) = (self.column(x)?, self.column(y)?, self.column(z)?);
        Some(
            x.iter()
                .zip(y)
                .zip(z)
                .map(|((&x, &y), &z)| [x, y, z])
                .collect(),
        )
    }
}

/// Reads a binary little-endian PLY file with scalar properties, such as the frames written
/// by [`write_ply`].
///
/// Any elements may be present (their properties must be scalars); the `vertex` element is
/// returned. Files in `ascii` or `binary_big_endian` format, list properties, truncated
/// payloads and trailing bytes are rejected.
///
/// # Errors
///
/// [`IoError::Io`] if the file cannot be read, [`IoError::Ply`] naming the file and the
/// reason (and the header line where there is one) if it is not such a PLY file.
pub fn read_ply(path: impl AsRef<Path>) -> Result<PlyData, IoError> {
    let path = path.as_ref();
    let bytes = read_file(path)?;
    parse(&bytes).map_err(|reason| IoError::Ply {
        path: path.to_path_buf(),
        reason,
    })
}

/// Parses PLY bytes as [`read_ply`] does; `origin` names them in errors.
///
/// # Errors
///
/// [`IoError::Ply`] naming `origin`.
pub fn parse_ply(bytes: &[u8], origin: &str) -> Result<PlyData, IoError> {
    parse(bytes).map_err(|reason| IoError::Ply {
        path: PathBuf::from(origin),
        reason,
    })
}

struct ElementDef {
    name: String,
    count: usize,
    properties: Vec<PlyProperty>,
}

/// Splits off the next line (without `\n` / `\r\n`), or `None` if there is no `\n` left.
fn next_line(bytes: &[u8]) -> Option<(&[u8], &[u8])> {
    let end = bytes.iter().position(|&b| b == b'\n')?;
    let line = &bytes[..end];
    let line = line.strip_suffix(b"\r").unwrap_or(line);
    Some((line, &bytes[end + 1..]))
}

fn parse(bytes: &[u8]) -> Result<PlyData, String> {
    let Some((_, mut rest)) = next_line(bytes).filter(|(line, _)| *line == b"ply") else {
        return Err("the file does not start with the `ply` magic line (not a PLY file?)".into());
    };

    let mut format_seen = false;
    let mut time = None;
    let mut comments = Vec::new();
    let mut elements: Vec<ElementDef> = Vec::new();
    let mut line_no = 1;
    loop {
        line_no += 1;
        let Some((raw, after)) = next_line(rest) else {
            return Err(
                "the header has no `end_header` line (truncated file or not a PLY file)".into(),
            );
        };
        rest = after;
        let line = std::str::from_utf8(raw)
            .map_err(|_| format!("header line {line_no} is not valid text"))?;
        let mut words = line.split_whitespace();
        let keyword = words.next().unwrap_or("");
        let err = |what: String| format!("header line {line_no} ({line:?}): {what}");
        match keyword {
            "format" => {
                let (Some(encoding), Some(version), None) =
                    (words.next(), words.next(), words.next())
                else {
                    return Err(err("expected `format <encoding> <version>`".into()));
                };
                if encoding != "binary_little_endian" {
                    return Err(err(format!(
                        "unsupported format `{encoding}`: only binary_little_endian is read"
                    )));
                }
                if version != "1.0" {
                    return Err(err(format!(
                        "unsupported PLY version `{version}`: only 1.0 is read"
                    )));
                }
                if format_seen {
                    return Err(err("second `format` line".into()));
                }
                format_seen = true;
            }
            "comment" => {
                let text = line.trim_start()["comment".len()..].trim();
                if let Some(value) = text
                    .strip_prefix("time")
                    .filter(|v| v.is_empty() || v.starts_with(char::is_whitespace))
                {
                    let value = value.trim();
                    let t: f64 = value
                        .parse()
                        .map_err(|_| err(format!("the time `{value}` is not a number")))?;
                    if time.replace(t).is_some() {
                        return Err(err("second `comment time` line".into()));
                    }
                } else {
                    comments.push(text.to_string());
                }
            }
            "obj_info" => {}
            "element" => {
                let (Some(name), Some(count), None) = (words.next(), words.next(), words.next())
                else {
                    return Err(err("expected `element <name> <count>`".into()));
                };
                let count: usize = count.parse().map_err(|_| {
                    err(format!(
                        "the element count `{count}` is not a non-negative integer"
                    ))
                })?;
                if elements.iter().any(|e| e.name == name) {
                    return Err(err(format!("element `{name}` is declared twice")));
                }
                elements.push(ElementDef {
                    name: name.to_string(),
                    count,
                    properties: Vec::new(),
                });
            }
            "property" => {
                let Some(element) = elements.last_mut() else {
                    return Err(err("property before any `element` line".into()));
                };
                let (Some(ty), Some(name), None) = (words.next(), words.next(), words.next())
                else {
                    if ty_is_list(line) {
                        return Err(err(format!(
                            "list properties are not supported (element `{}`)",
                            element.name
                        )));
                    }
                    return Err(err("expected `property <type> <name>`".into()));
                };
                let ty = PlyScalarType::from_name(ty)
                    .ok_or_else(|| err(format!("unknown property type `{ty}`")))?;
                if element.properties.iter().any(|p| p.name == name) {
                    return Err(err(format!(
                        "property `{name}` is declared twice in element `{}`",
                        element.name
                    )));
                }
                element.properties.push(PlyProperty {
                    name: name.to_string(),
                    ty,
                });
            }
            "end_header" if words.next().is_none() => break,
            _ => return Err(err(format!("unknown header keyword `{keyword}`"))),
        }
    }
    if !format_seen {
        return Err("the header has no `format` line".into());
    }

    // Sizes, with overflow checks so that a corrupt count cannot trigger a huge allocation.
    let mut offset = 0usize;
    let mut vertex = None;
    for element in &elements {
        let stride: usize = element.properties.iter().map(|p| p.ty.size()).sum();
        let size = stride.checked_mul(element.count).ok_or_else(|| {
            format!(
                "element `{}` announces {} entries, more than any file can hold",
                element.name, element.count
            )
        })?;
        if element.name == "vertex" {
            vertex = Some((element, offset, stride));
        }
        offset = offset
            .checked_add(size)
            .ok_or_else(|| "the header announces more data than any file can hold".to_string())?;
    }
    let data = rest;
    if data.len() < offset {
        return Err(format!(
            "truncated: the header announces {offset} bytes of data ({}) but only {} bytes follow",
            elements
                .iter()
                .map(|e| format!("{} {}", e.count, e.name))
                .collect::<Vec<_>>()
                .join(", "),
            data.len()
        ));
    }
    if data.len() > offset {
        return Err(format!(
            "{} unexpected bytes after the {offset} bytes of data announced by the header",
            data.len() - offset
        ));
    }
    let Some((vertex, base, stride)) = vertex else {
        return Err("the header declares no `element vertex`".into());
    };

    let n = vertex.count;
    let mut columns = Vec::new();
    let mut ids = None;
    let mut prop_offset = 0;
    for prop in &vertex.properties {
        let size = prop.ty.size();
        let values = (0..n).map(|i| {
            let at = base + i * stride + prop_offset;
            prop.ty.decode_le(&data[at..at + size])
        });
        if prop.name == "id" {
            if !prop.ty.is_integer() {
                return Err(format!(
                    "property `id` has type `{}`; an integer type is expected",
                    prop.ty.name()
                ));
            }
            let mut list = Vec::with_capacity(n);
            for (i, v) in values.enumerate() {
                if v < 0.0 || v > f64::from(u32::MAX) {
                    return Err(format!(
                        "vertex {i} has the id {v}, which is not a valid u32"
                    ));
                }
                list.push(v as u32);
            }
            ids = Some(list);
        } else {
            columns.push(PlyColumn {
                name: prop.name.clone(),
                values: values.collect(),
            });
        }
        prop_offset += size;
    }

    Ok(PlyData {
        time,
        comments,
        vertex_count: n,
        properties: vertex.properties.clone(),
        columns,
        ids,
    })
}

fn ty_is_list(line: &str) -> bool {
    line.split_whitespace().nth(1) == Some("list")
}
