//! The state vector (paper Eq. 3) and its layout table.
//!
//! | block | dims | content (world frame, y up, walking along +z) | scale |
//! | --- | --- | --- | --- |
//! | `com_velocity` | 3 | whole-body COM velocity, m/s | 1 |
//! | `com_height` | 1 | COM height above the ground, m | 1 |
//! | `body_positions` | 3 × bodies | each body's COM minus the whole-body COM, m | 1 |
//! | `body_orientations` | 6 × bodies | first two columns of each link's rotation matrix | 1 |
//! | `body_velocities` | 3 × bodies | each body's COM velocity minus the whole-body COM velocity, m/s | 1 |
//! | `body_angular_velocities` | 3 × bodies | each body's angular velocity, rad/s | 0.2 |
//! | `joint_capacity` | 3 × actuated DoFs | s_joint = (F^c_min, F^c_max, F^p) per DoF, N·m (zeros without muscles) | 0.008 |
//! | `gait` | 8 | φ, t̂, stride (m), cadence (steps/s), target speed (m/s), next foothold − COM (3, m) | 1 |
//! | `body` | 10 | the body-proportion ratios C_body | 1 |
//! | `conditions` | 2 × domain units | weakness then contracture of the domain's varying units | 1 |
//!
//! The scales (the original's) bring the entries to order one; the trainer
//! adds its running normalisation inside the exported network.

/// One named block of the state vector.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    /// Stable name.
    pub name: &'static str,
    /// First index in the state vector.
    pub offset: usize,
    /// Number of entries.
    pub len: usize,
    /// Factor applied to the physical values.
    pub scale: f64,
}

/// The layout of the state vector for a model and a domain.
#[derive(Clone, Debug, PartialEq)]
pub struct StateLayout {
    /// Blocks in vector order.
    pub blocks: Vec<Block>,
}

/// Scale of angular velocities in the state.
pub const ANGULAR_VELOCITY_SCALE: f64 = 0.2;
/// Scale of joint force capacities in the state.
pub const CAPACITY_SCALE: f64 = 0.008;

impl StateLayout {
    /// The layout for `bodies` bodies, `actuated` actuated DoFs and `domain_units` varying muscle units.
    pub fn new(bodies: usize, actuated: usize, domain_units: usize) -> StateLayout {
        let spec: [(&'static str, usize, f64); 10] = [
            ("com_velocity", 3, 1.0),
            ("com_height", 1, 1.0),
            ("body_positions", 3 * bodies, 1.0),
            ("body_orientations", 6 * bodies, 1.0),
            ("body_velocities", 3 * bodies, 1.0),
            (
                "body_angular_velocities",
                3 * bodies,
                ANGULAR_VELOCITY_SCALE,
            ),
            ("joint_capacity", 3 * actuated, CAPACITY_SCALE),
            ("gait", 8, 1.0),
            ("body", anatomy::scaling::BODY_PARAMETERS.len(), 1.0),
            ("conditions", 2 * domain_units, 1.0),
        ];
        let mut offset = 0;
        let blocks = spec
            .into_iter()
            .map(|(name, len, scale)| {
                let b = Block {
                    name,
                    offset,
                    len,
                    scale,
                };
                offset += len;
                b
            })
            .collect();
        StateLayout { blocks }
    }

    /// Total dimension.
    pub fn dim(&self) -> usize {
        self.blocks.last().map_or(0, |b| b.offset + b.len)
    }

    /// The block named `name`.
    pub fn block(&self, name: &str) -> Option<&Block> {
        self.blocks.iter().find(|b| b.name == name)
    }
}

/// Writes the blocks in order: a small helper that checks the layout as it goes.
pub(crate) struct StateWriter<'a> {
    layout: &'a StateLayout,
    out: Vec<f64>,
    next: usize,
}

impl<'a> StateWriter<'a> {
    pub fn new(layout: &'a StateLayout) -> Self {
        StateWriter {
            layout,
            out: Vec::with_capacity(layout.dim()),
            next: 0,
        }
    }

    /// Appends block `name` (which must be the next one) from physical values.
    pub fn block(&mut self, name: &str, values: impl IntoIterator<Item = f64>) {
        let b = &self.layout.blocks[self.next];
        assert_eq!(b.name, name, "state blocks written out of order");
        let start = self.out.len();
        self.out.extend(values.into_iter().map(|v| v * b.scale));
        assert_eq!(
            self.out.len() - start,
            b.len,
            "block `{name}` has the wrong length"
        );
        self.next += 1;
    }

    pub fn finish(self) -> Vec<f64> {
        assert_eq!(self.next, self.layout.blocks.len(), "state blocks missing");
        self.out
    }
}
