//! Particle frames as VTK XML UnstructuredGrid files (`.vtu`) for ParaView, and a reader for
//! such files.
//!
//! The same [`Frame`] as the PLY frames, laid out the way ParaView expects particles:
//!
//! - `Points`: the positions (3 components);
//! - `PointData`: `velocity` (3 components, the active vectors), `density` (the active
//!   scalars), `pressure`, the extra scalar fields in their order, `id` (`UInt32`) and, where
//!   present, `material` (`Int32`);
//! - `Cells`: one vertex cell (VTK type 1) per point, so that ParaView draws the particles in
//!   every representation and readers built on meshio (Blender's Sequence Loader) know the
//!   cells; connectivity and offsets as `Int64`, types as `UInt8`;
//! - `FieldData`: `TimeValue`, the simulated time, which ParaView reads as the time of a file
//!   opened on its own.
//!
//! Floats are written in the precision of `Real` (`Float64`, or `Float32` with the `f32`
//! feature), so a frame reads back exactly. All arrays are binary, little-endian and *raw
//! appended*: the XML header names each array and its offset, and after
//! `<AppendedData encoding="raw">` and a `_` follow the arrays in order, each as a `UInt64`
//! byte count and the bytes (`header_type="UInt64"`, so a frame may exceed 4 GiB). Raw
//! appended data is the most compact form VTK reads (no base64 inflation) and needs no
//! encoder. Header comments of a [`Frame`] are PLY-only and not written here.

use std::io::{self, Write};
use std::mem::size_of;
use std::path::Path;

use sph_kernels::math::{Real, Vector};

use crate::fs::write_atomic;
use crate::xml::{self, Tag, TagKind};
use crate::{Frame, IoError};

/// The name of the velocity array; extra scalar fields may not use it (nor any of
/// [`crate::RESERVED_PLY_NAMES`]).
pub const VTU_VELOCITY: &str = "velocity";

/// The name of the `FieldData` array that holds the simulated time.
const TIME_VALUE: &str = "TimeValue";

/// The VTK type of `Real`.
const REAL_TYPE: &str = if size_of::<Real>() == 8 {
    "Float64"
} else {
    "Float32"
};

/// VTK cell type of a vertex.
const VTK_VERTEX: u8 = 1;

/// The values of one array to be written.
enum Values<'a> {
    Reals(&'a [Real]),
    Vectors(&'a [Vector]),
    UInt32(&'a [u32]),
    /// Material indices, widened to `Int32`.
    Materials(&'a [u16]),
    Float64(f64),
    /// `first, first + 1, ..., first + n - 1` as `Int64` (connectivity and offsets of the
    /// vertex cells).
    Range {
        first: i64,
        n: usize,
    },
    /// `n` times the same `UInt8` (the cell types).
    Repeat {
        value: u8,
        n: usize,
    },
}

impl Values<'_> {
    fn vtk_type(&self) -> &'static str {
        match self {
            Values::Reals(_) | Values::Vectors(_) => REAL_TYPE,
            Values::UInt32(_) => "UInt32",
            Values::Materials(_) => "Int32",
            Values::Float64(_) => "Float64",
            Values::Range { .. } => "Int64",
            Values::Repeat { .. } => "UInt8",
        }
    }

    fn byte_len(&self) -> u64 {
        let bytes = match self {
            Values::Reals(v) => std::mem::size_of_val(*v),
            Values::Vectors(v) => v.len() * 3 * size_of::<Real>(),
            Values::UInt32(v) => v.len() * 4,
            Values::Materials(v) => v.len() * 4,
            Values::Float64(_) => 8,
            Values::Range { n, .. } => n * 8,
            Values::Repeat { n, .. } => *n,
        };
        bytes as u64
    }

    fn write(&self, out: &mut dyn Write) -> io::Result<()> {
        match self {
            Values::Reals(v) => v.iter().try_for_each(|x| out.write_all(&x.to_le_bytes())),
            Values::Vectors(v) => v.iter().try_for_each(|p| {
                out.write_all(&p.x.to_le_bytes())?;
                out.write_all(&p.y.to_le_bytes())?;
                out.write_all(&p.z.to_le_bytes())
            }),
            Values::UInt32(v) => v.iter().try_for_each(|x| out.write_all(&x.to_le_bytes())),
            Values::Materials(v) => v
                .iter()
                .try_for_each(|&x| out.write_all(&i32::from(x).to_le_bytes())),
            Values::Float64(x) => out.write_all(&x.to_le_bytes()),
            Values::Range { first, n } => {
                (0..*n as i64).try_for_each(|i| out.write_all(&(first + i).to_le_bytes()))
            }
            Values::Repeat { value, n } => (0..*n).try_for_each(|_| out.write_all(&[*value])),
        }
    }
}

/// One `DataArray` of the file.
struct Array<'a> {
    name: &'a str,
    components: usize,
    values: Values<'a>,
}

impl<'a> Array<'a> {
    fn new(name: &'a str, values: Values<'a>) -> Self {
        let components = if matches!(values, Values::Vectors(_)) {
            3
        } else {
            1
        };
        Array {
            name,
            components,
            values,
        }
    }
}

/// The arrays of `frame` per section, in file order.
struct Layout<'a> {
    field: Vec<Array<'a>>,
    point_data: Vec<Array<'a>>,
    points: Vec<Array<'a>>,
    cells: Vec<Array<'a>>,
}

impl<'a> Layout<'a> {
    fn of(frame: &Frame<'a>) -> Self {
        let n = frame.len();
        let mut point_data = vec![
            Array::new(VTU_VELOCITY, Values::Vectors(frame.velocity)),
            Array::new("density", Values::Reals(frame.density)),
            Array::new("pressure", Values::Reals(frame.pressure)),
        ];
        point_data.extend(
            frame
                .scalars
                .iter()
                .map(|(name, values)| Array::new(name, Values::Reals(values))),
        );
        point_data.push(Array::new("id", Values::UInt32(frame.id)));
        if let Some(material) = frame.material {
            point_data.push(Array::new("material", Values::Materials(material)));
        }
        let cells = vec![
            Array::new("connectivity", Values::Range { first: 0, n }),
            Array::new("offsets", Values::Range { first: 1, n }),
            Array::new(
                "types",
                Values::Repeat {
                    value: VTK_VERTEX,
                    n,
                },
            ),
        ];
        Layout {
            field: vec![Array::new(TIME_VALUE, Values::Float64(frame.time))],
            point_data,
            points: vec![Array::new("position", Values::Vectors(frame.position))],
            cells,
        }
    }

    fn arrays(&self) -> impl Iterator<Item = &Array<'a>> {
        self.field
            .iter()
            .chain(&self.point_data)
            .chain(&self.points)
            .chain(&self.cells)
    }

    /// The XML up to and including the `_` that starts the appended data.
    fn header(&self, n: usize) -> String {
        let mut offset = 0u64;
        let mut section = |out: &mut String, arrays: &[Array<'_>], tuples: Option<usize>| {
            for a in arrays {
                out.push_str(&format!(
                    "      <DataArray type=\"{}\" Name=\"{}\"",
                    a.values.vtk_type(),
                    xml::escape_attribute(a.name)
                ));
                if a.components != 1 {
                    out.push_str(&format!(" NumberOfComponents=\"{}\"", a.components));
                }
                if let Some(t) = tuples {
                    out.push_str(&format!(" NumberOfTuples=\"{t}\""));
                }
                out.push_str(&format!(" format=\"appended\" offset=\"{offset}\"/>\n"));
                offset += 8 + a.values.byte_len();
            }
        };
        let mut h = String::with_capacity(2048);
        h.push_str("<?xml version=\"1.0\"?>\n");
        h.push_str(
            "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
             header_type=\"UInt64\">\n  <UnstructuredGrid>\n    <FieldData>\n",
        );
        section(&mut h, &self.field, Some(1));
        h.push_str("    </FieldData>\n");
        h.push_str(&format!(
            "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n"
        ));
        h.push_str(&format!(
            "    <PointData Scalars=\"density\" Vectors=\"{VTU_VELOCITY}\">\n"
        ));
        section(&mut h, &self.point_data, None);
        h.push_str("    </PointData>\n    <Points>\n");
        section(&mut h, &self.points, None);
        h.push_str("    </Points>\n    <Cells>\n");
        section(&mut h, &self.cells, None);
        h.push_str("    </Cells>\n    </Piece>\n  </UnstructuredGrid>\n");
        h.push_str("  <AppendedData encoding=\"raw\">\n   _");
        h
    }
}

/// Writes `frame` to `path` as a VTK XML UnstructuredGrid file (see the module documentation),
/// atomically like [`crate::write_ply`]. An existing file is replaced; the folder must exist.
///
/// # Example
///
/// ```
/// use sph_io::{Frame, read_vtu, write_vtu};
/// use sph_kernels::math::vector;
///
/// let position = [vector(0.0, 0.0, 0.0), vector(0.1, 0.0, 0.0)];
/// let velocity = [vector(0.0, -1.0, 0.0); 2];
/// let frame = Frame::new(0.25, &position, &velocity, &[1000.0, 1001.0], &[0.0, 12.5], &[0, 1]);
///
/// let path = std::env::temp_dir().join(format!("sph_io_doc_{}.vtu", std::process::id()));
/// write_vtu(&path, &frame)?;
/// let data = read_vtu(&path)?;
/// assert_eq!(data.time, Some(0.25));
/// assert_eq!(data.point_array("pressure").unwrap().values, [0.0, 12.5]);
/// std::fs::remove_file(&path).unwrap();
/// # Ok::<(), sph_io::IoError>(())
/// ```
///
/// # Errors
///
/// [`IoError::InvalidFrame`] when the slices differ in length or a field name is empty, not a
/// plain identifier, duplicated or reserved (`velocity` included); [`IoError::Io`] when the
/// file cannot be written. Every error names `path`; no temporary file is left behind.
pub fn write_vtu(path: impl AsRef<Path>, frame: &Frame<'_>) -> Result<(), IoError> {
    let path = path.as_ref();
    let invalid = |reason| IoError::InvalidFrame {
        path: path.to_path_buf(),
        reason,
    };
    frame.validate_fields().map_err(invalid)?;
    if frame.scalars.iter().any(|(name, _)| *name == VTU_VELOCITY) {
        return Err(invalid(format!(
            "scalar field name `{VTU_VELOCITY}` is reserved for the velocity array"
        )));
    }
    let layout = Layout::of(frame);
    let header = layout.header(frame.len());
    write_atomic(path, |out| {
        out.write_all(header.as_bytes())?;
        for array in layout.arrays() {
            out.write_all(&array.values.byte_len().to_le_bytes())?;
            array.values.write(out)?;
        }
        out.write_all(b"\n  </AppendedData>\n</VTKFile>\n")
    })
}

/// One `DataArray` read back, its values converted to f64 (exactly for the floats and for
/// integers up to 2^53).
#[derive(Debug, Clone, PartialEq)]
pub struct VtuArray {
    /// The `Name` attribute.
    pub name: String,
    /// The VTK type as written in the file (`Float64`, `Int32`, ...).
    pub vtk_type: String,
    /// Components per tuple (3 for vectors).
    pub components: usize,
    /// All values, tuple after tuple.
    pub values: Vec<f64>,
}

impl VtuArray {
    /// The values as 3-vectors, if the array has 3 components.
    pub fn vectors(&self) -> Option<Vec<[f64; 3]>> {
        (self.components == 3).then(|| {
            self.values
                .chunks_exact(3)
                .map(|c| [c[0], c[1], c[2]])
                .collect()
        })
    }
}

/// The content of a `.vtu` particle file, as returned by [`read_vtu`].
#[derive(Debug, Clone, PartialEq)]
pub struct VtuData {
    /// The simulated time from the `TimeValue` field, if there is one.
    pub time: Option<f64>,
    /// `NumberOfPoints` of the piece.
    pub point_count: usize,
    /// `NumberOfCells` of the piece.
    pub cell_count: usize,
    /// The point positions.
    pub points: Vec<[f64; 3]>,
    /// The arrays of `PointData`, in file order.
    pub point_data: Vec<VtuArray>,
    /// The arrays of `Cells` (`connectivity`, `offsets`, `types`).
    pub cells: Vec<VtuArray>,
}

impl VtuData {
    /// The `PointData` array `name`.
    pub fn point_array(&self, name: &str) -> Option<&VtuArray> {
        self.point_data.iter().find(|a| a.name == name)
    }

    /// The `Cells` array `name`.
    pub fn cell_array(&self, name: &str) -> Option<&VtuArray> {
        self.cells.iter().find(|a| a.name == name)
    }
}

/// Reads a `.vtu` file of the kind [`write_vtu`] writes: one piece, little-endian raw appended
/// arrays with `UInt64` (or `UInt32`) headers, of the types `Float32`, `Float64`, `Int32`,
/// `UInt32`, `Int64` and `UInt8`. Inline (ASCII or base64) and compressed arrays are
/// rejected.
///
/// # Errors
///
/// [`IoError::Io`] if the file cannot be read, [`IoError::Vtk`] naming the file, the element
/// or array and the reason otherwise.
pub fn read_vtu(path: impl AsRef<Path>) -> Result<VtuData, IoError> {
    xml::read_vtk_file(path.as_ref(), parse)
}

/// Where an array of the file belongs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Section {
    Field,
    PointData,
    Points,
    Cells,
}

/// An array announced by the header, before its data is read.
struct Announced {
    section: Section,
    name: String,
    vtk_type: String,
    components: usize,
    tuples: Option<usize>,
    offset: usize,
}

fn find(bytes: &[u8], what: &[u8], from: usize) -> Option<usize> {
    bytes
        .get(from..)?
        .windows(what.len())
        .position(|w| w == what)
        .map(|p| p + from)
}

fn parse(bytes: &[u8]) -> Result<VtuData, String> {
    let start = find(bytes, b"<AppendedData", 0)
        .ok_or("no <AppendedData> element (only appended arrays are read)")?;
    let tag_end = find(bytes, b">", start).ok_or("the <AppendedData> tag is not closed")?;
    let header = std::str::from_utf8(&bytes[..=tag_end])
        .map_err(|_| "the XML header is not valid UTF-8 text".to_string())?;
    let tags = xml::tags(header)?;

    let root = xml::vtk_root(&tags, "UnstructuredGrid")?;
    if root.attribute("byte_order") != Some("LittleEndian") {
        return Err("only byte_order=\"LittleEndian\" is read".into());
    }
    let header_size = match root.attribute("header_type").unwrap_or("UInt32") {
        "UInt32" => 4,
        "UInt64" => 8,
        other => return Err(format!("<VTKFile> has the unknown header_type {other:?}")),
    };
    if root.attribute("compressor").is_some() {
        return Err("compressed files are not read".into());
    }

    let mut section = None;
    let mut counts = None;
    let mut announced = Vec::new();
    for tag in &tags[1..] {
        match (tag.name, tag.kind) {
            ("FieldData", TagKind::Open) => section = Some(Section::Field),
            ("PointData", TagKind::Open) => section = Some(Section::PointData),
            ("Points", TagKind::Open) => section = Some(Section::Points),
            ("Cells", TagKind::Open) => section = Some(Section::Cells),
            ("FieldData" | "PointData" | "Points" | "Cells", TagKind::Close) => section = None,
            ("Piece", TagKind::Open) => {
                if counts.is_some() {
                    return Err("the file has more than one <Piece>; one is read".into());
                }
                counts = Some((
                    tag.parse::<usize>("NumberOfPoints")?,
                    tag.parse::<usize>("NumberOfCells")?,
                ));
            }
            ("DataArray", kind) => {
                let section = section.ok_or_else(|| {
                    format!(
                        "DataArray `{}` stands outside FieldData, PointData, Points and Cells",
                        tag.attribute("Name").unwrap_or("")
                    )
                })?;
                announced.push(announce(tag, kind, section)?);
            }
            ("AppendedData", TagKind::Open) if tag.attribute("encoding") != Some("raw") => {
                return Err(format!(
                    "<AppendedData> has encoding {:?}; only `raw` is read",
                    tag.attribute("encoding").unwrap_or("")
                ));
            }
            _ => {}
        }
    }
    let (point_count, cell_count) = counts.ok_or("the file has no <Piece>")?;

    // The data begins after white space and the `_` marker.
    let mut at = tag_end + 1;
    while bytes.get(at).is_some_and(u8::is_ascii_whitespace) {
        at += 1;
    }
    if bytes.get(at) != Some(&b'_') {
        return Err("the appended data does not start with `_`".into());
    }
    let data = &bytes[at + 1..];

    let mut data_end = 0;
    let mut out = VtuData {
        time: None,
        point_count,
        cell_count,
        points: Vec::new(),
        point_data: Vec::new(),
        cells: Vec::new(),
    };
    let mut points = None;
    for a in announced {
        let (array, end) = read_array(&a, data, header_size, point_count, cell_count)?;
        data_end = data_end.max(end);
        match a.section {
            Section::Field if a.name == TIME_VALUE => out.time = array.values.first().copied(),
            Section::Field => {}
            Section::PointData => out.point_data.push(array),
            Section::Points => {
                points = Some(
                    array
                        .vectors()
                        .ok_or("the Points array needs 3 components")?,
                );
            }
            Section::Cells => out.cells.push(array),
        }
    }
    out.points = points.ok_or("the piece has no Points array")?;

    let tail = std::str::from_utf8(&data[data_end..])
        .map_err(|_| "unexpected bytes after the appended arrays".to_string())?;
    let closing: Option<Vec<_>> = xml::tags(tail)
        .ok()
        .map(|tags| tags.iter().map(|t| (t.name, t.kind)).collect());
    let expected = [
        ("AppendedData", TagKind::Close),
        ("VTKFile", TagKind::Close),
    ];
    if closing.as_deref() != Some(&expected[..]) {
        return Err(
            "the appended arrays are not followed by </AppendedData></VTKFile> \
                    (truncated or trailing data?)"
                .into(),
        );
    }
    Ok(out)
}

fn announce(tag: &Tag<'_>, kind: TagKind, section: Section) -> Result<Announced, String> {
    let name = tag.require("Name")?.to_string();
    let what = |reason: String| format!("DataArray `{name}`: {reason}");
    if kind != TagKind::Empty || tag.attribute("format") != Some("appended") {
        return Err(what(format!(
            "has format {:?}; only `appended` arrays are read",
            tag.attribute("format").unwrap_or("")
        )));
    }
    let components = match tag.attribute("NumberOfComponents") {
        None => 1,
        Some(_) => tag.parse::<usize>("NumberOfComponents").map_err(what)?,
    };
    if components == 0 {
        return Err(what("NumberOfComponents is 0".into()));
    }
    let tuples = match tag.attribute("NumberOfTuples") {
        None => None,
        Some(_) => Some(tag.parse::<usize>("NumberOfTuples").map_err(what)?),
    };
    Ok(Announced {
        section,
        vtk_type: tag.require("type").map_err(what)?.to_string(),
        components,
        tuples,
        offset: tag.parse::<usize>("offset").map_err(what)?,
        name,
    })
}

/// Reads the array `a` from the appended `data`; the array and where its bytes end.
fn read_array(
    a: &Announced,
    data: &[u8],
    header_size: usize,
    points: usize,
    cells: usize,
) -> Result<(VtuArray, usize), String> {
    let what = |reason: String| format!("DataArray `{}`: {reason}", a.name);
    let size = type_size(&a.vtk_type)
        .ok_or_else(|| what(format!("the type {:?} is not read", a.vtk_type)))?;
    let header = data
        .get(a.offset..a.offset + header_size)
        .ok_or_else(|| what(format!("offset {} lies beyond the data", a.offset)))?;
    let mut len = [0u8; 8];
    len[..header_size].copy_from_slice(header);
    let len = usize::try_from(u64::from_le_bytes(len))
        .map_err(|_| what("the byte count does not fit this machine".into()))?;
    let begin = a.offset + header_size;
    let body = begin
        .checked_add(len)
        .and_then(|end| data.get(begin..end))
        .ok_or_else(|| {
            what(format!(
                "{len} bytes announced but the file ends first (truncated?)"
            ))
        })?;
    if len % (size * a.components) != 0 {
        return Err(what(format!(
            "{len} bytes are not whole tuples of {} {}",
            a.components, a.vtk_type
        )));
    }
    let tuples = len / (size * a.components);
    let expected = match (a.section, a.name.as_str()) {
        (Section::Points | Section::PointData, _) => Some(points),
        (Section::Cells, "offsets" | "types") => Some(cells),
        _ => a.tuples,
    };
    if let Some(expected) = expected.filter(|e| *e != tuples) {
        return Err(what(format!(
            "{tuples} tuples, but {expected} are expected"
        )));
    }
    let values = body
        .chunks_exact(size)
        .map(|b| decode_le(&a.vtk_type, b))
        .collect();
    let array = VtuArray {
        name: a.name.clone(),
        vtk_type: a.vtk_type.clone(),
        components: a.components,
        values,
    };
    Ok((array, begin + len))
}

fn type_size(vtk_type: &str) -> Option<usize> {
    Some(match vtk_type {
        "UInt8" => 1,
        "Int32" | "UInt32" | "Float32" => 4,
        "Int64" | "Float64" => 8,
        _ => return None,
    })
}

/// One little-endian value of `vtk_type` (one of [`type_size`]'s); `b` has its size.
fn decode_le(vtk_type: &str, b: &[u8]) -> f64 {
    let word = |n: usize| {
        let mut w = [0u8; 8];
        w[..n].copy_from_slice(&b[..n]);
        w
    };
    match vtk_type {
        "UInt8" => f64::from(b[0]),
        "Int32" => f64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        "UInt32" => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        "Float32" => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        "Int64" => i64::from_le_bytes(word(8)) as f64,
        _ => f64::from_le_bytes(word(8)),
    }
}
