//! Where the elements of a URDF start in its text, for error messages.

use std::fmt;

use xml::common::Position;
use xml::reader::{EventReader, XmlEvent};

/// A place in a text file: a line and column (from 1) and what stands there.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Place {
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub column: usize,
    /// The element or key there, e.g. `<joint name="j">` or `frames.left_sole`.
    pub element: String,
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}, column {}, {}", self.line, self.column, self.element)
    }
}

/// One child of `<robot>` and the elements inside it.
#[derive(Debug, Clone)]
struct Entry {
    tag: String,
    name: Option<String>,
    at: (usize, usize),
    /// Paths below the entry (`inertial/inertia`), with their places, in document order.
    inner: Vec<(String, (usize, usize))>,
}

/// The places of a URDF's top-level elements (links, joints, ...) and of what they contain.
#[derive(Debug, Clone, Default)]
pub struct Places {
    root: Option<(usize, usize)>,
    entries: Vec<Entry>,
}

impl Places {
    /// Indexes `text`. Stops quietly at the first syntax error (the places before it stay).
    pub fn index(text: &str) -> Places {
        let mut places = Places::default();
        let mut reader = EventReader::new(text.as_bytes());
        let mut depth = 0usize;
        let mut path: Vec<String> = Vec::new();
        loop {
            match reader.next() {
                Ok(XmlEvent::StartElement { name, attributes, .. }) => {
                    let p = reader.position();
                    let at = (p.row as usize + 1, p.column as usize + 1);
                    depth += 1;
                    match depth {
                        1 => places.root = Some(at),
                        2 => {
                            let name_attr = attributes
                                .iter()
                                .find(|a| a.name.local_name == "name")
                                .map(|a| a.value.clone());
                            places.entries.push(Entry {
                                tag: name.local_name,
                                name: name_attr,
                                at,
                                inner: Vec::new(),
                            });
                            path.clear();
                        }
                        _ => {
                            path.push(name.local_name);
                            if let Some(e) = places.entries.last_mut() {
                                e.inner.push((path.join("/"), at));
                            }
                        }
                    }
                }
                Ok(XmlEvent::EndElement { .. }) => {
                    if depth > 2 {
                        path.pop();
                    }
                    depth = depth.saturating_sub(1);
                }
                Ok(XmlEvent::EndDocument) | Err(_) => break,
                Ok(_) => {}
            }
        }
        places
    }

    /// The `<robot>` element.
    pub fn robot(&self) -> Option<Place> {
        self.root.map(|(line, column)| Place { line, column, element: "<robot>".into() })
    }

    /// The `n`-th (from 0) top-level element `<tag name="name">`.
    pub fn nth(&self, tag: &str, name: &str, n: usize) -> Option<Place> {
        self.entries
            .iter()
            .filter(|e| e.tag == tag && e.name.as_deref() == Some(name))
            .nth(n)
            .map(|e| Place { line: e.at.0, column: e.at.1, element: describe(tag, name) })
    }

    /// The first top-level element `<tag name="name">`, e.g. `element("joint", "knee")`.
    pub fn element(&self, tag: &str, name: &str) -> Option<Place> {
        self.nth(tag, name, 0)
    }

    /// The `k`-th (from 0) element at `path` inside `<tag name="name">`, e.g.
    /// `inside("link", "foot", "collision", 1)` or `inside("link", "foot", "inertial/inertia",
    /// 0)`; the enclosing element when there is no such one.
    pub fn inside(&self, tag: &str, name: &str, path: &str, k: usize) -> Option<Place> {
        let e = self.entries.iter().find(|e| e.tag == tag && e.name.as_deref() == Some(name))?;
        let outer = describe(tag, name);
        Some(match e.inner.iter().filter(|(p, _)| p == path).nth(k) {
            Some((p, at)) => {
                let leaf = p.rsplit('/').next().unwrap_or(p);
                Place { line: at.0, column: at.1, element: format!("<{leaf}> in {outer}") }
            }
            None => Place { line: e.at.0, column: e.at.1, element: outer },
        })
    }
}

fn describe(tag: &str, name: &str) -> String {
    format!("<{tag} name=\"{name}\">")
}
