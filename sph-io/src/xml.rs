//! The subset of XML that the VTK files of this crate are made of: elements with attributes
//! and no text content, a declaration and comments. Enough to read back what
//! [`crate::write_vtu`] and [`crate::PvdWriter`] write, with errors that say what is wrong.

use std::borrow::Cow;
use std::path::Path;

use crate::IoError;
use crate::fs::read_file;

/// Reads the VTK file `path` with `parse`; its errors become [`IoError::Vtk`] naming `path`.
pub(crate) fn read_vtk_file<T>(
    path: &Path,
    parse: impl FnOnce(&[u8]) -> Result<T, String>,
) -> Result<T, IoError> {
    let bytes = read_file(path)?;
    parse(&bytes).map_err(|reason| IoError::Vtk {
        path: path.to_path_buf(),
        reason,
    })
}

/// How a tag opens or closes an element.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TagKind {
    /// `<Name ...>`
    Open,
    /// `</Name>`
    Close,
    /// `<Name .../>`
    Empty,
}

/// One tag with its attributes (values unescaped).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tag<'a> {
    pub name: &'a str,
    pub kind: TagKind,
    pub attributes: Vec<(&'a str, String)>,
}

impl Tag<'_> {
    /// The value of the attribute `key`, if present.
    pub fn attribute(&self, key: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v.as_str())
    }

    /// The value of the attribute `key`, or an error naming the element and the attribute.
    pub fn require(&self, key: &str) -> Result<&str, String> {
        self.attribute(key)
            .ok_or_else(|| format!("<{}> has no `{key}` attribute", self.name))
    }

    /// The attribute `key` parsed as `T`, or an error naming the element, the attribute and
    /// the value.
    pub fn parse<T: std::str::FromStr>(&self, key: &str) -> Result<T, String> {
        let value = self.require(key)?;
        value.trim().parse().map_err(|_| {
            format!(
                "<{}> attribute `{key}` = {value:?} is not a valid {}",
                self.name,
                std::any::type_name::<T>()
            )
        })
    }
}

/// The tags of `text` in order. Only white space may stand between tags; `<?...?>` and
/// comments are skipped.
pub(crate) fn tags(text: &str) -> Result<Vec<Tag<'_>>, String> {
    let mut out = Vec::new();
    let mut rest = text;
    loop {
        let Some(start) = rest.find('<') else {
            if !rest.trim().is_empty() {
                return Err(format!(
                    "unexpected text {:?} outside the tags",
                    excerpt(rest)
                ));
            }
            return Ok(out);
        };
        if !rest[..start].trim().is_empty() {
            return Err(format!(
                "unexpected text {:?} between the tags",
                excerpt(&rest[..start])
            ));
        }
        rest = &rest[start..];
        if let Some(body) = rest.strip_prefix("<!--") {
            let end = body.find("-->").ok_or("a comment `<!--` is not closed")?;
            rest = &body[end + 3..];
            continue;
        }
        if let Some(body) = rest.strip_prefix("<?") {
            let end = body.find("?>").ok_or("a declaration `<?` is not closed")?;
            rest = &body[end + 2..];
            continue;
        }
        let end = rest
            .find('>')
            .ok_or_else(|| format!("the tag {:?} is not closed", excerpt(rest)))?;
        out.push(parse_tag(&rest[1..end])?);
        rest = &rest[end + 1..];
    }
}

/// The inside of `<...>`.
fn parse_tag(inside: &str) -> Result<Tag<'_>, String> {
    if let Some(name) = inside.strip_prefix('/') {
        return Ok(Tag {
            name: name.trim(),
            kind: TagKind::Close,
            attributes: Vec::new(),
        });
    }
    let (body, kind) = match inside.strip_suffix('/') {
        Some(body) => (body, TagKind::Empty),
        None => (inside, TagKind::Open),
    };
    let name_end = body.find(char::is_whitespace).unwrap_or(body.len());
    let name = &body[..name_end];
    if name.is_empty() {
        return Err(format!("the tag <{inside}> has no element name"));
    }
    let mut attributes = Vec::new();
    let mut rest = body[name_end..].trim_start();
    while !rest.is_empty() {
        let eq = rest
            .find('=')
            .ok_or_else(|| format!("<{name}>: attribute {:?} has no value", excerpt(rest)))?;
        let key = rest[..eq].trim();
        let after = rest[eq + 1..].trim_start();
        let quote = after
            .chars()
            .next()
            .filter(|c| *c == '"' || *c == '\'')
            .ok_or_else(|| format!("<{name}>: the value of `{key}` is not quoted"))?;
        let close = after[1..]
            .find(quote)
            .ok_or_else(|| format!("<{name}>: the value of `{key}` is not closed"))?;
        let value = unescape(&after[1..1 + close])
            .map_err(|reason| format!("<{name}>: attribute `{key}`: {reason}"))?;
        if attributes.iter().any(|(k, _)| *k == key) {
            return Err(format!("<{name}>: attribute `{key}` appears twice"));
        }
        attributes.push((key, value));
        rest = after[close + 2..].trim_start();
    }
    Ok(Tag {
        name,
        kind,
        attributes,
    })
}

/// Replaces the five predefined entities and character references.
fn unescape(value: &str) -> Result<String, String> {
    let mut out = String::with_capacity(value.len());
    let mut rest = value;
    while let Some(amp) = rest.find('&') {
        out.push_str(&rest[..amp]);
        let semi = rest[amp..]
            .find(';')
            .ok_or_else(|| format!("the entity in {value:?} has no closing `;`"))?;
        let entity = &rest[amp + 1..amp + semi];
        let c = match entity {
            "amp" => '&',
            "lt" => '<',
            "gt" => '>',
            "quot" => '"',
            "apos" => '\'',
            _ => entity
                .strip_prefix("#x")
                .map(|hex| u32::from_str_radix(hex, 16))
                .or_else(|| entity.strip_prefix('#').map(str::parse))
                .and_then(Result::ok)
                .and_then(char::from_u32)
                .ok_or_else(|| format!("unknown entity `&{entity};`"))?,
        };
        out.push(c);
        rest = &rest[amp + semi + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

/// `value` with `&`, `<`, `>` and `"` escaped, for a double-quoted attribute.
pub(crate) fn escape_attribute(value: &str) -> Cow<'_, str> {
    if !value.contains(['&', '<', '>', '"']) {
        return Cow::Borrowed(value);
    }
    let mut out = String::with_capacity(value.len() + 16);
    for c in value.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    Cow::Owned(out)
}

/// The root `<VTKFile>` tag of `tags`, checked to be of `file_type` (`UnstructuredGrid`,
/// `Collection`).
pub(crate) fn vtk_root<'t, 'a>(
    tags: &'t [Tag<'a>],
    file_type: &str,
) -> Result<&'t Tag<'a>, String> {
    let root = tags
        .first()
        .filter(|t| t.name == "VTKFile" && t.kind == TagKind::Open)
        .ok_or("the file does not start with a <VTKFile> element (not a VTK XML file?)")?;
    match root.attribute("type") {
        Some(t) if t == file_type => Ok(root),
        other => Err(format!(
            "<VTKFile> has type {:?}; `{file_type}` is expected",
            other.unwrap_or("")
        )),
    }
}

/// The first characters of `text`, for messages.
fn excerpt(text: &str) -> String {
    text.trim().chars().take(40).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_tags_attributes_and_entities() {
        let text = "<?xml version=\"1.0\"?>\n<!-- a -> b -->\n<A x=\"1\" y='a &amp; &#x41;&#66;'>\
                    <B z=\"&lt;&quot;&gt;\"/></A>";
        let tags = tags(text).unwrap();
        assert_eq!(tags.len(), 3);
        assert_eq!((tags[0].name, tags[0].kind), ("A", TagKind::Open));
        assert_eq!(tags[0].attribute("y"), Some("a & AB"));
        assert_eq!(tags[0].parse::<u32>("x"), Ok(1));
        assert_eq!(tags[1].kind, TagKind::Empty);
        assert_eq!(tags[1].attribute("z"), Some("<\">"));
        assert_eq!((tags[2].name, tags[2].kind), ("A", TagKind::Close));
    }

    #[test]
    fn escaping_round_trips() {
        let value = "a&b <c> \"d\"";
        let text = format!("<A v=\"{}\"/>", escape_attribute(value));
        assert_eq!(tags(&text).unwrap()[0].attribute("v"), Some(value));
    }

    #[test]
    fn malformed_text_is_an_error() {
        for (text, expected) in [
            ("<A x=1/>", "not quoted"),
            ("<A x=\"1/>", "not closed"),
            ("<A x=\"&bogus;\"/>", "unknown entity"),
            ("<A/> stray", "unexpected text"),
            ("<A x=\"1\" x=\"2\"/>", "appears twice"),
            ("<A", "not closed"),
        ] {
            let err = tags(text).unwrap_err();
            assert!(err.contains(expected), "{text}: {err}");
        }
    }
}
