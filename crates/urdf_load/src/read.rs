//! URDF text → urdf-rs robot, visual-only parts removed.

use rustyxml::{Element, Xml};

use crate::error::{UrdfError, one_line};
use crate::places::Places;

/// A URDF as read: the urdf-rs robot and where its elements are in the text.
#[derive(Debug, Clone)]
pub struct Parsed {
    /// Links (without `visual`s), joints; `materials` is always empty.
    pub robot: urdf_rs::Robot,
    /// The places of the text's elements.
    pub places: Places,
}

/// Reads URDF text.
///
/// Only `<link>` and `<joint>` are read, and in links everything but `<visual>`: the model
/// and the simulator use neither visuals, materials, textures, Gazebo nor transmission
/// blocks, so a malformed one (an empty `<texture/>`, a `<material>` without a name) does
/// not refuse the robot, as in Pinocchio. Mimic joints are read as written
/// ([`crate::lock_mimic_joints`] resolves them).
pub fn read(text: &str) -> Result<Parsed, UrdfError> {
    let mut root: Element = text.parse().map_err(|e: rustyxml::BuilderError| {
        // RustyXML knows no place in the file: find the first XML error with xml-rs.
        syntax_error(text).unwrap_or_else(|| UrdfError::Syntax {
            line: 1,
            column: 1,
            message: one_line(&e.to_string()),
        })
    })?;
    let places = Places::index(text);
    // The children urdf-rs reads itself (it drops the others too); visuals removed.
    root.children
        .retain(|c| matches!(c, Xml::ElementNode(e) if e.name == "link" || e.name == "joint"));
    for c in &mut root.children {
        if let Xml::ElementNode(e) = c
            && e.name == "link"
        {
            e.children.retain(|c| !matches!(c, Xml::ElementNode(v) if v.name == "visual"));
        }
    }
    match urdf_rs::read_from_string(&root.to_string()) {
        Ok(robot) => Ok(Parsed { robot, places }),
        Err(e) => Err(UrdfError::Invalid {
            place: locate(root, &places),
            message: format!("invalid URDF: {}", one_line(&e.to_string())),
        }),
    }
}

/// Which element urdf-rs refused (it does not say): `<robot>` itself, else the first link
/// or joint that fails on its own. Only runs after a failure.
fn locate(mut root: Element, places: &Places) -> Option<crate::Place> {
    let children = std::mem::take(&mut root.children);
    if urdf_rs::read_from_string(&root.to_string()).is_err() {
        return places.robot();
    }
    let mut seen: Vec<(String, String)> = Vec::new();
    for c in children {
        let Xml::ElementNode(e) = &c else { continue };
        let name = e.get_attribute("name", None).unwrap_or("").to_string();
        let key = (e.name.clone(), name);
        let n = seen.iter().filter(|k| **k == key).count();
        let tag = e.name.clone();
        seen.push(key);
        let mut single = root.clone();
        single.children = vec![c];
        if urdf_rs::read_from_string(&single.to_string()).is_err() {
            let name = &seen.last().expect("just pushed").1;
            return places.nth(&tag, name, n);
        }
    }
    None
}

/// The first XML syntax error of `text`, with its line and column (xml-rs).
pub(crate) fn syntax_error(text: &str) -> Option<UrdfError> {
    use xml::common::Position;
    let reader = xml::reader::EventReader::new(text.as_bytes());
    for event in reader {
        match event {
            Ok(xml::reader::XmlEvent::EndDocument) => return None,
            Ok(_) => {}
            Err(e) => {
                let p = e.position();
                return Some(UrdfError::Syntax {
                    line: p.row as usize + 1,
                    column: p.column as usize + 1,
                    message: one_line(e.msg()),
                });
            }
        }
    }
    None
}
