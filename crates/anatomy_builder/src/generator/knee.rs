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
//! (0, −0.333, 0.045) and a tibia-fixed patella point (0, 0.0275, 0.041),
//! then along the patellar tendon to the tuberosity, which keeps the
//! extension moment arm positive over the whole 0–137° flexion range (the
//! patella point stays between the femoral via point's direction and its
//! opposite). The patella point is placed so that the vasti's moment arm
//! follows the published patellar-tendon curve: about 4 cm at full
//! extension rising to a 4.5–5 cm peak at 30–60° (Buford et al. 1997,
//! IEEE Trans Rehabil Eng 5:367; Herzog & Read 1993, J Anat 182:213); here
//! 38 / 49 / 44 mm at 0 / 30 / 60° for vastus lateralis. The hamstrings
//! end on tibia points behind and below the knee centre, placed at ≤ 206°
//! from the long axis so that they remain flexors to full flexion.
//!
//! Parameters: Rajagopal et al. 2016 with Lai et al. 2017's fibre lengths
//! ([`RAJAGOPAL_LAI`]), rectus femoris from gait2392 ([`GAIT2392`], why
//! there); rectus femoris, vastus intermedius, vastus medialis,
//! semimembranosus and biceps femoris short head split in two and vastus
//! lateralis in three (force divided evenly); popliteus from Horsman et
//! al. 2007. Type I fractions: Johnson et al. 1973 (rectus femoris 0.38,
//! vastus lateralis 0.42, vastus medialis 0.52, biceps femoris 0.6,
//! semitendinosus 0.5).

use super::{GAIT2392, HORSMAN2007, P, RAJAGOPAL_LAI, Row, row};

const SUPRA: P = P("Femur", 0.0, -0.333, 0.045);
const PATELLA: P = P("Tibia", 0.0, 0.0275, 0.041);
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
        &[
            P("Pelvis", 0.095, -0.03, 0.045),
            P("Femur", 0.005, -0.333, 0.045),
            PATELLA,
            TUBEROSITY,
        ],
    ),
    row(
        "vastus_lateralis_1",
        "vastus lateralis",
        RAJAGOPAL_LAI,
        1716.3,
        0.1170,
        14.5,
        0.42,
        &["knee: extension"],
        &[
            P("Femur", 0.055, -0.06, 0.01),
            P("Femur", 0.015, -0.333, 0.043),
            PATELLA,
            TUBEROSITY,
        ],
    ),
    row(
        "vastus_lateralis_2",
        "vastus lateralis",
        RAJAGOPAL_LAI,
        1716.3,
        0.1170,
        14.5,
        0.42,
        &["knee: extension"],
        &[
            P("Femur", 0.05, -0.15, 0.0),
            P("Femur", 0.015, -0.333, 0.043),
            PATELLA,
            TUBEROSITY,
        ],
    ),
    row(
        "vastus_lateralis_3",
        "vastus lateralis",
        RAJAGOPAL_LAI,
        1716.3,
        0.1170,
        14.5,
        0.42,
        &["knee: extension"],
        &[
            P("Femur", 0.045, -0.24, 0.0),
            P("Femur", 0.015, -0.333, 0.043),
            PATELLA,
            TUBEROSITY,
        ],
    ),
    row(
        "vastus_medialis_1",
        "vastus medialis",
        RAJAGOPAL_LAI,
        1373.9,
        0.1100,
        24.2,
        0.52,
        &["knee: extension"],
        &[
            P("Femur", 0.01, -0.17, -0.015),
            P("Femur", -0.015, -0.333, 0.043),
            PATELLA,
            TUBEROSITY,
        ],
    ),
    row(
        "vastus_medialis_2",
        "vastus medialis",
        RAJAGOPAL_LAI,
        1373.9,
        0.1100,
        24.2,
        0.52,
        &["knee: extension"],
        &[
            P("Femur", -0.005, -0.26, -0.01),
            P("Femur", -0.02, -0.333, 0.04),
            PATELLA,
            TUBEROSITY,
        ],
    ),
    row(
        "vastus_intermedius_1",
        "vastus intermedius",
        RAJAGOPAL_LAI,
        848.7,
        0.1170,
        3.6,
        0.5,
        &["knee: extension"],
        &[P("Femur", 0.035, -0.12, 0.025), SUPRA, PATELLA, TUBEROSITY],
    ),
    row(
        "vastus_intermedius_2",
        "vastus intermedius",
        RAJAGOPAL_LAI,
        848.7,
        0.1170,
        3.6,
        0.5,
        &["knee: extension"],
        &[P("Femur", 0.03, -0.22, 0.03), SUPRA, PATELLA, TUBEROSITY],
    ),
    row(
        "semimembranosus_1",
        "semimembranosus",
        RAJAGOPAL_LAI,
        1100.5,
        0.0860,
        14.6,
        0.5,
        &["hip: extension", "knee: flexion"],
        &[
            P("Pelvis", 0.07, -0.11, -0.05),
            P("Tibia", -0.03, -0.045, -0.022),
        ],
    ),
    row(
        "semimembranosus_2",
        "semimembranosus",
        RAJAGOPAL_LAI,
        1100.5,
        0.0860,
        14.6,
        0.5,
        &["hip: extension", "knee: flexion"],
        &[
            P("Pelvis", 0.075, -0.105, -0.045),
            P("Tibia", -0.035, -0.045, -0.02),
        ],
    ),
    row(
        "semitendinosus",
        "semitendinosus",
        RAJAGOPAL_LAI,
        591.3,
        0.1930,
        13.8,
        0.5,
        &["hip: extension [-115, 33]", "knee: flexion"],
        &[
            P("Pelvis", 0.06, -0.12, -0.05),
            P("Tibia", -0.035, -0.05, -0.022),
            P("Tibia", -0.025, -0.075, 0.02),
        ],
    ),
    row(
        "biceps_femoris_long",
        "biceps femoris long head",
        RAJAGOPAL_LAI,
        1313.2,
        0.0976,
        10.1,
        0.6,
        &["hip: extension", "knee: flexion"],
        &[
            P("Pelvis", 0.062, -0.118, -0.05),
            P("Tibia", 0.045, -0.055, -0.015),
        ],
    ),
    row(
        "biceps_femoris_short_1",
        "biceps femoris short head",
        RAJAGOPAL_LAI,
        278.6,
        0.1103,
        15.1,
        0.6,
        &["knee: flexion"],
        &[
            P("Femur", 0.035, -0.20, -0.025),
            P("Tibia", 0.045, -0.055, -0.015),
        ],
    ),
    row(
        "biceps_femoris_short_2",
        "biceps femoris short head",
        RAJAGOPAL_LAI,
        278.6,
        0.1103,
        15.1,
        0.6,
        &["knee: flexion"],
        &[
            P("Femur", 0.03, -0.27, -0.025),
            P("Tibia", 0.045, -0.06, -0.015),
        ],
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
        &[
            P("Femur", 0.035, -0.39, -0.005),
            P("Tibia", -0.02, -0.065, -0.025),
        ],
    ),
];
