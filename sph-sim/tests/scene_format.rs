//! `docs/scene-format.md` against the serde types of `Scene`.
//!
//! The document's field tables and its JSON examples are read and checked against what serde
//! itself reports: the examples walk every object of the format; at each one, an unknown key
//! makes serde list all the fields the object has (`deny_unknown_fields`), and an unknown tag
//! or enum value makes it list all the variants. So a field or a variant added to any type
//! reachable from `Scene` fails this test until it is documented and shown in an example. The
//! documented type, default and range of each field are checked too: the type against the
//! examples' values, the default by parsing the examples without the field and with the
//! documented default (the two scenes must be equal), the range by setting a value just outside
//! it and expecting `Scene::validate` to name the field.

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

use serde_json::Value;
use sph_sim::Scene;
use sph_sim::scene::FACE_NAMES;

/// Keys that select the variant of a tagged object.
const TAG_KEYS: [&str; 3] = ["type", "model", "mode"];
/// A key and a value that no type of the format accepts.
const PROBE: &str = "zz_not_a_field";

fn doc_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../docs/scene-format.md")
}

fn read_doc() -> String {
    let path = doc_path();
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// A documented field: its path and, for a field of one variant of a tagged object, the tag.
type Key = (String, Option<(String, String)>);

fn show(key: &Key) -> String {
    match &key.1 {
        None => format!("`{}`", key.0),
        Some((tag, value)) => format!("`{}` (when `{tag} = {value}`)", key.0),
    }
}

/// One row of a field table.
#[derive(Debug)]
struct Row {
    line: usize,
    path: String,
    when: Vec<(String, String)>,
    ty: String,
    default: String,
    allowed: String,
}

impl Row {
    fn keys(&self) -> Vec<Key> {
        if self.when.is_empty() {
            vec![(self.path.clone(), None)]
        } else {
            self.when
                .iter()
                .map(|w| (self.path.clone(), Some(w.clone())))
                .collect()
        }
    }

    /// The last segment of the path: the key in its object.
    fn name(&self) -> &str {
        self.path.rsplit('.').next().unwrap_or(&self.path)
    }
}

/// The text between the first pair of backticks of `cell`.
fn first_code(cell: &str) -> Option<&str> {
    let start = cell.find('`')? + 1;
    let len = cell[start..].find('`')?;
    Some(&cell[start..start + len])
}

/// Every text between backticks in `cell`.
fn codes(cell: &str) -> Vec<&str> {
    cell.split('`').skip(1).step_by(2).collect()
}

/// The rows of the field tables: table lines whose first cell is a path in backticks.
fn rows(doc: &str) -> Vec<Row> {
    const HEADER: &str = "| path | when | type | unit | default | allowed | meaning |";
    assert!(
        doc.contains(HEADER),
        "the field tables must have the header `{HEADER}`"
    );
    let mut rows = Vec::new();
    for (i, line) in doc.lines().enumerate() {
        if !line.starts_with("| `") {
            continue;
        }
        let cells: Vec<&str> = line
            .trim()
            .trim_matches('|')
            .split('|')
            .map(str::trim)
            .collect();
        assert_eq!(cells.len(), 7, "line {}: a field row has 7 cells", i + 1);
        let path = first_code(cells[0]).expect("path in backticks").to_string();
        let when = match first_code(cells[1]) {
            None => Vec::new(),
            Some(w) => {
                let (tag, values) = w
                    .split_once(" = ")
                    .unwrap_or_else(|| panic!("line {}: `when` reads `tag = a, b`", i + 1));
                values
                    .split(", ")
                    .map(|v| (tag.to_string(), v.to_string()))
                    .collect()
            }
        };
        rows.push(Row {
            line: i + 1,
            path,
            when,
            ty: first_code(cells[2]).unwrap_or(cells[2]).to_string(),
            default: cells[4].to_string(),
            allowed: cells[5].to_string(),
        });
    }
    rows
}

/// The ```json blocks of the document, each a complete scene, with the line it starts on.
fn examples(doc: &str) -> Vec<(usize, String)> {
    let mut blocks = Vec::new();
    let mut current: Option<(usize, String)> = None;
    for (i, line) in doc.lines().enumerate() {
        match &mut current {
            None if line.trim() == "```json" => current = Some((i + 1, String::new())),
            None => {}
            Some(_) if line.trim() == "```" => blocks.push(current.take().expect("open block")),
            Some((_, text)) => {
                text.push_str(line);
                text.push('\n');
            }
        }
    }
    assert!(current.is_none(), "unclosed ```json block");
    blocks
}

/// A step from a JSON value to one inside it.
#[derive(Debug, Clone)]
enum Seg {
    Key(String),
    Index(usize),
}

/// The path of a value as validation errors write it: `boundaries[1].radius`.
fn concrete(pointer: &[Seg]) -> String {
    let mut s = String::new();
    for seg in pointer {
        match seg {
            Seg::Key(k) if s.is_empty() => s.push_str(k),
            Seg::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

fn at_mut<'a>(root: &'a mut Value, pointer: &[Seg]) -> &'a mut Value {
    pointer.iter().fold(root, |v, seg| match seg {
        Seg::Key(k) => &mut v[k.as_str()],
        Seg::Index(i) => &mut v[*i],
    })
}

/// `root` with the object at `pointer` changed by `edit`.
fn edited(
    root: &Value,
    pointer: &[Seg],
    edit: impl FnOnce(&mut serde_json::Map<String, Value>),
) -> Value {
    let mut v = root.clone();
    edit(
        at_mut(&mut v, pointer)
            .as_object_mut()
            .expect("pointer to an object"),
    );
    v
}

/// The names serde lists after `expected` in an error: "expected one of `a`, `b`",
/// "expected `a` or `b`", "expected `a`"; empty for "there are no fields".
fn listed(message: &str) -> Option<BTreeSet<String>> {
    let rest = &message[message.find("expected")?..];
    Some(codes(rest).into_iter().map(String::from).collect())
}

fn parse(v: &Value) -> Result<Scene, String> {
    serde_json::from_value::<Scene>(v.clone()).map_err(|e| e.to_string())
}

/// What the examples hold of one field.
#[derive(Default)]
struct Seen {
    /// The field's values in the examples' resolved form (empty when no example sets it).
    values: Vec<Value>,
    /// The first place it occurs: the example's index and the path to the value.
    first: Option<(usize, Vec<Seg>)>,
}

/// Everything the examples show of the format, and what serde says about each object in them.
#[derive(Default)]
struct Walk {
    /// Every field serde knows at every object met.
    fields: BTreeMap<Key, Seen>,
    /// The variants of each tag and string enum, as serde lists them.
    variants: BTreeMap<Key, BTreeSet<String>>,
    /// The tag values the examples use.
    tags_used: BTreeSet<(String, String)>,
    problems: Vec<String>,
}

impl Walk {
    fn object(
        &mut self,
        example: usize,
        root: &Value,
        path: &str,
        pointer: &[Seg],
        when: Option<(String, String)>,
    ) {
        let object = pointer
            .iter()
            .fold(root, |v, seg| match seg {
                Seg::Key(k) => &v[k.as_str()],
                Seg::Index(i) => &v[*i],
            })
            .as_object()
            .expect("an object");
        let prefix = |name: &str| {
            if path.is_empty() {
                name.to_string()
            } else {
                format!("{path}.{name}")
            }
        };
        // The variant of this object, if it is tagged.
        let tag = TAG_KEYS
            .iter()
            .find_map(|t| object.get(*t).and_then(Value::as_str).map(|v| (*t, v)));
        let inner_when = match tag {
            Some((t, v)) => {
                self.tags_used.insert((prefix(t), v.to_string()));
                Some((t.to_string(), v.to_string()))
            }
            None => when.clone(),
        };
        // All the fields serde accepts here.
        let probe = edited(root, pointer, |o| {
            o.insert(PROBE.into(), Value::Null);
        });
        let mut names = match parse(&probe) {
            Ok(_) => {
                self.problems.push(format!(
                    "`{path}` accepts unknown fields (add #[serde(deny_unknown_fields)])"
                ));
                return;
            }
            Err(e) if e.contains("unknown field") => listed(&e).unwrap_or_default(),
            Err(e) => {
                self.problems
                    .push(format!("`{path}`: probing its fields gave `{e}`"));
                return;
            }
        };
        // The tag of an internally tagged enum is not among the fields serde lists.
        if let Some((t, _)) = tag {
            names.insert(t.to_string());
        }
        for name in names {
            let field_path = prefix(&name);
            let is_tag = tag.is_some_and(|(t, _)| t == name);
            let key: Key = (
                field_path.clone(),
                if is_tag {
                    when.clone()
                } else {
                    inner_when.clone()
                },
            );
            let entry = self.fields.entry(key.clone()).or_default();
            let Some(value) = object.get(&name) else {
                continue;
            };
            let mut field_pointer = pointer.to_vec();
            field_pointer.push(Seg::Key(name.clone()));
            entry.values.push(value.clone());
            entry.first.get_or_insert((example, field_pointer.clone()));
            match value {
                Value::Object(_) => {
                    self.object(example, root, &field_path, &field_pointer, key.1.clone())
                }
                Value::Array(items) => {
                    for (i, item) in items.iter().enumerate() {
                        if item.is_object() {
                            let mut p = field_pointer.clone();
                            p.push(Seg::Index(i));
                            self.object(
                                example,
                                root,
                                &format!("{field_path}[]"),
                                &p,
                                key.1.clone(),
                            );
                        }
                    }
                }
                Value::String(_) => {
                    let probe = edited(root, pointer, |o| {
                        o.insert(name.clone(), Value::String(PROBE.into()));
                    });
                    if let Err(e) = parse(&probe)
                        && e.contains("unknown variant")
                    {
                        self.variants.insert(key, listed(&e).unwrap_or_default());
                    }
                }
                _ => {}
            }
        }
    }
}

/// A documented type: `number` (a float), `integer`, `boolean`, `string`, `object`,
/// `[T, U, V]` (exactly these) or `[T, ...]` (any number of `T`).
#[derive(Debug)]
enum Ty {
    Number,
    Integer,
    Boolean,
    Str,
    Object,
    Tuple(Vec<Ty>),
    List(Box<Ty>),
}

fn parse_ty(s: &str) -> Result<Ty, String> {
    let s = s.trim();
    Ok(match s {
        "number" => Ty::Number,
        "integer" => Ty::Integer,
        "boolean" => Ty::Boolean,
        "string" => Ty::Str,
        "object" => Ty::Object,
        _ if s.starts_with('[') && s.ends_with(']') => {
            let inner = &s[1..s.len() - 1];
            let mut items = Vec::new();
            let (mut depth, mut start) = (0, 0);
            for (i, ch) in inner.char_indices() {
                match ch {
                    '[' => depth += 1,
                    ']' => depth -= 1,
                    ',' if depth == 0 => {
                        items.push(&inner[start..i]);
                        start = i + 1;
                    }
                    _ => {}
                }
            }
            items.push(&inner[start..]);
            if items.len() == 2 && items[1].trim() == "..." {
                Ty::List(Box::new(parse_ty(items[0])?))
            } else {
                Ty::Tuple(items.into_iter().map(parse_ty).collect::<Result<_, _>>()?)
            }
        }
        _ => return Err(format!("unknown type `{s}`")),
    })
}

fn matches(ty: &Ty, v: &Value) -> bool {
    match (ty, v) {
        (Ty::Number, Value::Number(n)) => n.is_f64(),
        (Ty::Integer, Value::Number(n)) => n.is_u64() || n.is_i64(),
        (Ty::Boolean, Value::Bool(_)) | (Ty::Str, Value::String(_)) => true,
        (Ty::Object, Value::Object(_)) => true,
        (Ty::Tuple(items), Value::Array(a)) => {
            items.len() == a.len() && items.iter().zip(a).all(|(t, v)| matches(t, v))
        }
        (Ty::List(item), Value::Array(a)) => a.iter().all(|v| matches(item, v)),
        _ => false,
    }
}

/// Values just outside a documented range `> a`, `>= a`, `(a, b]` or `[a, b]`.
fn outside(range: &str, integer: bool) -> Option<Vec<f64>> {
    let num = |s: &str| s.trim().parse::<f64>().ok();
    let below = |a: f64| if integer { a - 1.0 } else { a - 0.5 };
    if let Some(a) = range.strip_prefix(">= ") {
        return Some(vec![below(num(a)?)]);
    }
    if let Some(a) = range.strip_prefix("> ") {
        return Some(vec![num(a)?]);
    }
    let open = range.starts_with('(');
    if !(open || range.starts_with('[')) || !range.ends_with(']') {
        return None;
    }
    let (a, b) = range[1..range.len() - 1].split_once(',')?;
    let (a, b) = (num(a)?, num(b)?);
    let margin = (b - a) / 5.0;
    Some(vec![if open { a } else { a - margin }, b + margin])
}

struct Checked {
    rows: Vec<Row>,
    examples: Vec<Value>,
    walk: Walk,
    problems: Vec<String>,
}

impl Checked {
    /// Each documented key that an example holds, with its row, the example and the path to the
    /// key's first value there.
    fn placed(&self) -> Vec<(&Row, Key, &Value, &[Seg])> {
        let mut placed = Vec::new();
        for row in &self.rows {
            for key in row.keys() {
                if let Some((example, pointer)) =
                    self.walk.fields.get(&key).and_then(|s| s.first.as_ref())
                {
                    placed.push((row, key, &self.examples[*example], pointer.as_slice()));
                }
            }
        }
        placed
    }
}

/// Parses the document and walks its examples.
fn checked(doc: &str) -> Checked {
    let rows = rows(doc);
    let mut problems = Vec::new();
    let mut canonical = Vec::new();
    for (line, text) in examples(doc) {
        let origin = format!("docs/scene-format.md:{line}");
        match Scene::from_json_str(&text, &origin) {
            Ok(scene) => {
                if let Err(e) = scene.validate(&origin) {
                    problems.push(format!("the example does not validate: {e}"));
                }
                canonical.push(serde_json::to_value(&scene).expect("a scene serialises"));
            }
            Err(e) => problems.push(format!("the example does not parse: {e}")),
        }
    }
    assert!(
        canonical.len() >= 2,
        "the document needs a minimal and a full example"
    );
    let mut walk = Walk::default();
    for (i, example) in canonical.iter().enumerate() {
        walk.object(i, example, "", &[], None);
    }
    Checked {
        rows,
        examples: canonical,
        walk,
        problems,
    }
}

fn field_problems(doc: &str) -> Vec<String> {
    let Checked {
        rows,
        walk,
        mut problems,
        ..
    } = checked(doc);
    problems.extend(walk.problems.iter().cloned());
    let mut documented: BTreeMap<Key, usize> = BTreeMap::new();
    for row in &rows {
        for key in row.keys() {
            if let Some(first) = documented.insert(key.clone(), row.line) {
                problems.push(format!(
                    "line {}: {} is documented twice (first on line {first})",
                    row.line,
                    show(&key)
                ));
            }
        }
    }
    for (key, seen) in &walk.fields {
        if !documented.contains_key(key) {
            problems.push(format!(
                "{} is a field of the format but not documented",
                show(key)
            ));
        }
        if seen.values.is_empty() {
            problems.push(format!(
                "{} appears in no example (the full example should show every field)",
                show(key)
            ));
        }
    }
    for (key, line) in &documented {
        if !walk.fields.contains_key(key) {
            problems.push(format!(
                "line {line}: {} is documented but no such field exists",
                show(key)
            ));
        }
    }
    problems
}

fn enum_problems(doc: &str) -> Vec<String> {
    let Checked { rows, walk, .. } = checked(doc);
    let mut problems = Vec::new();
    for row in &rows {
        let listed: BTreeSet<String> = match row.allowed.split_once("one of") {
            Some((_, values)) => codes(values).into_iter().map(String::from).collect(),
            None => BTreeSet::new(),
        };
        for key in row.keys() {
            let is_tag = TAG_KEYS.contains(&row.name());
            let expected = match walk.variants.get(&key) {
                Some(variants) => variants.clone(),
                None if is_tag => continue, // reported by the fields test
                None if !listed.is_empty() => FACE_NAMES.iter().map(|f| f.to_string()).collect(),
                None => continue,
            };
            if listed != expected {
                problems.push(format!(
                    "line {}: {} lists {listed:?}; the code has {expected:?}",
                    row.line,
                    show(&key)
                ));
            }
            if is_tag {
                for variant in &expected {
                    if !walk
                        .tags_used
                        .contains(&(row.path.clone(), variant.clone()))
                    {
                        problems.push(format!(
                            "{} = `{variant}` appears in no example",
                            show(&key)
                        ));
                    }
                }
            }
        }
    }
    problems
}

fn type_problems(doc: &str) -> Vec<String> {
    let Checked { rows, walk, .. } = checked(doc);
    let mut problems = Vec::new();
    for row in &rows {
        let ty = match parse_ty(&row.ty) {
            Ok(ty) => ty,
            Err(e) => {
                problems.push(format!("line {}: {e}", row.line));
                continue;
            }
        };
        for key in row.keys() {
            let Some(seen) = walk.fields.get(&key) else {
                continue;
            };
            for v in seen.values.iter().filter(|v| !matches(&ty, v)) {
                problems.push(format!(
                    "line {}: {} is documented as `{}`, the code writes {v}",
                    row.line,
                    show(&key),
                    row.ty
                ));
            }
        }
    }
    problems
}

fn default_problems(doc: &str) -> Vec<String> {
    let checked = checked(doc);
    let mut problems = Vec::new();
    for (row, key, root, pointer) in checked.placed() {
        let (parent, name) = (&pointer[..pointer.len() - 1], row.name());
        let without = parse(&edited(root, parent, |o| {
            o.remove(name);
        }));
        if row.default == "required" {
            match without {
                Err(e) if e.contains(&format!("missing field `{name}`")) => {}
                other => problems.push(format!(
                    "line {}: {} is documented as required, but a scene without it gives {:?}",
                    row.line,
                    show(&key),
                    other.map(|_| "a scene")
                )),
            }
            continue;
        }
        let literal = if row.default.starts_with("unset") {
            Value::Null
        } else {
            match first_code(&row.default).map(serde_json::from_str::<Value>) {
                Some(Ok(v)) => v,
                _ => {
                    problems.push(format!(
                        "line {}: the default of {} must be `required`, `unset ...` or a \
                         JSON value in backticks",
                        row.line,
                        show(&key)
                    ));
                    continue;
                }
            }
        };
        let with = parse(&edited(root, parent, |o| {
            o.insert(name.to_string(), literal.clone());
        }));
        match (with, without) {
            (Ok(a), Ok(b)) if a == b => {}
            (Ok(_), Ok(_)) => problems.push(format!(
                "line {}: {} defaults to something else than {literal}",
                row.line,
                show(&key)
            )),
            (with, without) => problems.push(format!(
                "line {}: {}: with the documented default {:?}, without the field {:?}",
                row.line,
                show(&key),
                with.err(),
                without.err()
            )),
        }
    }
    problems
}

fn range_problems(doc: &str) -> Vec<String> {
    let checked = checked(doc);
    let mut problems = Vec::new();
    let mut ranges = 0;
    for (row, key, root, pointer) in checked.placed() {
        let integer = row.ty == "integer";
        if !(integer || row.ty == "number") {
            continue;
        }
        let Some(values) = first_code(&row.allowed).and_then(|r| outside(r, integer)) else {
            continue;
        };
        ranges += 1;
        let field = concrete(pointer);
        for &x in &values {
            let bad = if integer {
                serde_json::json!(x as i64)
            } else {
                serde_json::json!(x)
            };
            let mut v = root.clone();
            *at_mut(&mut v, pointer) = bad.clone();
            let scene = match parse(&v) {
                Ok(scene) => scene,
                Err(e) => {
                    problems.push(format!(
                        "line {}: {} = {bad} does not even parse: {e}",
                        row.line,
                        show(&key)
                    ));
                    continue;
                }
            };
            match scene.validate("test") {
                Err(e)
                    if e.path == field
                        || (field.starts_with(&format!("{}.", e.path))
                            && e.reason.contains(&format!("field `{}`", row.name()))) => {}
                other => problems.push(format!(
                    "line {}: {} = {bad} lies outside `{}` but validation gives {:?}",
                    row.line,
                    show(&key),
                    first_code(&row.allowed).unwrap_or_default(),
                    other.map_err(|e| e.to_string())
                )),
            }
        }
    }
    assert!(ranges > 20, "only {ranges} ranges were recognised");
    problems
}

/// A check of the document: the problems it finds.
type DocCheck = fn(&str) -> Vec<String>;

/// The checks of the document, by what they check.
const CHECKS: [(&str, DocCheck); 5] = [
    ("fields", field_problems),
    ("tags and enumerations", enum_problems),
    ("types", type_problems),
    ("defaults", default_problems),
    ("ranges", range_problems),
];

#[test]
fn the_document_matches_the_code() {
    let doc = read_doc();
    let problems: Vec<String> = CHECKS
        .iter()
        .flat_map(|(what, check)| check(&doc).into_iter().map(move |p| format!("{what}: {p}")))
        .collect();
    assert!(
        problems.is_empty(),
        "docs/scene-format.md differs from the code:\n  {}",
        problems.join("\n  ")
    );
}

#[test]
fn the_first_example_holds_only_required_fields() {
    let doc = read_doc();
    let rows = rows(&doc);
    let (line, text) = examples(&doc).into_iter().next().expect("an example");
    let raw: Value = serde_json::from_str(&text).expect("JSON");
    let required: BTreeSet<&str> = rows
        .iter()
        .filter(|r| r.default == "required" && !r.path.contains('.'))
        .map(|r| r.path.as_str())
        .collect();
    let top: BTreeSet<&str> = raw
        .as_object()
        .expect("an object")
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(
        top, required,
        "the minimal example (line {line}) should give exactly the required top-level fields"
    );
}

/// Each check finds the mistake it is there for: a field left out of the tables, a wrong type,
/// a wrong default, a wrong range, an enumeration value left out.
#[test]
fn the_checks_find_a_wrong_document() {
    let doc = read_doc();
    let line = doc
        .lines()
        .find(|l| l.starts_with("| `fps` "))
        .expect("the row of `fps`");
    let with = |from: &str, to: &str| {
        assert!(line.contains(from), "the row of `fps` has no {from}");
        doc.replace(line, &line.replace(from, to))
    };
    let without_row = doc.replace(&format!("{line}\n"), "");
    let found = |problems: Vec<String>| problems.iter().any(|p| p.contains("`fps`"));
    assert!(found(field_problems(&without_row)));
    assert!(found(type_problems(&with("`number`", "`integer`"))));
    assert!(found(default_problems(&with("`30.0`", "`25.0`"))));
    assert!(found(default_problems(&with("`30.0`", "required"))));
    assert!(found(range_problems(&with("`> 0`", "`> 1000`"))));
    let packing = doc
        .lines()
        .find(|l| l.starts_with("| `fluids[].packing` "))
        .expect("the row of `fluids[].packing`");
    let fewer = doc.replace(packing, &packing.replace(", `hexagonal`", ""));
    assert_ne!(
        fewer, doc,
        "the row of `fluids[].packing` lists `hexagonal`"
    );
    assert!(
        enum_problems(&fewer)
            .iter()
            .any(|p| p.contains("`fluids[].packing`"))
    );
}
