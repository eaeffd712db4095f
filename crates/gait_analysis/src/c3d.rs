//! A small C3D writer (the motion-capture format of gait labs; C3D.org's
//! "The C3D File Format User Guide", Motion Lab Systems 2008): one file of
//! 512-byte blocks, the header, the parameter section (groups POINT,
//! ANALOG, FORCE_PLATFORM, MANUFACTURER) and the data in floating point,
//! Intel byte order, one analog sample per point frame.
//!
//! Force platforms are of type 2 (six channels Fx, Fy, Fz, Mx, My, Mz in the
//! platform's frame, moments about its origin, N and N·mm).

use crate::error::AnalysisError;

/// One force platform: its four corners (lab frame, mm, numbered as the
/// format's quadrants +x+y, −x+y, −x−y, +x−y of the platform's frame), the
/// origin offset (platform frame, mm) and its six analog channels (0-based).
#[derive(Clone, Debug, PartialEq)]
pub struct ForcePlatform {
    /// Corners, lab frame, mm.
    pub corners: [[f32; 3]; 4],
    /// From the surface centre to the sensor origin, platform frame, mm.
    pub origin: [f32; 3],
    /// Analog channels Fx, Fy, Fz, Mx, My, Mz (0-based).
    pub channels: [usize; 6],
}

/// The content of a C3D file.
#[derive(Clone, Debug, PartialEq)]
pub struct C3dFile {
    /// Point (marker) labels.
    pub point_labels: Vec<String>,
    /// Per frame, per point: position in the lab frame, mm.
    pub points: Vec<Vec<[f32; 3]>>,
    /// Point frame rate, Hz.
    pub rate: f32,
    /// Analog channel labels and units.
    pub analog_labels: Vec<(String, String)>,
    /// Per frame, per channel: the analog value (one sample per frame).
    pub analog: Vec<Vec<f32>>,
    /// Force platforms over the analog channels.
    pub platforms: Vec<ForcePlatform>,
    /// Software that wrote it.
    pub software: String,
}

/// A parameter group: its id, name and parameters (name, data).
type Group<'a> = (i8, &'static str, Vec<(&'static str, Data<'a>)>);

/// A parameter's data.
enum Data<'a> {
    Int(Vec<i16>, Vec<u8>),
    Float(Vec<f32>, Vec<u8>),
    Chars(&'a [String]),
}

const BLOCK: usize = 512;
/// The format's key byte in the header and the parameter section.
const KEY: u8 = 0x50;
/// Processor type of the parameter section: Intel (little-endian IEEE floats).
const INTEL: u8 = 84;

fn push_record(out: &mut Vec<u8>, id: i8, name: &str, body: &[u8], description: &str, last: bool) {
    out.push(name.len() as u8);
    out.push(id as u8);
    out.extend_from_slice(name.as_bytes());
    // Offset from this field to the next record: itself, the body and the description.
    let next = if last {
        0
    } else {
        2 + body.len() + 1 + description.len()
    };
    out.extend_from_slice(&(next as i16).to_le_bytes());
    out.extend_from_slice(body);
    out.push(description.len() as u8);
    out.extend_from_slice(description.as_bytes());
}

fn parameter_body(data: &Data) -> Vec<u8> {
    let mut b = Vec::new();
    let dims = |b: &mut Vec<u8>, ty: i8, dims: &[u8]| {
        b.push(ty as u8);
        b.push(dims.len() as u8);
        b.extend_from_slice(dims);
    };
    match data {
        Data::Int(v, d) => {
            dims(&mut b, 2, d);
            v.iter().for_each(|x| b.extend_from_slice(&x.to_le_bytes()));
        }
        Data::Float(v, d) => {
            dims(&mut b, 4, d);
            v.iter().for_each(|x| b.extend_from_slice(&x.to_le_bytes()));
        }
        Data::Chars(strings) => {
            let width = strings.iter().map(|s| s.len()).max().unwrap_or(0).max(1);
            if strings.len() == 1 {
                dims(&mut b, -1, &[width as u8]);
            } else {
                dims(&mut b, -1, &[width as u8, strings.len() as u8]);
            }
            for s in *strings {
                b.extend_from_slice(s.as_bytes());
                b.extend(std::iter::repeat_n(b' ', width - s.len()));
            }
        }
    }
    b
}

impl C3dFile {
    /// Checks the shapes: every frame has every point and channel, platforms name existing channels, labels fit the format.
    fn check(&self) -> Result<(), AnalysisError> {
        let (np, na) = (self.point_labels.len(), self.analog_labels.len());
        if self.points.iter().any(|f| f.len() != np) || self.analog.iter().any(|f| f.len() != na) {
            return Err(AnalysisError::Input(
                "C3D: every frame needs every point and analog channel".into(),
            ));
        }
        if na > 0 && self.analog.len() != self.points.len() {
            return Err(AnalysisError::Input(
                "C3D: analog and point frames differ in number".into(),
            ));
        }
        if self
            .platforms
            .iter()
            .flat_map(|p| p.channels)
            .any(|c| c >= na)
        {
            return Err(AnalysisError::Input(
                "C3D: a force platform names a missing analog channel".into(),
            ));
        }
        let long = self
            .point_labels
            .iter()
            .chain(self.analog_labels.iter().map(|(l, _)| l))
            .find(|l| l.len() > 255 || !l.is_ascii());
        if let Some(l) = long {
            return Err(AnalysisError::Input(format!(
                "C3D: label '{l}' is not short ASCII"
            )));
        }
        if self.points.len() > i16::MAX as usize || np > 255 || na > 255 {
            return Err(AnalysisError::Input(format!(
                "C3D: {} frames, {np} points, {na} channels exceed this writer's 16-bit counts",
                self.points.len()
            )));
        }
        Ok(())
    }

    /// The file's bytes.
    pub fn to_bytes(&self) -> Result<Vec<u8>, AnalysisError> {
        self.check()?;
        let frames = self.points.len();
        let (np, na) = (self.point_labels.len(), self.analog_labels.len());
        let labels: Vec<String> = self.point_labels.clone();
        let empty_p = vec![String::new(); np.max(1)];
        let a_labels: Vec<String> = self.analog_labels.iter().map(|(l, _)| l.clone()).collect();
        let a_units: Vec<String> = self.analog_labels.iter().map(|(_, u)| u.clone()).collect();
        let empty_a = vec![String::new(); na.max(1)];
        let na_u8 = na as u8;
        let nf = self.platforms.len();
        let software = [self.software.clone()];
        let mm = ["mm".to_string()];
        // The data start block depends on the parameter section's length: lay it out twice.
        let section = |data_start: i16| {
            let groups: Vec<Group> = vec![
                (
                    1,
                    "POINT",
                    vec![
                        ("USED", Data::Int(vec![np as i16], vec![])),
                        ("SCALE", Data::Float(vec![-1.0], vec![])),
                        ("RATE", Data::Float(vec![self.rate], vec![])),
                        ("DATA_START", Data::Int(vec![data_start], vec![])),
                        ("FRAMES", Data::Int(vec![frames as i16], vec![])),
                        ("UNITS", Data::Chars(&mm)),
                        (
                            "LABELS",
                            Data::Chars(if np > 0 { &labels } else { &empty_p }),
                        ),
                        ("DESCRIPTIONS", Data::Chars(&empty_p)),
                    ],
                ),
                (
                    2,
                    "ANALOG",
                    vec![
                        ("USED", Data::Int(vec![na as i16], vec![])),
                        ("RATE", Data::Float(vec![self.rate], vec![])),
                        ("GEN_SCALE", Data::Float(vec![1.0], vec![])),
                        ("SCALE", Data::Float(vec![1.0; na], vec![na_u8])),
                        ("OFFSET", Data::Int(vec![0; na], vec![na_u8])),
                        ("BITS", Data::Int(vec![16], vec![])),
                        (
                            "LABELS",
                            Data::Chars(if na > 0 { &a_labels } else { &empty_a }),
                        ),
                        ("DESCRIPTIONS", Data::Chars(&empty_a)),
                        (
                            "UNITS",
                            Data::Chars(if na > 0 { &a_units } else { &empty_a }),
                        ),
                    ],
                ),
                (
                    3,
                    "FORCE_PLATFORM",
                    vec![
                        ("USED", Data::Int(vec![nf as i16], vec![])),
                        ("TYPE", Data::Int(vec![2; nf], vec![nf as u8])),
                        ("ZERO", Data::Int(vec![1, 0], vec![2])),
                        (
                            "CORNERS",
                            Data::Float(
                                self.platforms
                                    .iter()
                                    .flat_map(|p| p.corners.iter().flatten().copied())
                                    .collect(),
                                vec![3, 4, nf as u8],
                            ),
                        ),
                        (
                            "ORIGIN",
                            Data::Float(
                                self.platforms.iter().flat_map(|p| p.origin).collect(),
                                vec![3, nf as u8],
                            ),
                        ),
                        (
                            "CHANNEL",
                            Data::Int(
                                self.platforms
                                    .iter()
                                    .flat_map(|p| p.channels.map(|c| c as i16 + 1))
                                    .collect(),
                                vec![6, nf as u8],
                            ),
                        ),
                    ],
                ),
                (
                    4,
                    "MANUFACTURER",
                    vec![("SOFTWARE", Data::Chars(&software))],
                ),
            ];
            let mut out = vec![1, KEY, 0, INTEL];
            let count: usize = groups.iter().map(|g| 1 + g.2.len()).sum();
            let mut written = 0;
            for (id, name, params) in &groups {
                written += 1;
                push_record(&mut out, -id, name, &[], "", false);
                for (pname, data) in params {
                    written += 1;
                    push_record(
                        &mut out,
                        *id,
                        pname,
                        &parameter_body(data),
                        "",
                        written == count,
                    );
                }
            }
            let blocks = out.len().div_ceil(BLOCK);
            out[2] = blocks as u8;
            out.resize(blocks * BLOCK, 0);
            out
        };
        let blocks = section(0).len() / BLOCK;
        let data_start = 2 + blocks;
        let parameters = section(data_start as i16);
        let mut header = vec![0u8; BLOCK];
        let word = |h: &mut Vec<u8>, w: usize, v: i16| {
            h[2 * (w - 1)..2 * w].copy_from_slice(&v.to_le_bytes())
        };
        header[0] = 2;
        header[1] = KEY;
        word(&mut header, 2, np as i16);
        word(&mut header, 3, na as i16);
        word(&mut header, 4, 1);
        word(&mut header, 5, frames as i16);
        word(&mut header, 6, 10);
        header[12..16].copy_from_slice(&(-1.0f32).to_le_bytes());
        word(&mut header, 9, data_start as i16);
        word(&mut header, 10, 1);
        header[20..24].copy_from_slice(&self.rate.to_le_bytes());
        let mut out = header;
        out.extend(parameters);
        for k in 0..frames {
            for p in &self.points[k] {
                for x in p {
                    out.extend_from_slice(&x.to_le_bytes());
                }
                // Residual and camera word: 0, a valid point.
                out.extend_from_slice(&0.0f32.to_le_bytes());
            }
            if na > 0 {
                for x in &self.analog[k] {
                    out.extend_from_slice(&x.to_le_bytes());
                }
            }
        }
        out.resize(out.len().div_ceil(BLOCK) * BLOCK, 0);
        Ok(out)
    }
}
