//! Junction files: a junction described in TOML, for junctions without a SUMO network
//! (`docs/JUNCTIONS.md` has the format). Lanes with identifiers and arms, movements between
//! them with either a path in the plane (zones derived, [`super::zones`]) or a path length and
//! its zones. Every error names its field.

use super::polyline::{Point, Polyline};
use super::zones::ZoneOptions;
use super::{turn_of, LaneId, Map, MapLane, MapMovement, MapPath, Turn};
use crate::error::{toml_field, JunctionFileError};
use serde::Deserialize;

/// A junction file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JunctionFile {
    /// The junction's name.
    pub name: String,
    /// How zones are derived from paths (defaults: [`ZoneOptions::default`]).
    #[serde(default)]
    pub zones: Option<ZonesSpec>,
    /// The lanes, incoming ones in precedence order.
    pub lanes: Vec<LaneSpec>,
    /// The movements.
    pub movements: Vec<MovementSpec>,
}

/// `[zones]`: the derivation's vehicle width and margin.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZonesSpec {
    /// Vehicle width, metres.
    pub width_m: Option<f64>,
    /// Margin added to the width, metres.
    pub margin_m: Option<f64>,
}

/// Whether a lane leads into the junction or out of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// An incoming lane.
    In,
    /// An outgoing lane.
    Out,
}

/// `[[lanes]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaneSpec {
    /// Identifier, 0..=255, unique.
    pub id: u8,
    /// `in` or `out`.
    pub direction: Direction,
    /// The arm, counter-clockwise from 0.
    pub arm: u8,
    /// A name for reports (default: the identifier).
    pub name: Option<String>,
}

/// `[[movements]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovementSpec {
    /// The incoming lane's identifier.
    pub from: u8,
    /// The outgoing lane's identifier.
    pub to: u8,
    /// `left`, `straight` or `right`; default: from the path's headings.
    pub turn: Option<String>,
    /// The path from the stop line to the outgoing lane, `[[x, y], …]` in metres.
    pub path: Option<Vec<Point>>,
    /// The path length, when zones are given instead of a path.
    pub length_m: Option<f64>,
    /// The zones `[[zone, entry, exit], …]`, when no path is given.
    pub zones: Option<Vec<(u8, f64, f64)>>,
}

fn parse_turn(field: &str, s: &str) -> Result<Turn, JunctionFileError> {
    match s {
        "left" => Ok(Turn::Left),
        "straight" => Ok(Turn::Straight),
        "right" => Ok(Turn::Right),
        _ => Err(JunctionFileError::new(
            field,
            format!("`{s}`: a turn is `left`, `straight` or `right`"),
        )),
    }
}

fn movement(k: usize, m: &MovementSpec) -> Result<MapMovement, JunctionFileError> {
    let field = |f: &str| format!("movements[{k}].{f}");
    let path = match (&m.path, m.length_m, &m.zones) {
        (Some(points), None, None) => MapPath::Shape(
            Polyline::new(points).map_err(|e| JunctionFileError::new(field("path"), e))?,
        ),
        (None, Some(length_m), Some(zones)) => MapPath::Given {
            length_m,
            zones: zones.clone(),
        },
        _ => {
            return Err(JunctionFileError::new(
                format!("movements[{k}]"),
                "give either `path`, or `length_m` and `zones`",
            ))
        }
    };
    let turn = match (&m.turn, &path) {
        (Some(t), _) => parse_turn(&field("turn"), t)?,
        (None, MapPath::Shape(p)) => turn_of(p).ok_or_else(|| {
            JunctionFileError::new(
                field("path"),
                "a U-turn is not a movement (paper Sec. III-A)",
            )
        })?,
        (None, MapPath::Given { .. }) => {
            return Err(JunctionFileError::new(
                field("turn"),
                "needed without a path",
            ))
        }
    };
    Ok(MapMovement {
        from: LaneId(m.from),
        to: LaneId(m.to),
        turn,
        path,
    })
}

impl JunctionFile {
    /// Parses TOML text; a field that does not parse is named by its path.
    pub fn from_toml(text: &str) -> Result<JunctionFile, JunctionFileError> {
        let de = toml::Deserializer::new(text);
        serde_path_to_error::deserialize(de).map_err(|e| {
            let (field, msg) = toml_field(&e);
            JunctionFileError::new(field, msg)
        })
    }

    /// The validated junction.
    pub fn to_map(&self) -> Result<Map, JunctionFileError> {
        let lanes = self
            .lanes
            .iter()
            .map(|l| MapLane {
                id: LaneId(l.id),
                name: l.name.clone().unwrap_or_else(|| l.id.to_string()),
                arm: l.arm,
                incoming: l.direction == Direction::In,
                shape: None,
            })
            .collect();
        let movements = self
            .movements
            .iter()
            .enumerate()
            .map(|(k, m)| movement(k, m))
            .collect::<Result<Vec<_>, _>>()?;
        let mut options = ZoneOptions::default();
        if let Some(z) = self.zones {
            options.width_m = z.width_m.unwrap_or(options.width_m);
            options.margin_m = z.margin_m.unwrap_or(options.margin_m);
        }
        let positive = |v: f64| v.is_finite() && v >= 0.0;
        if !(positive(options.width_m) && positive(options.margin_m)) {
            return Err(JunctionFileError::new(
                "zones",
                "width and margin must be >= 0",
            ));
        }
        Map::new(&self.name, lanes, movements, &options, &[])
    }
}

/// Reads and validates a junction file's text.
pub fn parse(text: &str) -> Result<Map, JunctionFileError> {
    JunctionFile::from_toml(text)?.to_map()
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftic_core::junction::model::Relation;

    const T_JUNCTION: &str = include_str!("../../junctions/t.toml");

    #[test]
    fn a_t_junction_from_a_file() {
        let map = parse(T_JUNCTION).unwrap();
        let j = &map.junction;
        assert_eq!(
            (j.incoming().len(), j.outgoing().len(), j.movements().len()),
            (3, 3, 6)
        );
        assert_eq!(j.zone_count(), 9); // docs/JUNCTIONS.md's test set
        let turns: Vec<Turn> = map.movements.iter().map(|m| m.turn).collect();
        use Turn::*;
        assert_eq!(turns, [Right, Left, Straight, Left, Straight, Right]);
        let id = |i| j.movement_id(i).unwrap();
        let rel = |a, b| j.relation(id(a), id(b));
        assert_eq!(rel(0, 1), Relation::SameIncoming);
        assert_eq!(rel(0, 4), Relation::Merging);
        assert_eq!(rel(1, 4), Relation::Crossing);
        assert_eq!(rel(1, 2), Relation::Merging);
        assert_eq!(rel(0, 2), Relation::None);
        assert_eq!(rel(5, 2), Relation::None);
    }

    #[test]
    fn each_bad_field_is_named() {
        let cases = [
            (
                T_JUNCTION.replace("arm = 2, name", "arm = -2, name"),
                "lanes[2].arm",
            ),
            (T_JUNCTION.replace("name = \"T", "nam = \"T"), "nam"),
            (
                T_JUNCTION.replace("path = [[3.5, 1.75], [-3.5, 1.75]]", "path = [[3.5, 1.75]]"),
                "movements[2].path",
            ),
            (
                T_JUNCTION.replace("from = 2\nto = 13", "from = 12\nto = 13"),
                "movements[2]",
            ),
            (T_JUNCTION.replace("id = 12,", "id = 13,"), "lanes[5]"),
            (
                T_JUNCTION.replace("from = 1\nto = 12", "from = 1\nto = 12\nturn = \"up\""),
                "movements[0].turn",
            ),
            (
                T_JUNCTION.replace("from = 1\nto = 12", "from = 1\nto = 12\nlength_m = 3.0"),
                "movements[0]",
            ),
        ];
        for (text, field) in cases {
            let e = parse(&text).unwrap_err();
            assert_eq!(e.field, field, "{e}");
        }
    }
}
