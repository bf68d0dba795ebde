//! Eclipse SUMO as a peer: a junction (the paper's cross, built here with one lane in and one
//! out per arm, 200 m arms, 3.5 m lanes; or any junction of a SUMO network, [`site`]) under one
//! of SUMO's own junction controls, driven by a [`crate::scenario::demand::Demand`]'s route
//! file, headless, with its trip records read back; and ftic in SUMO ([`cosim`]). SUMO is a real
//! dependency: `bench/sumo/run.sh` and `bench/efficiency/run.sh` install it from the
//! distribution's packages; without it every function here fails with
//! [`SumoError::NotInstalled`], never silently.

pub mod cosim;
pub mod efficiency;
pub mod site;

use crate::error::XmlError;
use crate::scenario::demand::{ARM_M, STEP_S};
use std::path::{Path, PathBuf};
use std::process::Command;

/// One of SUMO's junction controls (netconvert's node `type`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum JunctionControl {
    /// An all-way stop: every car stops at the line, then first come first served.
    AllwayStop,
    /// A traffic light with netconvert's default fixed-time programme.
    TrafficLight,
    /// Priority roads (netconvert picks the main road; the others yield).
    Priority,
}

impl JunctionControl {
    /// All three, in the order the tables show them.
    pub const ALL: [JunctionControl; 3] = [
        JunctionControl::AllwayStop,
        JunctionControl::TrafficLight,
        JunctionControl::Priority,
    ];

    /// netconvert's node type.
    pub fn node_type(self) -> &'static str {
        match self {
            JunctionControl::AllwayStop => "allway_stop",
            JunctionControl::TrafficLight => "traffic_light",
            JunctionControl::Priority => "priority",
        }
    }
}

pub use crate::error::SumoError;

/// One vehicle's trip record (SUMO's `tripinfo`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SumoTrip {
    /// The trip's id (`v{id}` in SUMO).
    pub id: u32,
    /// Time it was due, seconds (`depart − departDelay`).
    pub due_s: f64,
    /// Time it reached the end of its route, seconds.
    pub arrival_s: f64,
    /// Length of the route it drove, metres (from its insertion point).
    pub route_length_m: f64,
}

/// What one SUMO run gave.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SumoRun {
    /// Every vehicle that reached the end of its route.
    pub trips: Vec<SumoTrip>,
    /// Collisions SUMO detected (on lanes and inside the junction).
    pub collisions: u32,
    /// Vehicles SUMO teleported (0: teleporting is switched off).
    pub teleports: u32,
}

/// The SUMO programs on this machine's `PATH`.
#[derive(Clone, Debug)]
pub struct Sumo {
    /// `sumo --version`'s first line.
    pub version: String,
}

/// Runs `tool` (found on the `PATH`) with `cmd`'s arguments; a missing program is
/// [`SumoError::NotInstalled`], a failing one [`SumoError::Failed`] with its last stderr lines.
fn run_tool(tool: &'static str, args: impl FnOnce(&mut Command)) -> Result<String, SumoError> {
    let mut cmd = Command::new(tool);
    args(&mut cmd);
    let out = cmd.output().map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => SumoError::NotInstalled { tool },
        _ => SumoError::Failed {
            tool,
            message: e.to_string(),
        },
    })?;
    if !out.status.success() {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = stderr.lines().rev().take(5).collect();
        return Err(SumoError::Failed {
            tool,
            message: format!("{}: {}", out.status, tail.join(" | ")),
        });
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

fn read(path: &Path) -> Result<String, SumoError> {
    std::fs::read_to_string(path).map_err(|e| SumoError::Output {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

fn write(path: &Path, text: &str) -> Result<(), SumoError> {
    std::fs::write(path, text).map_err(|e| SumoError::Output {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

impl Sumo {
    /// Finds `sumo` and `netconvert` on the `PATH`.
    pub fn find() -> Result<Sumo, SumoError> {
        run_tool("netconvert", |c| {
            c.arg("--version");
        })?;
        let v = run_tool("sumo", |c| {
            c.arg("--version");
        })?;
        let version = v.lines().next().unwrap_or("").trim().to_string();
        Ok(Sumo { version })
    }

    /// Builds the intersection under `control` in `dir` and returns the network file. Arm `k`
    /// lies as in ftic (arm 1 south, counter-clockwise); no U-turns; turning speed is not limited
    /// by curvature (`--junctions.limit-turn-speed -1`), because ftic's cars do not slow down to
    /// turn either: both simulators then have the same free flow.
    pub fn network(&self, dir: &Path, control: JunctionControl) -> Result<PathBuf, SumoError> {
        let name = control.node_type();
        let nodes = dir.join(format!("{name}.nod.xml"));
        let edges = dir.join("arms.edg.xml");
        let net = dir.join(format!("{name}.net.xml"));
        let a = ARM_M;
        let mut n = format!("<nodes>\n  <node id=\"C\" x=\"0\" y=\"0\" type=\"{name}\"/>\n");
        let mut e = String::from("<edges>\n");
        for (k, (x, y)) in [(0.0, -a), (a, 0.0), (0.0, a), (-a, 0.0)]
            .iter()
            .enumerate()
        {
            let k = k + 1;
            n.push_str(&format!(
                "  <node id=\"N{k}\" x=\"{x}\" y=\"{y}\" type=\"priority\"/>\n"
            ));
            e.push_str(&format!(
                "  <edge id=\"in{k}\" from=\"N{k}\" to=\"C\" numLanes=\"1\" speed=\"13.89\"/>\n  <edge id=\"out{k}\" from=\"C\" to=\"N{k}\" numLanes=\"1\" speed=\"13.89\"/>\n"
            ));
        }
        n.push_str("</nodes>\n");
        e.push_str("</edges>\n");
        write(&nodes, &n)?;
        write(&edges, &e)?;
        run_tool("netconvert", |c| {
            c.arg("--node-files")
                .arg(&nodes)
                .arg("--edge-files")
                .arg(&edges)
                .args([
                    "--no-turnarounds",
                    "true",
                    "--junctions.limit-turn-speed",
                    "-1",
                    "--default.lanewidth",
                    "3.5",
                    "--no-warnings",
                    "true",
                    "-o",
                ])
                .arg(&net);
        })?;
        Ok(net)
    }

    /// Network `net` with junction `node` under `control`, written to `dir`: netconvert loads
    /// it with a node file that sets the junction's type (its geometry, lanes and connections
    /// stay), with turning speeds not limited by curvature as in [`Sumo::network`].
    pub fn with_control(
        &self,
        net: &Path,
        node: &str,
        control: JunctionControl,
        dir: &Path,
    ) -> Result<PathBuf, SumoError> {
        let name = control.node_type();
        let patch = dir.join(format!("{name}.nod.xml"));
        let out = dir.join(format!("{name}.net.xml"));
        let node = node.replace('&', "&amp;").replace('"', "&quot;");
        write(
            &patch,
            &format!("<nodes>\n  <node id=\"{node}\" type=\"{name}\"/>\n</nodes>\n"),
        )?;
        run_tool("netconvert", |c| {
            c.arg("--sumo-net-file")
                .arg(net)
                .arg("--node-files")
                .arg(&patch)
                .args([
                    "--junctions.limit-turn-speed",
                    "-1",
                    "--no-warnings",
                    "true",
                    "-o",
                ])
                .arg(&out);
        })?;
        Ok(out)
    }

    /// Runs the route file `routes` (`duration_s` of demand) on `net` in `dir` (headless,
    /// 100 ms steps, no teleporting, junction collisions checked) and reads the trip records and
    /// the safety statistics back.
    pub fn run(
        &self,
        net: &Path,
        routes: &str,
        duration_s: f64,
        dir: &Path,
    ) -> Result<SumoRun, SumoError> {
        let tripinfo = dir.join("tripinfo.xml");
        let stats = dir.join("stats.xml");
        let text = routes;
        let routes = dir.join("demand.rou.xml");
        write(&routes, text)?;
        let end = duration_s + 3600.0;
        run_tool("sumo", |c| {
            c.arg("-n")
                .arg(net)
                .arg("-r")
                .arg(&routes)
                .arg("--tripinfo-output")
                .arg(&tripinfo)
                .arg("--statistic-output")
                .arg(&stats)
                .args(["--step-length", &STEP_S.to_string()])
                .args(["--end", &end.to_string()])
                .args([
                    "--time-to-teleport",
                    "-1",
                    "--collision.check-junctions",
                    "true",
                    "--collision.action",
                    "warn",
                    "--no-step-log",
                    "true",
                    "--no-warnings",
                    "true",
                    "--seed",
                    "1",
                ]);
        })?;
        read_outputs(&tripinfo, &stats)
    }
}

/// Reads a run's trip records and safety statistics back.
pub fn read_outputs(tripinfo: &Path, stats: &Path) -> Result<SumoRun, SumoError> {
    let trips = parse_tripinfo(&read(tripinfo)?).map_err(|source| SumoError::Xml {
        path: tripinfo.to_path_buf(),
        source,
    })?;
    let (collisions, teleports) = read_statistics(stats)?;
    Ok(SumoRun {
        trips,
        collisions,
        teleports,
    })
}

/// Reads the collisions and teleports of a statistics file.
pub fn read_statistics(stats: &Path) -> Result<(u32, u32), SumoError> {
    parse_statistics(&read(stats)?).map_err(|source| SumoError::Xml {
        path: stats.to_path_buf(),
        source,
    })
}

fn attr<T: std::str::FromStr>(n: &roxmltree::Node<'_, '_>, name: &str) -> Result<T, XmlError> {
    let v = n
        .attribute(name)
        .ok_or_else(|| XmlError::MissingAttribute {
            element: n.tag_name().name().to_string(),
            attribute: name.to_string(),
        })?;
    v.parse().map_err(|_| XmlError::BadAttribute {
        attribute: name.to_string(),
        value: v.to_string(),
    })
}

/// Reads SUMO's `tripinfo` output.
pub fn parse_tripinfo(xml: &str) -> Result<Vec<SumoTrip>, XmlError> {
    let doc = roxmltree::Document::parse(xml).map_err(XmlError::Syntax)?;
    doc.descendants()
        .filter(|n| n.has_tag_name("tripinfo"))
        .map(|n| {
            let id: String = attr(&n, "id")?;
            let id = id
                .strip_prefix('v')
                .and_then(|s| s.parse().ok())
                .ok_or(XmlError::BadVehicleId(id))?;
            let depart: f64 = attr(&n, "depart")?;
            let delay: f64 = attr(&n, "departDelay")?;
            Ok(SumoTrip {
                id,
                due_s: depart - delay,
                arrival_s: attr(&n, "arrival")?,
                route_length_m: attr(&n, "routeLength")?,
            })
        })
        .collect()
}

/// Reads the collisions and teleports of SUMO's `statistic-output`.
pub fn parse_statistics(xml: &str) -> Result<(u32, u32), XmlError> {
    let doc = roxmltree::Document::parse(xml).map_err(XmlError::Syntax)?;
    let find = |tag: &str| {
        doc.descendants()
            .find(|n| n.has_tag_name(tag))
            .ok_or_else(|| XmlError::MissingElement(tag.to_string()))
    };
    Ok((
        attr(&find("safety")?, "collisions")?,
        attr(&find("teleports")?, "total")?,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tripinfo_and_statistics_parse() {
        let xml = r#"<tripinfos><tripinfo id="v7" depart="12.30" departDelay="2.30" arrival="50.00" routeLength="395.40" timeLoss="4.99"/></tripinfos>"#;
        let t = parse_tripinfo(xml).unwrap();
        assert_eq!(t.len(), 1);
        assert_eq!(t[0].id, 7);
        assert!((t[0].due_s - 10.0).abs() < 1e-9);
        assert!((t[0].route_length_m - 395.4).abs() < 1e-9);
        assert!(parse_tripinfo(r#"<tripinfos><tripinfo id="x" depart="1"/></tripinfos>"#).is_err());
        let stats = r#"<statistics><teleports total="3" jam="3"/><safety collisions="2" emergencyStops="0"/></statistics>"#;
        assert_eq!(parse_statistics(stats).unwrap(), (2, 3));
        assert!(parse_statistics("<statistics/>").is_err());
    }
}
