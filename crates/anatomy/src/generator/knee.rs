//! Knee muscles (right side): quadriceps, hamstrings, popliteus. Femur
//! points: origin at the hip centre, knee centre at (0, −0.4133, 0). Tibia
//! points: origin at the knee centre; tibial tuberosity (0, −0.065, 0.035),
//! fibular head (0.045, −0.055, −0.015), pes anserinus (−0.025, −0.08, 0.02).
//!
//! Rectus femoris's straight head arises 4.1 cm anterior and 3.6 cm
//! superior to the hip centre, its offset in gait2392 (origin
//! (−0.0295, −0.0311, 0.0968) m against the hip centre (−0.0707, −0.0661,
//! 0.0835) m in gait2392's pelvis frame, x anterior), just behind our AIIS
//! landmark (hip-flexion moment arm 3.5–5 cm; Németh & Ohlsén 1985).
//!
//! Wrapping: the quadriceps run over a suprapatellar femur via point
//! (0, −0.333, 0.045) and a tibia-fixed patella point (0, 0.035, 0.045), then
//! along the patellar tendon to the tuberosity, which keeps the extension
//! moment arm positive over the whole 0–137° flexion range (the patella point
//! stays between the femoral via point's direction and its opposite). The
//! hamstrings end on tibia points behind and below the knee centre, placed at
//! ≤ 206° from the long axis so that they remain flexors to full flexion.
//!
//! Parameters: OpenSim's gait2392 model as distributed ([`GAIT2392`]); rectus femoris, vastus
//! intermedius, vastus medialis and semimembranosus split in two and vastus
//! lateralis in three (force divided evenly); popliteus from Horsman et al.
//! 2007. Type I fractions: Johnson et al. 1973 (rectus femoris 0.38, vastus
//! lateralis 0.42, vastus medialis 0.52, biceps femoris 0.6, semitendinosus 0.5).

use super::{GAIT2392, HORSMAN2007, P, Row, row};

const SUPRA: P = P("Femur", 0.0, -0.333, 0.045);
const PATELLA: P = P("Tibia", 0.0, 0.035, 0.045);
const TUBEROSITY: P = P("Tibia", 0.0, -0.065, 0.035);

pub(super) const ROWS: &[Row] = &[
    row(
        "rectus_femoris_1",
        "rectus femoris",
        GAIT2392,
        584.5,
        0.114,
        5.0,
        0.38,
        &["hip: flexion", "knee: extension"],
        &[P("Pelvis", 0.10, -0.015, 0.041), SUPRA, PATELLA, TUBEROSITY],
    ),
    row(
        "rectus_femoris_2",
        "rectus femoris",
        GAIT2392,
        584.5,
        0.114,
        5.0,
        0.38,
        &["hip: flexion [-103, 34]", "knee: extension"],
        &[P("Pelvis", 0.095, -0.03, 0.045), P("Femur", 0.005, -0.333, 0.045), PATELLA, TUBEROSITY],
    ),
    row(
        "vastus_lateralis_1",
        "vastus lateralis",
        GAIT2392,
        623.7,
        0.084,
        5.0,
        0.42,
        &["knee: extension"],
        &[P("Femur", 0.055, -0.06, 0.01), P("Femur", 0.015, -0.333, 0.043), PATELLA, TUBEROSITY],
    ),
    row(
        "vastus_lateralis_2",
        "vastus lateralis",
        GAIT2392,
        623.7,
        0.084,
        5.0,
        0.42,
        &["knee: extension"],
        &[P("Femur", 0.05, -0.15, 0.0), P("Femur", 0.015, -0.333, 0.043), PATELLA, TUBEROSITY],
    ),
    row(
        "vastus_lateralis_3",
        "vastus lateralis",
        GAIT2392,
        623.7,
        0.084,
        5.0,
        0.42,
        &["knee: extension"],
        &[P("Femur", 0.045, -0.24, 0.0), P("Femur", 0.015, -0.333, 0.043), PATELLA, TUBEROSITY],
    ),
    row(
        "vastus_medialis_1",
        "vastus medialis",
        GAIT2392,
        647.0,
        0.089,
        5.0,
        0.52,
        &["knee: extension"],
        &[P("Femur", 0.01, -0.17, -0.015), P("Femur", -0.015, -0.333, 0.043), PATELLA, TUBEROSITY],
    ),
    row(
        "vastus_medialis_2",
        "vastus medialis",
        GAIT2392,
        647.0,
        0.089,
        5.0,
        0.52,
        &["knee: extension"],
        &[P("Femur", -0.005, -0.26, -0.01), P("Femur", -0.02, -0.333, 0.04), PATELLA, TUBEROSITY],
    ),
    row(
        "vastus_intermedius_1",
        "vastus intermedius",
        GAIT2392,
        682.5,
        0.087,
        3.0,
        0.5,
        &["knee: extension"],
        &[P("Femur", 0.035, -0.12, 0.025), SUPRA, PATELLA, TUBEROSITY],
    ),
    row(
        "vastus_intermedius_2",
        "vastus intermedius",
        GAIT2392,
        682.5,
        0.087,
        3.0,
        0.5,
        &["knee: extension"],
        &[P("Femur", 0.03, -0.22, 0.03), SUPRA, PATELLA, TUBEROSITY],
    ),
    row(
        "semimembranosus_1",
        "semimembranosus",
        GAIT2392,
        644.0,
        0.080,
        15.0,
        0.5,
        &["hip: extension", "knee: flexion"],
        &[P("Pelvis", 0.07, -0.11, -0.05), P("Tibia", -0.03, -0.045, -0.022)],
    ),
    row(
        "semimembranosus_2",
        "semimembranosus",
        GAIT2392,
        644.0,
        0.080,
        15.0,
        0.5,
        &["hip: extension", "knee: flexion"],
        &[P("Pelvis", 0.075, -0.105, -0.045), P("Tibia", -0.035, -0.045, -0.02)],
    ),
    row(
        "semitendinosus",
        "semitendinosus",
        GAIT2392,
        410.0,
        0.201,
        5.0,
        0.5,
        &["hip: extension [-115, 33]", "knee: flexion"],
        &[P("Pelvis", 0.06, -0.12, -0.05), P("Tibia", -0.035, -0.05, -0.022), P("Tibia", -0.025, -0.075, 0.02)],
    ),
    row(
        "biceps_femoris_long",
        "biceps femoris long head",
        GAIT2392,
        896.0,
        0.109,
        0.0,
        0.6,
        &["hip: extension", "knee: flexion"],
        &[P("Pelvis", 0.062, -0.118, -0.05), P("Tibia", 0.045, -0.055, -0.015)],
    ),
    row(
        "biceps_femoris_short_1",
        "biceps femoris short head",
        GAIT2392,
        402.0,
        0.173,
        23.0,
        0.6,
        &["knee: flexion"],
        &[P("Femur", 0.035, -0.20, -0.025), P("Tibia", 0.045, -0.055, -0.015)],
    ),
    row(
        "biceps_femoris_short_2",
        "biceps femoris short head",
        GAIT2392,
        402.0,
        0.173,
        23.0,
        0.6,
        &["knee: flexion"],
        &[P("Femur", 0.03, -0.27, -0.025), P("Tibia", 0.045, -0.06, -0.015)],
    ),
    row(
        "popliteus",
        "popliteus",
        HORSMAN2007,
        300.0,
        0.03,
        0.0,
        0.5,
        &["knee: flexion"],
        &[P("Femur", 0.035, -0.39, -0.005), P("Tibia", -0.02, -0.065, -0.025)],
    ),
];
