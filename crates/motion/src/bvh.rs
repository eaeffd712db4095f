//! BVH (Biovision Hierarchy) motion clips: reader, writer, and the mapping
//! between a clip and a sequence of [`Model`] configurations.
//!
//! ## The format as read and written here
//! - `HIERARCHY`, then one `ROOT` whose body holds `OFFSET x y z`, an optional
//!   `CHANNELS n c₁ … cₙ` (any order of `Xposition Yposition Zposition
//!   Xrotation Yrotation Zrotation`, each at most once), nested `JOINT`s and at
//!   most one `End Site { OFFSET x y z }`. Names are single tokens.
//! - `MOTION`, `Frames: n`, `Frame Time: t` (s), then one line per frame with
//!   every joint's channel values, joints in file (depth-first) order.
//! - Lengths are in the file's unit (GaitNet's `walk.bvh`: cm), angles in degrees.
//! - A joint's **local rotation** is the product of its rotation channels in
//!   file order: channels `Zrotation Xrotation Yrotation` with values (a, b, c)
//!   give `R = Rz(a) Rx(b) Ry(c)`, and a child point `p` sits at
//!   `offset + R p` in the parent's frame. Position channels replace the
//!   matching components of the joint's offset (the root's channels are its
//!   absolute position).
//!
//! ## Mapping to a model
//! [`bvh_to_configurations`] drives each model body listed in a
//! [`BvhMapping`] by the local rotation of its BVH joint, as the original
//! GaitNet does with the `bvh` attributes of its skeleton file (offsets are
//! ignored, so the BVH rest pose must be the model's zero pose). With `P` the
//! rotation of the body's joint frame in its parent, the joint rotation is
//! `r = Pᵀ R` (for the world-aligned frames of GaitNet and the built-in
//! humanoid, `r = R`): ball joints store `r` as a quaternion, revolute joints
//! the component of `r`'s rotation vector along their axis (in ±π), and the
//! free root takes `R` itself and the root position channels times
//! `length_scale`. Unmapped joints stay at zero. [`configurations_to_bvh`] is
//! the inverse: it writes one BVH joint per body, named after the body, whose
//! offsets and rotations reproduce the model's forward kinematics exactly.

use glam::{DMat3, DQuat, DVec3, EulerRot};
use skeleton::model::{JointKind, Model, quat_log};
use skeleton::spatial::Transform;
use std::path::Path;
use thiserror::Error;

/// Metres per centimetre: the `length_scale` of GaitNet's BVH files.
pub const CENTIMETRE: f64 = 0.01;

/// Errors of reading, writing or mapping BVH clips. Every variant names the file.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum BvhError {
    /// The file could not be read or written.
    #[error("{file}: {message}")]
    Io {
        /// File name.
        file: String,
        /// What went wrong.
        message: String,
    },
    /// The text is malformed at a line.
    #[error("{file}:{line}: {message}")]
    Parse {
        /// File name.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong, with the offending token.
        message: String,
    },
    /// A clip, mapping or configuration is inconsistent (names the joint, body or frame).
    #[error("{file}: {message}")]
    Invalid {
        /// File (or model source) concerned.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// One channel of a BVH joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    /// Translation along x, file length unit.
    Xposition,
    /// Translation along y.
    Yposition,
    /// Translation along z.
    Zposition,
    /// Rotation about x, degrees.
    Xrotation,
    /// Rotation about y.
    Yrotation,
    /// Rotation about z.
    Zrotation,
}

impl Channel {
    const ALL: [Channel; 6] = [
        Channel::Xposition,
        Channel::Yposition,
        Channel::Zposition,
        Channel::Xrotation,
        Channel::Yrotation,
        Channel::Zrotation,
    ];

    /// The channel's name in BVH files, e.g. `Zrotation`.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Xposition => "Xposition",
            Channel::Yposition => "Yposition",
            Channel::Zposition => "Zposition",
            Channel::Xrotation => "Xrotation",
            Channel::Yrotation => "Yrotation",
            Channel::Zrotation => "Zrotation",
        }
    }

    /// The unit axis the channel moves along or about.
    pub fn axis(self) -> DVec3 {
        match self {
            Channel::Xposition | Channel::Xrotation => DVec3::X,
            Channel::Yposition | Channel::Yrotation => DVec3::Y,
            Channel::Zposition | Channel::Zrotation => DVec3::Z,
        }
    }

    /// True for the rotation channels.
    pub fn is_rotation(self) -> bool {
        matches!(
            self,
            Channel::Xrotation | Channel::Yrotation | Channel::Zrotation
        )
    }

    fn from_name(s: &str) -> Option<Channel> {
        Channel::ALL.into_iter().find(|c| c.name() == s)
    }
}

/// One joint of a BVH hierarchy.
#[derive(Clone, Debug, PartialEq)]
pub struct BvhJoint {
    /// Unique name (a single token).
    pub name: String,
    /// Index of the parent joint (`None` for the root); parents precede children.
    pub parent: Option<usize>,
    /// Position of the joint in its parent's frame at rest, file length unit.
    pub offset: DVec3,
    /// The joint's channels, in the order its values appear in a frame row.
    pub channels: Vec<Channel>,
    /// Offset of the joint's `End Site`, if it has one, file length unit.
    pub end_site: Option<DVec3>,
}

/// A BVH clip: hierarchy, frame time and channel values (file units, degrees).
///
/// Invariants (checked by [`Bvh::new`] and [`Bvh::parse`]): joint 0 is the
/// only root, joints are in depth-first order, names are unique single
/// tokens, no joint repeats a channel, every row holds
/// [`Bvh::channel_count`] finite values, and the frame time is positive.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    joints: Vec<BvhJoint>,
    first_channel: Vec<usize>,
    frame_time: f64,
    frames: Vec<Vec<f64>>,
    source: String,
}

impl Bvh {
    /// Builds a clip from its parts; `source` names it in messages.
    pub fn new(
        joints: Vec<BvhJoint>,
        frame_time: f64,
        frames: Vec<Vec<f64>>,
        source: &str,
    ) -> Result<Bvh, BvhError> {
        let invalid = |message: String| BvhError::Invalid {
            file: source.to_string(),
            message,
        };
        if joints.is_empty() {
            return Err(invalid("the hierarchy has no joints".into()));
        }
        // Depth-first order: each joint's parent is the previous joint or one of its ancestors.
        for (i, j) in joints.iter().enumerate() {
            if j.name.is_empty() || j.name.chars().any(char::is_whitespace) {
                return Err(invalid(format!(
                    "joint #{i}: name '{}' must be one non-empty token",
                    j.name
                )));
            }
            if joints[..i].iter().any(|o| o.name == j.name) {
                return Err(invalid(format!("joint '{}': duplicate name", j.name)));
            }
            match (i, j.parent) {
                (0, None) => {}
                (0, Some(_)) => {
                    return Err(invalid(format!(
                        "joint '{}': the first joint must be the root",
                        j.name
                    )));
                }
                (_, None) => {
                    return Err(invalid(format!(
                        "joint '{}': only the first joint may be a root",
                        j.name
                    )));
                }
                (_, Some(p)) => {
                    let mut chain = Some(i - 1);
                    while let Some(c) = chain.filter(|&c| c != p) {
                        chain = joints[c].parent;
                    }
                    if chain != Some(p) {
                        return Err(invalid(format!(
                            "joint '{}': parent #{p} breaks the depth-first joint order",
                            j.name
                        )));
                    }
                }
            }
            if let Some(c) = j
                .channels
                .iter()
                .enumerate()
                .find_map(|(k, c)| j.channels[..k].contains(c).then_some(c))
            {
                return Err(invalid(format!(
                    "joint '{}': channel {} repeated",
                    j.name,
                    c.name()
                )));
            }
            let finite = j.offset.is_finite() && j.end_site.is_none_or(|e| e.is_finite());
            if !finite {
                return Err(invalid(format!("joint '{}': non-finite offset", j.name)));
            }
        }
        if !(frame_time.is_finite() && frame_time > 0.0) {
            return Err(invalid(format!(
                "frame time must be positive, got {frame_time}"
            )));
        }
        let first_channel = channel_starts(&joints);
        let n = first_channel[joints.len()];
        for (f, row) in frames.iter().enumerate() {
            if row.len() != n {
                return Err(invalid(format!(
                    "frame {f} has {} values, the hierarchy has {n} channels",
                    row.len()
                )));
            }
            if let Some(k) = row.iter().position(|v| !v.is_finite()) {
                return Err(invalid(format!(
                    "frame {f}: value #{} is {}",
                    k + 1,
                    row[k]
                )));
            }
        }
        Ok(Bvh {
            joints,
            first_channel,
            frame_time,
            frames,
            source: source.to_string(),
        })
    }

    /// Reads a BVH file.
    pub fn load(path: &Path) -> Result<Bvh, BvhError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| BvhError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        Bvh::parse(&text, &file)
    }

    /// Parses BVH text; `source` names the file in error messages.
    pub fn parse(text: &str, source: &str) -> Result<Bvh, BvhError> {
        Parser::new(text, source).parse()
    }

    /// The BVH text of the clip, numbers with at most `decimals` decimals
    /// (trailing zeros dropped) and the frame time in full precision.
    pub fn to_text(&self, decimals: usize) -> String {
        let num = |x: f64| format_number(x, decimals);
        let vec3 = |v: DVec3| format!("{} {} {}", num(v.x), num(v.y), num(v.z));
        let mut out = String::from("HIERARCHY\n");
        // Walk the depth-first order, closing the braces of finished subtrees.
        let mut open: Vec<usize> = Vec::new();
        let close = |out: &mut String, open: &mut Vec<usize>, until: Option<usize>| {
            while let Some(j) = open.last().copied().filter(|&j| Some(j) != until) {
                open.pop();
                let pad = "\t".repeat(open.len());
                if let Some(e) = self.joints[j].end_site {
                    out.push_str(&format!(
                        "{pad}\tEnd Site\n{pad}\t{{\n{pad}\t\tOFFSET {}\n{pad}\t}}\n",
                        vec3(e)
                    ));
                }
                out.push_str(&format!("{pad}}}\n"));
            }
        };
        for (i, j) in self.joints.iter().enumerate() {
            close(&mut out, &mut open, j.parent);
            let pad = "\t".repeat(open.len());
            let kind = if j.parent.is_none() { "ROOT" } else { "JOINT" };
            out.push_str(&format!(
                "{pad}{kind} {}\n{pad}{{\n{pad}\tOFFSET {}\n",
                j.name,
                vec3(j.offset)
            ));
            let names: Vec<&str> = j.channels.iter().map(|c| c.name()).collect();
            out.push_str(&format!(
                "{pad}\tCHANNELS {}{}{}\n",
                names.len(),
                if names.is_empty() { "" } else { " " },
                names.join(" ")
            ));
            open.push(i);
        }
        close(&mut out, &mut open, None);
        out.push_str(&format!(
            "MOTION\nFrames: {}\nFrame Time: {}\n",
            self.frames.len(),
            self.frame_time
        ));
        for row in &self.frames {
            let cells: Vec<String> = row.iter().map(|&v| num(v)).collect();
            out.push_str(&cells.join(" "));
            out.push('\n');
        }
        out
    }

    /// Writes [`Bvh::to_text`] to `path`.
    pub fn save(&self, path: &Path, decimals: usize) -> Result<(), BvhError> {
        std::fs::write(path, self.to_text(decimals)).map_err(|e| BvhError::Io {
            file: path.display().to_string(),
            message: e.to_string(),
        })
    }

    /// The joints in depth-first file order.
    pub fn joints(&self) -> &[BvhJoint] {
        &self.joints
    }

    /// The channel values of every frame (file length unit, degrees).
    pub fn frames(&self) -> &[Vec<f64>] {
        &self.frames
    }

    /// Time between frames, s.
    pub fn frame_time(&self) -> f64 {
        self.frame_time
    }

    /// Where the clip came from (file name), for messages.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Index of the joint named `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Number of values per frame.
    pub fn channel_count(&self) -> usize {
        self.first_channel[self.joints.len()]
    }

    /// Joint `joint`'s channel values in frame `frame`, in its channel order.
    pub fn joint_values(&self, joint: usize, frame: usize) -> &[f64] {
        &self.frames[frame][self.first_channel[joint]..self.first_channel[joint + 1]]
    }

    /// Local rotation of `joint` in `frame`: the product of its rotation channels in file order.
    pub fn local_rotation(&self, joint: usize, frame: usize) -> DQuat {
        let values = self.joint_values(joint, frame);
        self.joints[joint]
            .channels
            .iter()
            .zip(values)
            .filter(|(c, _)| c.is_rotation())
            .fold(DQuat::IDENTITY, |r, (c, v)| {
                r * DQuat::from_axis_angle(c.axis(), v.to_radians())
            })
    }

    /// Local translation of `joint` in `frame` (file unit): its offset with
    /// the components that have position channels replaced by their values.
    pub fn local_translation(&self, joint: usize, frame: usize) -> DVec3 {
        let mut p = self.joints[joint].offset;
        for (c, &v) in self.joints[joint]
            .channels
            .iter()
            .zip(self.joint_values(joint, frame))
        {
            match c {
                Channel::Xposition => p.x = v,
                Channel::Yposition => p.y = v,
                Channel::Zposition => p.z = v,
                _ => {}
            }
        }
        p
    }

    /// World pose of every joint frame in `frame`, positions in metres
    /// (file unit times `length_scale`).
    pub fn world_transforms(&self, frame: usize, length_scale: f64) -> Vec<Transform> {
        let mut out: Vec<Transform> = Vec::with_capacity(self.joints.len());
        for (i, j) in self.joints.iter().enumerate() {
            let local = Transform::new(
                DMat3::from_quat(self.local_rotation(i, frame)),
                self.local_translation(i, frame) * length_scale,
            );
            let world = match j.parent {
                Some(p) => out[p].compose(&local),
                None => local,
            };
            out.push(world);
        }
        out
    }
}

fn channel_starts(joints: &[BvhJoint]) -> Vec<usize> {
    let mut starts = Vec::with_capacity(joints.len() + 1);
    let mut n = 0;
    for j in joints {
        starts.push(n);
        n += j.channels.len();
    }
    starts.push(n);
    starts
}

/// `x` with at most `decimals` decimals, trailing zeros and a negative zero dropped.
fn format_number(x: f64, decimals: usize) -> String {
    let mut s = format!("{x:.decimals$}");
    if s.contains('.') {
        let trimmed = s.trim_end_matches('0').trim_end_matches('.').len();
        s.truncate(trimmed);
    }
    if s == "-0" { "0".to_string() } else { s }
}

/// A whitespace token and its 1-based line.
struct Token<'a> {
    line: usize,
    text: &'a str,
}

/// Token-stream parser of BVH text.
struct Parser<'a> {
    tokens: Vec<Token<'a>>,
    pos: usize,
    source: &'a str,
    last_line: usize,
}

impl<'a> Parser<'a> {
    fn new(text: &'a str, source: &'a str) -> Self {
        let tokens: Vec<Token> = text
            .lines()
            .enumerate()
            .flat_map(|(i, l)| {
                l.split_whitespace().map(move |t| Token {
                    line: i + 1,
                    text: t,
                })
            })
            .collect();
        let last_line = text.lines().count().max(1);
        Parser {
            tokens,
            pos: 0,
            source,
            last_line,
        }
    }

    fn error(&self, line: usize, message: String) -> BvhError {
        BvhError::Parse {
            file: self.source.to_string(),
            line,
            message,
        }
    }

    /// The next token's line and text.
    fn next(&mut self, expected: &str) -> Result<(usize, &'a str), BvhError> {
        match self.tokens.get(self.pos) {
            Some(t) => {
                self.pos += 1;
                Ok((t.line, t.text))
            }
            None => Err(self.error(
                self.last_line,
                format!("unexpected end of file, expected {expected}"),
            )),
        }
    }

    fn expect(&mut self, word: &str) -> Result<usize, BvhError> {
        let (line, text) = self.next(&format!("'{word}'"))?;
        if text == word {
            Ok(line)
        } else {
            Err(self.error(line, format!("expected '{word}', found '{text}'")))
        }
    }

    fn number(&mut self, what: &str) -> Result<f64, BvhError> {
        let (line, text) = self.next(what)?;
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.error(line, format!("{what}: '{text}' is not a finite number"))),
        }
    }

    fn vec3(&mut self, what: &str) -> Result<DVec3, BvhError> {
        Ok(DVec3::new(
            self.number(&format!("{what} x"))?,
            self.number(&format!("{what} y"))?,
            self.number(&format!("{what} z"))?,
        ))
    }

    /// Reads a joint name and the opening brace, and appends the joint.
    fn open_joint(
        &mut self,
        joints: &mut Vec<BvhJoint>,
        parent: Option<usize>,
    ) -> Result<usize, BvhError> {
        let (line, name) = self.next("a joint name")?;
        let name = name.to_string();
        if joints.iter().any(|j| j.name == name) {
            return Err(self.error(line, format!("duplicate joint name '{name}'")));
        }
        self.expect("{")?;
        joints.push(BvhJoint {
            name,
            parent,
            offset: DVec3::ZERO,
            channels: Vec::new(),
            end_site: None,
        });
        Ok(line)
    }

    fn parse(mut self) -> Result<Bvh, BvhError> {
        self.expect("HIERARCHY")?;
        self.expect("ROOT")?;
        let mut joints = Vec::new();
        let root_line = self.open_joint(&mut joints, None)?;
        // Per open joint: its index, the line it starts on and whether its OFFSET was read.
        let mut stack: Vec<(usize, usize, bool)> = vec![(0, root_line, false)];
        while let Some(&(top, start, has_offset)) = stack.last() {
            let (line, word) = self.next(&format!(
                "the closing '}}' of joint '{}' (opened on line {start})",
                joints[top].name
            ))?;
            let name = joints[top].name.clone();
            match word {
                "OFFSET" => {
                    if has_offset {
                        return Err(self.error(line, format!("joint '{name}' has a second OFFSET")));
                    }
                    joints[top].offset = self.vec3("OFFSET")?;
                    if let Some(open) = stack.last_mut() {
                        open.2 = true;
                    }
                }
                "CHANNELS" => {
                    if !joints[top].channels.is_empty() {
                        return Err(
                            self.error(line, format!("joint '{name}' has a second CHANNELS line"))
                        );
                    }
                    let (nline, ntext) = self.next("the channel count")?;
                    let count = ntext
                        .parse::<usize>()
                        .ok()
                        .filter(|&c| c <= 6)
                        .ok_or_else(|| self.error(nline, format!("joint '{name}': channel count '{ntext}' is not an integer from 0 to 6")))?;
                    for _ in 0..count {
                        let (cline, ctext) = self.next("a channel name")?;
                        let ch = Channel::from_name(ctext)
                            .ok_or_else(|| self.error(cline, format!("joint '{name}': unknown channel '{ctext}' (expected X/Y/Z + position/rotation)")))?;
                        if joints[top].channels.contains(&ch) {
                            return Err(self.error(
                                cline,
                                format!("joint '{name}': channel {ctext} repeated"),
                            ));
                        }
                        joints[top].channels.push(ch);
                    }
                }
                "JOINT" => {
                    let l = self.open_joint(&mut joints, Some(top))?;
                    stack.push((joints.len() - 1, l, false));
                }
                "End" => {
                    self.expect("Site")?;
                    if joints[top].end_site.is_some() {
                        return Err(
                            self.error(line, format!("joint '{name}' has a second End Site"))
                        );
                    }
                    self.expect("{")?;
                    self.expect("OFFSET")?;
                    joints[top].end_site = Some(self.vec3("End Site OFFSET")?);
                    self.expect("}")?;
                }
                "}" => {
                    if !has_offset {
                        return Err(self
                            .error(line, format!("joint '{name}' (line {start}) has no OFFSET")));
                    }
                    stack.pop();
                }
                other => {
                    return Err(self.error(line, format!("joint '{name}': unexpected '{other}' (expected OFFSET, CHANNELS, JOINT, End Site or '}}')")));
                }
            }
        }
        let (line, word) = self.next("'MOTION'")?;
        match word {
            "MOTION" => {}
            "ROOT" => {
                return Err(self.error(
                    line,
                    "a second ROOT: only one hierarchy per file is supported".into(),
                ));
            }
            other => {
                return Err(self.error(
                    line,
                    format!("expected 'MOTION' after the hierarchy, found '{other}'"),
                ));
            }
        }
        self.expect("Frames:")?;
        let (fline, ftext) = self.next("the frame count")?;
        let nframes = ftext.parse::<usize>().map_err(|_| {
            self.error(
                fline,
                format!("frame count '{ftext}' is not a non-negative integer"),
            )
        })?;
        self.expect("Frame")?;
        let tline = self.expect("Time:")?;
        let frame_time = self.number("Frame Time")?;
        if frame_time <= 0.0 {
            return Err(self.error(
                tline,
                format!("Frame Time must be positive, got {frame_time}"),
            ));
        }
        let first_channel = channel_starts(&joints);
        let nch = first_channel[joints.len()];
        let mut frames: Vec<Vec<f64>> = Vec::with_capacity(nframes);
        let mut rest = self.tokens[self.pos..].iter().peekable();
        while let Some(first) = rest.peek() {
            let line = first.line;
            let mut row = Vec::with_capacity(nch);
            while let Some(t) = rest.next_if(|t| t.line == line) {
                match t.text.parse::<f64>() {
                    Ok(v) if v.is_finite() => row.push(v),
                    _ => {
                        return Err(self.error(
                            line,
                            format!(
                                "value #{} '{}' is not a finite number",
                                row.len() + 1,
                                t.text
                            ),
                        ));
                    }
                }
            }
            if row.len() != nch {
                return Err(self.error(
                    line,
                    format!(
                        "frame {} has {} values, the hierarchy declares {nch} channels",
                        frames.len(),
                        row.len()
                    ),
                ));
            }
            if frames.len() == nframes {
                return Err(self.error(
                    line,
                    format!("more frame rows than the {nframes} declared by 'Frames:'"),
                ));
            }
            frames.push(row);
        }
        if nch == 0 {
            frames = vec![Vec::new(); nframes];
        }
        if frames.len() != nframes {
            return Err(self.error(
                self.last_line,
                format!(
                    "'Frames: {nframes}' but the file has {} frame rows",
                    frames.len()
                ),
            ));
        }
        Ok(Bvh {
            joints,
            first_channel,
            frame_time,
            frames,
            source: self.source.to_string(),
        })
    }
}

/// Which BVH joint drives which model body, and the clip's length unit.
#[derive(Clone, Debug, PartialEq)]
pub struct BvhMapping {
    /// `(model body name, BVH joint name)` pairs.
    pub joints: Vec<(String, String)>,
    /// Metres per BVH length unit ([`CENTIMETRE`] for GaitNet's clips).
    pub length_scale: f64,
    /// Align the rest poses (see [`bvh_to_configurations`]): each model
    /// segment is turned so that it points where the clip's segment points,
    /// for clips whose rest pose is not the model's zero pose.
    pub align_rest: bool,
}

impl BvhMapping {
    /// The `bvh` attributes of GaitNet's `skeleton_v11.xml` (its `walk.bvh`
    /// joint names), lengths in centimetres. Head and toes are unmapped.
    pub fn gaitnet() -> BvhMapping {
        let mut joints = vec![
            ("Pelvis".to_string(), "Character1_Hips".to_string()),
            ("Spine".to_string(), "Character1_Spine".to_string()),
            ("Torso".to_string(), "Character1_Spine1".to_string()),
            ("Neck".to_string(), "Character1_Neck".to_string()),
        ];
        for (suffix, side) in [("R", "Right"), ("L", "Left")] {
            for (body, bvh) in [
                ("Femur", "UpLeg"),
                ("Tibia", "Leg"),
                ("Talus", "Foot"),
                ("Shoulder", "Shoulder"),
                ("Arm", "Arm"),
                ("ForeArm", "ForeArm"),
                ("Hand", "Hand"),
            ] {
                joints.push((format!("{body}{suffix}"), format!("Character1_{side}{bvh}")));
            }
        }
        BvhMapping {
            joints,
            length_scale: CENTIMETRE,
            align_rest: false,
        }
    }

    /// Every body of `model` driven by the BVH joint of the same name (the
    /// clips [`configurations_to_bvh`] writes), bodies with a fixed joint left out.
    pub fn same_names(model: &Model, length_scale: f64) -> BvhMapping {
        let joints = model
            .bodies
            .iter()
            .filter(|b| b.joint != JointKind::Fixed)
            .map(|b| (b.name.clone(), b.name.clone()))
            .collect();
        BvhMapping {
            joints,
            length_scale,
            align_rest: false,
        }
    }
}

/// For each body of `model`, the world rotation `C` that turns its rest
/// segment onto the clip's: the segment of a mapped body runs from its joint
/// to the joints of its mapped descendants (the nearest in each branch),
/// compared between the model's zero pose and the clip's rest pose (all
/// rotation channels zero); `C` is the least-squares rotation between the
/// two sets of directions (the shortest arc for one direction, identity for
/// none and for the root).
fn rest_alignment(
    model: &Model,
    bvh: &Bvh,
    mapping: &BvhMapping,
    pairs: &[(usize, usize)],
) -> Vec<DQuat> {
    let mut data = skeleton::Data::new(model);
    skeleton::forward_kinematics_positions(model, &mut data, &model.neutral());
    let mut rest = vec![DVec3::ZERO; bvh.joints().len()];
    for (i, j) in bvh.joints().iter().enumerate() {
        rest[i] = j.parent.map_or(DVec3::ZERO, |p| rest[p] + j.offset);
    }
    let joint_of = |b: usize| pairs.iter().find(|(body, _)| *body == b).map(|p| p.1);
    (0..model.nbodies())
        .map(|b| {
            let Some(j) = joint_of(b).filter(|_| b != 0) else {
                return DQuat::IDENTITY;
            };
            // The nearest mapped descendant in each branch below b.
            let mut stack: Vec<usize> = (0..model.nbodies())
                .filter(|&c| model.bodies[c].parent == Some(b))
                .collect();
            let mut dirs = vec![];
            while let Some(c) = stack.pop() {
                match joint_of(c) {
                    Some(jc) if jc != j => {
                        let ours = data.pose[c].pos - data.pose[b].pos;
                        let theirs = (rest[jc] - rest[j]) * mapping.length_scale;
                        if ours.length() > 1e-9
                            && theirs.length() > 1e-9
                            && !dirs.iter().any(|(_, t): &(DVec3, DVec3)| {
                                (*t - theirs.normalize()).length() < 1e-9
                            })
                        {
                            dirs.push((ours.normalize(), theirs.normalize()));
                        }
                    }
                    _ => stack.extend(
                        (0..model.nbodies()).filter(|&g| model.bodies[g].parent == Some(c)),
                    ),
                }
            }
            match dirs.len() {
                0 => DQuat::IDENTITY,
                1 => DQuat::from_rotation_arc(dirs[0].0, dirs[0].1),
                _ => best_rotation(&dirs),
            }
        })
        .collect()
}

/// The rotation R minimising Σ |R aᵢ − bᵢ|² over unit-vector pairs (aᵢ, bᵢ)
/// (Horn 1987's quaternion method: the eigenvector of the largest eigenvalue
/// of the 4×4 matrix N, found by power iteration on N + 4I).
fn best_rotation(pairs: &[(DVec3, DVec3)]) -> DQuat {
    let mut s = [[0.0; 3]; 3];
    for (a, b) in pairs {
        let (a, b) = (a.to_array(), b.to_array());
        for i in 0..3 {
            for k in 0..3 {
                s[i][k] += a[i] * b[k];
            }
        }
    }
    let [[sxx, sxy, sxz], [syx, syy, syz], [szx, szy, szz]] = s;
    let n = [
        [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
        [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
        [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
        [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz],
    ];
    let shift = 4.0 * pairs.len() as f64;
    let mut v = [1.0, 0.0, 0.0, 0.0];
    for _ in 0..200 {
        let mut w = [0.0; 4];
        for i in 0..4 {
            w[i] = shift * v[i] + (0..4).map(|k| n[i][k] * v[k]).sum::<f64>();
        }
        let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
        v = w.map(|x| x / norm);
    }
    DQuat::from_xyzw(v[1], v[2], v[3], v[0]).normalize()
}

/// The configuration of `model` in every frame of `bvh` (see the module docs).
pub fn bvh_to_configurations(
    model: &Model,
    bvh: &Bvh,
    mapping: &BvhMapping,
) -> Result<Vec<Vec<f64>>, BvhError> {
    let invalid = |message: String| BvhError::Invalid {
        file: bvh.source().to_string(),
        message,
    };
    if !(mapping.length_scale.is_finite() && mapping.length_scale > 0.0) {
        return Err(invalid(format!(
            "mapping length_scale must be positive, got {}",
            mapping.length_scale
        )));
    }
    let mut pairs = Vec::with_capacity(mapping.joints.len());
    for (body, joint) in &mapping.joints {
        let b = model.body_index(body).ok_or_else(|| {
            invalid(format!(
                "mapping names body '{body}', which model {} lacks",
                model.source
            ))
        })?;
        let j = bvh.joint_index(joint).ok_or_else(|| {
            invalid(format!(
                "mapping drives body '{body}' by joint '{joint}', which the clip lacks"
            ))
        })?;
        if model.bodies[b].joint == JointKind::Fixed {
            return Err(invalid(format!(
                "mapping drives body '{body}', whose joint is fixed"
            )));
        }
        pairs.push((b, j));
    }
    if mapping.align_rest {
        return Ok(aligned_configurations(model, bvh, mapping, &pairs));
    }
    let frames = (0..bvh.frames().len())
        .map(|f| {
            let mut q = model.neutral();
            for &(b, j) in &pairs {
                let body = &model.bodies[b];
                let k = body.idx_q;
                let rot = bvh.local_rotation(j, f);
                let joint_rot = DQuat::from_mat3(&body.placement.rot).inverse() * rot;
                match body.joint {
                    JointKind::Free => {
                        let p = bvh.local_translation(j, f) * mapping.length_scale;
                        let r = rot.normalize();
                        q[k..k + 7].copy_from_slice(&[p.x, p.y, p.z, r.x, r.y, r.z, r.w]);
                    }
                    JointKind::Ball => {
                        q[k..k + 4].copy_from_slice(&joint_rot.normalize().to_array())
                    }
                    JointKind::Revolute { axis } => q[k] = axis.dot(quat_log(joint_rot)),
                    JointKind::Fixed => {}
                }
            }
            q
        })
        .collect();
    Ok(frames)
}

/// [`bvh_to_configurations`] with aligned rest poses: the world rotation of
/// each mapped body is the clip joint's world rotation times the body's rest
/// alignment `C` (so `W_body = W_joint C R⁰`, `R⁰` the body's zero-pose world
/// rotation); unmapped bodies keep a zero joint rotation; each joint then
/// takes the local rotation that gives its body that world rotation.
fn aligned_configurations(
    model: &Model,
    bvh: &Bvh,
    mapping: &BvhMapping,
    pairs: &[(usize, usize)],
) -> Vec<Vec<f64>> {
    let align = rest_alignment(model, bvh, mapping, pairs);
    let mut data = skeleton::Data::new(model);
    skeleton::forward_kinematics_positions(model, &mut data, &model.neutral());
    let rest: Vec<DQuat> = data.pose.iter().map(|x| DQuat::from_mat3(&x.rot)).collect();
    (0..bvh.frames().len())
        .map(|f| {
            let world_bvh = bvh.world_transforms(f, mapping.length_scale);
            let mut q = model.neutral();
            let mut world = vec![DQuat::IDENTITY; model.nbodies()];
            for (b, body) in model.bodies.iter().enumerate() {
                let parent = body.parent.map_or(DQuat::IDENTITY, |p| world[p]);
                let frame = parent * DQuat::from_mat3(&body.placement.rot);
                let target = pairs
                    .iter()
                    .find(|(pb, _)| *pb == b)
                    .map(|&(_, j)| DQuat::from_mat3(&world_bvh[j].rot) * align[b] * rest[b]);
                let joint_rot =
                    target.map_or(DQuat::IDENTITY, |t| (frame.inverse() * t).normalize());
                let k = body.idx_q;
                match body.joint {
                    JointKind::Free => {
                        let p =
                            world_bvh[pairs.iter().find(|(pb, _)| *pb == b).map_or(0, |p| p.1)].pos;
                        q[k..k + 7].copy_from_slice(&[
                            p.x,
                            p.y,
                            p.z,
                            joint_rot.x,
                            joint_rot.y,
                            joint_rot.z,
                            joint_rot.w,
                        ]);
                    }
                    JointKind::Ball => q[k..k + 4].copy_from_slice(&joint_rot.to_array()),
                    JointKind::Revolute { axis } => q[k] = axis.dot(quat_log(joint_rot)),
                    JointKind::Fixed => {}
                }
                // The world rotation the joint actually gives (a revolute joint keeps only its axis component).
                world[b] = parent * DQuat::from_mat3(&model.joint_transform(b, &q).rot);
            }
            q
        })
        .collect()
}

/// A BVH clip of `frames` (configurations of `model`) at `frame_time` s:
/// one joint per body, named after it, with its joint-frame offset, the
/// root's 6 channels `Xposition Yposition Zposition Zrotation Xrotation
/// Yrotation` and 3 rotation channels `Zrotation Xrotation Yrotation` on
/// every other joint; lengths in units of `length_scale` metres. Leaf bodies
/// get an End Site at twice their centre of mass (the far end of a uniform
/// segment) so that viewers draw their bones.
pub fn configurations_to_bvh(
    model: &Model,
    frames: &[Vec<f64>],
    frame_time: f64,
    length_scale: f64,
) -> Result<Bvh, BvhError> {
    let invalid = |message: String| BvhError::Invalid {
        file: model.source.clone(),
        message,
    };
    if !(length_scale.is_finite() && length_scale > 0.0) {
        return Err(invalid(format!(
            "length_scale must be positive, got {length_scale}"
        )));
    }
    let order = depth_first_order(model);
    let joints: Vec<BvhJoint> = order
        .iter()
        .map(|&b| {
            let body = &model.bodies[b];
            let is_leaf = !model.bodies.iter().any(|c| c.parent == Some(b));
            let channels = match body.joint {
                JointKind::Free => vec![
                    Channel::Xposition,
                    Channel::Yposition,
                    Channel::Zposition,
                    Channel::Zrotation,
                    Channel::Xrotation,
                    Channel::Yrotation,
                ],
                _ => vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation],
            };
            BvhJoint {
                name: body.name.clone(),
                parent: body
                    .parent
                    .map(|p| order.iter().position(|&o| o == p).unwrap_or_default()),
                offset: body.placement.pos / length_scale,
                channels,
                end_site: is_leaf.then(|| body.inertia.com * (2.0 / length_scale)),
            }
        })
        .collect();
    let mut rows = Vec::with_capacity(frames.len());
    for (f, q) in frames.iter().enumerate() {
        model
            .check_configuration(q)
            .map_err(|e| invalid(format!("frame {f}: {e}")))?;
        let mut row = Vec::with_capacity(6 + 3 * order.len());
        for &b in &order {
            let body = &model.bodies[b];
            let x = model.joint_transform(b, q);
            if body.joint == JointKind::Free {
                row.extend((x.pos / length_scale).to_array());
            }
            let (z, xr, y) = DQuat::from_mat3(&x.rot).to_euler(EulerRot::ZXY);
            row.extend([z.to_degrees(), xr.to_degrees(), y.to_degrees()]);
        }
        rows.push(row);
    }
    Bvh::new(joints, frame_time, rows, &model.source)
}

/// Body indices of `model` in depth-first order (children in index order).
fn depth_first_order(model: &Model) -> Vec<usize> {
    let mut order = Vec::with_capacity(model.nbodies());
    let mut stack = vec![0];
    while let Some(b) = stack.pop() {
        order.push(b);
        stack.extend(
            (0..model.nbodies())
                .rev()
                .filter(|&c| model.bodies[c].parent == Some(b)),
        );
    }
    order
}
