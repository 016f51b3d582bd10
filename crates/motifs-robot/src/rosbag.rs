//! A robot run as a ROS 2 recording: `robot.mcap` (MCAP, ROS 2 message schemas in `ros2msg`,
//! messages in CDR) and the rosbag2 `metadata.yaml` that `ros2 bag play` reads beside it.
//!
//! Topics, per robot (`/teacher`, `/learner`):
//!
//! | topic | type | rate |
//! |---|---|---|
//! | `…/cmd_vel` | `geometry_msgs/msg/Twist` | control rate: `linear.x` m/s, `angular.z` rad/s, counter-clockwise positive (REP 103) |
//! | `…/pose` | `geometry_msgs/msg/PoseStamped` | control rate: the true pose, frame `arena` |
//! | `…/camera` | `geometry_msgs/msg/PointStamped` | camera rate: the camera's noisy view, frame `arena` |
//! | `…/motif` | `std_msgs/msg/UInt8` | control rate: the running motif, 1-based |
//!
//! and `/distance` (`std_msgs/msg/Float64`, camera rate): D(t) between the two camera views.
//! Times start at 0 s (the run's clock), in nanoseconds. Feature `rosbag` (on by default: the
//! `mcap` crate); without it a run writes no bag.

use crate::robot::PathSample;
use std::collections::BTreeMap;
use std::io::Cursor;

/// The Twist a motif command is published as ([`crate::twist`]).
pub use crate::pioneer::twist;

/// CDR (little endian, plain) serialisation, aligned from the start of the payload.
#[derive(Debug, Default)]
struct Cdr {
    bytes: Vec<u8>,
}

impl Cdr {
    fn new() -> Self {
        // Encapsulation header: CDR_LE, no options.
        Self {
            bytes: vec![0x00, 0x01, 0x00, 0x00],
        }
    }

    fn align(&mut self, n: usize) {
        while !(self.bytes.len() - 4).is_multiple_of(n) {
            self.bytes.push(0);
        }
    }

    fn f64(&mut self, v: f64) -> &mut Self {
        self.align(8);
        self.bytes.extend_from_slice(&v.to_le_bytes());
        self
    }

    fn i32(&mut self, v: i32) -> &mut Self {
        self.align(4);
        self.bytes.extend_from_slice(&v.to_le_bytes());
        self
    }

    fn u32(&mut self, v: u32) -> &mut Self {
        self.align(4);
        self.bytes.extend_from_slice(&v.to_le_bytes());
        self
    }

    fn string(&mut self, s: &str) -> &mut Self {
        self.u32(s.len() as u32 + 1);
        self.bytes.extend_from_slice(s.as_bytes());
        self.bytes.push(0);
        self
    }

    /// `std_msgs/Header` at `t` seconds.
    fn header(&mut self, t: f64, frame: &str) -> &mut Self {
        let ns = nanos(t);
        self.i32((ns / 1_000_000_000) as i32)
            .u32((ns % 1_000_000_000) as u32)
            .string(frame)
    }
}

fn nanos(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

const SEPARATOR: &str =
    "================================================================================\n";

fn schema(main: &str, deps: &[(&str, &str)]) -> String {
    let mut s = main.to_string();
    for (name, text) in deps {
        s.push_str(SEPARATOR);
        s.push_str(&format!("MSG: {name}\n{text}"));
    }
    s
}

const VECTOR3: &str = "float64 x\nfloat64 y\nfloat64 z\n";
const HEADER: &str = "builtin_interfaces/Time stamp\nstring frame_id\n";
const TIME: &str = "int32 sec\nuint32 nanosec\n";
const POINT: &str = "float64 x\nfloat64 y\nfloat64 z\n";
const QUATERNION: &str = "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n";

/// The message types written, with their `ros2msg` schema text.
fn schemas() -> Vec<(&'static str, String)> {
    vec![
        (
            "geometry_msgs/msg/Twist",
            schema(
                "Vector3 linear\nVector3 angular\n",
                &[("geometry_msgs/Vector3", VECTOR3)],
            ),
        ),
        (
            "geometry_msgs/msg/PoseStamped",
            schema(
                "std_msgs/Header header\nPose pose\n",
                &[
                    ("std_msgs/Header", HEADER),
                    ("builtin_interfaces/Time", TIME),
                    (
                        "geometry_msgs/Pose",
                        "Point position\nQuaternion orientation\n",
                    ),
                    ("geometry_msgs/Point", POINT),
                    ("geometry_msgs/Quaternion", QUATERNION),
                ],
            ),
        ),
        (
            "geometry_msgs/msg/PointStamped",
            schema(
                "std_msgs/Header header\nPoint point\n",
                &[
                    ("std_msgs/Header", HEADER),
                    ("builtin_interfaces/Time", TIME),
                    ("geometry_msgs/Point", POINT),
                ],
            ),
        ),
        ("std_msgs/msg/UInt8", "uint8 data\n".to_string()),
        ("std_msgs/msg/Float64", "float64 data\n".to_string()),
    ]
}

/// One robot's recorded run: its path at the control rate and the camera's view of it.
#[derive(Debug, Clone, Copy)]
pub struct RobotTrack<'a> {
    /// `teacher` or `learner`: the topics' namespace.
    pub name: &'a str,
    /// The path, with the command run from each sample on.
    pub path: &'a [PathSample],
    /// The camera's view: (x, y) every `camera_dt` s from t = 0.
    pub camera: &'a [(f64, f64)],
    /// The camera's period, s.
    pub camera_dt: f64,
}

/// A message before it is written: its topic index, time (ns) and CDR bytes.
type Pending = (usize, u64, Vec<u8>);

/// The bytes of `robot.mcap` and `metadata.yaml` for `tracks` and D(t) (`(t, D)` pairs).
///
/// # Errors
/// Only an internal MCAP writer failure (the message is the writer's).
pub fn recording(
    tracks: &[RobotTrack<'_>],
    distance: &[(f64, f64)],
) -> Result<(Vec<u8>, String), String> {
    let types = schemas();
    let type_of = |name: &str| types.iter().position(|t| t.0 == name).unwrap_or(0);
    let mut topics: Vec<(String, usize)> = Vec::new();
    let mut pending: Vec<Pending> = Vec::new();
    for track in tracks {
        let base = topics.len();
        for (suffix, ty) in [
            ("cmd_vel", "geometry_msgs/msg/Twist"),
            ("pose", "geometry_msgs/msg/PoseStamped"),
            ("camera", "geometry_msgs/msg/PointStamped"),
            ("motif", "std_msgs/msg/UInt8"),
        ] {
            topics.push((format!("/{}/{suffix}", track.name), type_of(ty)));
        }
        for s in track.path {
            let ns = nanos(s.t);
            let (v, w) = twist(&s.command);
            let mut m = Cdr::new();
            m.f64(v).f64(0.0).f64(0.0).f64(0.0).f64(0.0).f64(w);
            pending.push((base, ns, m.bytes));
            let half = 0.5 * s.pose.heading.value();
            let mut m = Cdr::new();
            m.header(s.t, "arena")
                .f64(s.pose.x.value())
                .f64(s.pose.y.value())
                .f64(0.0)
                .f64(0.0)
                .f64(0.0)
                .f64(half.sin())
                .f64(half.cos());
            pending.push((base + 1, ns, m.bytes));
            let mut m = Cdr::new();
            m.bytes.push((s.motif + 1).min(255) as u8);
            pending.push((base + 3, ns, m.bytes));
        }
        for (k, &(x, y)) in track.camera.iter().enumerate() {
            let t = k as f64 * track.camera_dt;
            let mut m = Cdr::new();
            m.header(t, "arena").f64(x).f64(y).f64(0.0);
            pending.push((base + 2, nanos(t), m.bytes));
        }
    }
    if !distance.is_empty() {
        topics.push(("/distance".into(), type_of("std_msgs/msg/Float64")));
        let id = topics.len() - 1;
        for &(t, d) in distance {
            let mut m = Cdr::new();
            m.f64(d);
            pending.push((id, nanos(t), m.bytes));
        }
    }
    // In time order, topics in a fixed order at equal times: byte-identical reruns.
    pending.sort_by_key(|p| (p.1, p.0));
    let mcap = write_mcap(&types, &topics, &pending).map_err(|e| e.to_string())?;
    let yaml = metadata_yaml(&types, &topics, &pending);
    Ok((mcap, yaml))
}

fn write_mcap(
    types: &[(&'static str, String)],
    topics: &[(String, usize)],
    pending: &[Pending],
) -> mcap::McapResult<Vec<u8>> {
    let options = mcap::WriteOptions::new()
        .compression(None)
        .profile("ros2")
        .library("mimic");
    let mut w = options.create(Cursor::new(Vec::new()))?;
    let schema_ids = types
        .iter()
        .map(|(name, text)| w.add_schema(name, "ros2msg", text.as_bytes()))
        .collect::<mcap::McapResult<Vec<u16>>>()?;
    let channels = topics
        .iter()
        .map(|(topic, ty)| w.add_channel(schema_ids[*ty], topic, "cdr", &BTreeMap::new()))
        .collect::<mcap::McapResult<Vec<u16>>>()?;
    let mut sequence = vec![0u32; topics.len()];
    for (topic, ns, data) in pending {
        sequence[*topic] += 1;
        w.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id: channels[*topic],
                sequence: sequence[*topic],
                log_time: *ns,
                publish_time: *ns,
            },
            data,
        )?;
    }
    w.finish()?;
    Ok(w.into_inner().into_inner())
}

/// The rosbag2 `metadata.yaml` of a one-file MCAP bag.
fn metadata_yaml(
    types: &[(&'static str, String)],
    topics: &[(String, usize)],
    pending: &[Pending],
) -> String {
    let end = pending.iter().map(|p| p.1).max().unwrap_or(0);
    let mut counts = vec![0usize; topics.len()];
    for p in pending {
        counts[p.0] += 1;
    }
    let mut y =
        String::from("rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n");
    y.push_str(&format!(
        "  duration:\n    nanoseconds: {end}\n  starting_time:\n    nanoseconds_since_epoch: 0\n  message_count: {}\n  topics_with_message_count:\n",
        pending.len()
    ));
    for ((topic, ty), count) in topics.iter().zip(&counts) {
        y.push_str(&format!(
            "    - topic_metadata:\n        name: {topic}\n        type: {}\n        serialization_format: cdr\n        offered_qos_profiles: \"\"\n      message_count: {count}\n",
            types[*ty].0
        ));
    }
    y.push_str(&format!(
        "  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths:\n    - robot.mcap\n  files:\n    - path: robot.mcap\n      starting_time:\n        nanoseconds_since_epoch: 0\n      duration:\n        nanoseconds: {end}\n      message_count: {}\n",
        pending.len()
    ));
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cdr_aligns_from_the_payload_start() {
        let mut m = Cdr::new();
        m.header(1.5, "arena").f64(2.0);
        // sec, nanosec, string length 6, "arena\0", pad to 24, then the float64.
        assert_eq!(&m.bytes[4..8], &1i32.to_le_bytes());
        assert_eq!(&m.bytes[8..12], &500_000_000u32.to_le_bytes());
        assert_eq!(&m.bytes[12..16], &6u32.to_le_bytes());
        assert_eq!(&m.bytes[16..22], b"arena\0");
        assert_eq!(m.bytes.len(), 4 + 24 + 8);
        assert_eq!(&m.bytes[28..36], &2.0f64.to_le_bytes());
    }
}

#[cfg(test)]
mod twist_tests {
    use super::twist;
    use crate::{MotifKind, Platform, WheelCommand};

    /// REP 103: x forward, z up, so a left (counter-clockwise) turn is a positive angular.z.
    #[test]
    fn every_motif_kind_maps_to_linear_x_and_angular_z() {
        let p = Platform::default();
        let cmd = |k, v, r| WheelCommand::new(k, v, r, &p).unwrap();
        let cases = [
            (cmd(MotifKind::Straight, 0.1, None), (0.1, 0.0)),
            (cmd(MotifKind::Straight, -0.2, None), (-0.2, 0.0)),
            (cmd(MotifKind::Left, 0.1, Some(0.17)), (0.1, 0.1 / 0.17)),
            (cmd(MotifKind::Right, 0.1, Some(0.17)), (0.1, -0.1 / 0.17)),
            (cmd(MotifKind::Left, -0.1, Some(0.5)), (-0.1, -0.2)),
            (
                cmd(MotifKind::Spin, 90f64.to_radians(), None),
                (0.0, 90f64.to_radians()),
            ),
            (
                cmd(MotifKind::Spin, -45f64.to_radians(), None),
                (0.0, -45f64.to_radians()),
            ),
        ];
        for (c, (v, w)) in cases {
            let (tv, tw) = twist(&c);
            assert!(
                (tv - v).abs() < 1e-15 && (tw - w).abs() < 1e-12,
                "{c:?}: {tv}, {tw}"
            );
        }
    }
}
