//! Ankle and foot muscles (right side). Tibia points: origin at the knee
//! centre, ankle centre at (0, −0.415, 0); the fibula is lateral (lat 0.04–0.045).
//! Talus (foot) points: origin at the ankle centre; the foot box spans fwd
//! −0.079…0.12 and up −0.066 (sole)…−0.006; calcaneal tuberosity (Achilles
//! insertion) (0, −0.025, −0.05), navicular (−0.03, −0.04, 0.045), medial
//! cuneiform (−0.025, −0.045, 0.07), base of the 5th metatarsal (0.04, −0.05,
//! 0.06). Toe joints (metatarsophalangeal): big toe (FootThumb) at (−0.0202,
//! −0.0489, 0.1198), lesser toes (FootPinky) at (0.0169, −0.0489, 0.1198);
//! toe points are in the toe segments' frames (origin at the joint).
//!
//! Wrapping: the gastrocnemii arise 2.8 cm above the knee centre on the
//! posterior femur, just above the condyles (lat ±0.025–0.035, up −0.385,
//! fwd −0.008…−0.012), and wrap over the femoral condyles' cylinder
//! ([`super::knee::condyles`]: about the flexion axis, radius 2.5 cm), which
//! holds their knee moment arm at 2.5 cm near extension; in flexion the
//! origin's height above the axis sets it (2.5–3 cm), against the
//! reference's 2.2–2.9 cm (a fixed femur via point behind the condyle, as
//! before, let it collapse to 2 mm at 93°). The Achilles tendon and the triceps surae run over a via point
//! on the distal posterior tibia (0, −0.30, −0.04…−0.045); the deep flexors
//! (tibialis posterior, FDL, FHL) pass behind the medial malleolus and under
//! the sustentaculum tali; the peronei behind the lateral malleolus (lat 0.028) and (longus)
//! under the cuboid; the dorsiflexors under the extensor retinaculum
//! (distal anterior tibia), the toe flexors under the metatarsal heads.
//!
//! Parameters: Rajagopal et al. 2016 with Lai et al. 2017's fibre lengths
//! ([`RAJAGOPAL_LAI`]), peroneus tertius, which it lacks, from gait2392
//! ([`GAIT2392`]); gastrocnemii split in two and soleus in three, tibialis
//! anterior, EDL and FDL in two (force divided);
//! plantaris and the intrinsic foot muscles from Horsman et al. 2007. Type I
//! fractions: Johnson et al. 1973 (soleus 0.8, gastrocnemius medial 0.51 and
//! lateral 0.47, tibialis anterior 0.73, peroneus longus 0.63, EDB 0.45).

use super::knee::condyles;
use super::{GAIT2392, HORSMAN2007, P, RAJAGOPAL_LAI, Row, row};

const ACHILLES: P = P("Talus", 0.0, -0.025, -0.05);

pub(super) const ROWS: &[Row] = &[
    row(
        "gastrocnemius_medial_1",
        "gastrocnemius medial head",
        RAJAGOPAL_LAI,
        1557.8,
        0.0590,
        9.5,
        0.51,
        &["knee: flexion [0, 90]", "ankle: plantarflexion"],
        &[
            P("Femur", -0.025, -0.385, -0.012),
            P("Tibia", -0.01, -0.30, -0.045),
            ACHILLES,
        ],
    )
    .wrapped(condyles(0)),
    row(
        "gastrocnemius_medial_2",
        "gastrocnemius medial head",
        RAJAGOPAL_LAI,
        1557.8,
        0.0590,
        9.5,
        0.51,
        &["knee: flexion [0, 90]", "ankle: plantarflexion"],
        &[
            P("Femur", -0.035, -0.385, -0.008),
            P("Tibia", -0.015, -0.30, -0.045),
            P("Talus", -0.005, -0.025, -0.05),
        ],
    )
    .wrapped(condyles(0)),
    row(
        "gastrocnemius_lateral_1",
        "gastrocnemius lateral head",
        RAJAGOPAL_LAI,
        787.5,
        0.0690,
        12.0,
        0.47,
        &["knee: flexion [0, 90]", "ankle: plantarflexion"],
        &[
            P("Femur", 0.025, -0.385, -0.012),
            P("Tibia", 0.01, -0.30, -0.045),
            ACHILLES,
        ],
    )
    .wrapped(condyles(0)),
    row(
        "gastrocnemius_lateral_2",
        "gastrocnemius lateral head",
        RAJAGOPAL_LAI,
        787.5,
        0.0690,
        12.0,
        0.47,
        &["knee: flexion [0, 90]", "ankle: plantarflexion"],
        &[
            P("Femur", 0.035, -0.385, -0.008),
            P("Tibia", 0.015, -0.30, -0.045),
            P("Talus", 0.005, -0.025, -0.05),
        ],
    )
    .wrapped(condyles(0)),
    row(
        "soleus_1",
        "soleus",
        RAJAGOPAL_LAI,
        2064.9,
        0.0440,
        21.9,
        0.8,
        &["ankle: plantarflexion"],
        &[
            P("Tibia", 0.04, -0.09, -0.02),
            P("Tibia", 0.005, -0.30, -0.04),
            ACHILLES,
        ],
    ),
    row(
        "soleus_2",
        "soleus",
        RAJAGOPAL_LAI,
        2064.9,
        0.0440,
        21.9,
        0.8,
        &["ankle: plantarflexion"],
        &[
            P("Tibia", 0.0, -0.15, -0.025),
            P("Tibia", 0.0, -0.30, -0.04),
            ACHILLES,
        ],
    ),
    row(
        "soleus_3",
        "soleus",
        RAJAGOPAL_LAI,
        2064.9,
        0.0440,
        21.9,
        0.8,
        &["ankle: plantarflexion"],
        &[
            P("Tibia", -0.02, -0.20, -0.02),
            P("Tibia", -0.005, -0.30, -0.04),
            ACHILLES,
        ],
    ),
    row(
        "plantaris",
        "plantaris",
        HORSMAN2007,
        60.0,
        0.05,
        4.0,
        0.5,
        &["knee: flexion", "ankle: plantarflexion"],
        &[
            P("Femur", 0.03, -0.365, -0.022),
            P("Tibia", 0.0, -0.30, -0.045),
            P("Talus", -0.005, -0.025, -0.052),
        ],
    ),
    row(
        "tibialis_anterior_1",
        "tibialis anterior",
        RAJAGOPAL_LAI,
        613.7,
        0.0683,
        11.2,
        0.73,
        &["ankle: dorsiflexion", "ankle: inversion"],
        &[
            P("Tibia", 0.025, -0.10, 0.02),
            P("Tibia", 0.0, -0.385, 0.03),
            P("Talus", -0.025, -0.045, 0.07),
        ],
    ),
    row(
        "tibialis_anterior_2",
        "tibialis anterior",
        RAJAGOPAL_LAI,
        613.7,
        0.0683,
        11.2,
        0.73,
        &["ankle: dorsiflexion", "ankle: inversion"],
        &[
            P("Tibia", 0.02, -0.20, 0.025),
            P("Tibia", -0.002, -0.385, 0.03),
            P("Talus", -0.025, -0.048, 0.065),
        ],
    ),
    row(
        "tibialis_posterior",
        "tibialis posterior",
        RAJAGOPAL_LAI,
        1730.2,
        0.0378,
        13.0,
        0.5,
        &["ankle: plantarflexion", "ankle: inversion"],
        &[
            P("Tibia", 0.01, -0.12, -0.02),
            P("Tibia", -0.02, -0.405, -0.011),
            P("Talus", -0.02, -0.035, -0.008),
            P("Talus", -0.03, -0.04, 0.045),
        ],
    ),
    row(
        "peroneus_longus",
        "peroneus longus",
        RAJAGOPAL_LAI,
        1115.4,
        0.0508,
        14.2,
        0.63,
        &["ankle: plantarflexion", "ankle: eversion"],
        &[
            P("Tibia", 0.045, -0.07, -0.01),
            P("Tibia", 0.028, -0.41, -0.011),
            P("Talus", 0.025, -0.045, -0.006),
            P("Talus", 0.025, -0.06, 0.04),
            P("Talus", -0.02, -0.06, 0.065),
        ],
    ),
    row(
        "peroneus_brevis",
        "peroneus brevis",
        RAJAGOPAL_LAI,
        521.2,
        0.0454,
        11.8,
        0.5,
        &["ankle: plantarflexion", "ankle: eversion"],
        &[
            P("Tibia", 0.04, -0.25, -0.01),
            P("Tibia", 0.028, -0.41, -0.008),
            P("Talus", 0.025, -0.04, -0.002),
            P("Talus", 0.035, -0.05, 0.06),
        ],
    ),
    row(
        "peroneus_tertius",
        "peroneus tertius",
        GAIT2392,
        180.0,
        0.079,
        13.0,
        0.5,
        &["ankle: dorsiflexion", "ankle: eversion"],
        &[
            P("Tibia", 0.035, -0.28, 0.02),
            P("Tibia", 0.03, -0.385, 0.03),
            P("Talus", 0.04, -0.04, 0.08),
        ],
    ),
    row(
        "extensor_digitorum_longus_1",
        "extensor digitorum longus",
        RAJAGOPAL_LAI,
        301.7,
        0.0693,
        12.5,
        0.5,
        &["ankle: dorsiflexion", "lateral toes: extension"],
        &[
            P("Tibia", 0.03, -0.10, 0.01),
            P("Tibia", 0.015, -0.385, 0.03),
            P("Talus", 0.017, -0.03, 0.10),
            P("FootPinky", 0.0, 0.006, 0.035),
        ],
    ),
    row(
        "extensor_digitorum_longus_2",
        "extensor digitorum longus",
        RAJAGOPAL_LAI,
        301.7,
        0.0693,
        12.5,
        0.5,
        &["ankle: dorsiflexion", "medial toes: extension"],
        &[
            P("Tibia", 0.03, -0.16, 0.012),
            P("Tibia", 0.012, -0.385, 0.03),
            P("Talus", -0.012, -0.03, 0.10),
            P("FootThumb", 0.01, 0.006, 0.035),
        ],
    ),
    row(
        "extensor_hallucis_longus",
        "extensor hallucis longus",
        RAJAGOPAL_LAI,
        285.9,
        0.0748,
        11.3,
        0.5,
        &["ankle: dorsiflexion", "medial toes: extension"],
        &[
            P("Tibia", 0.025, -0.20, 0.015),
            P("Tibia", 0.005, -0.385, 0.032),
            P("Talus", -0.02, -0.03, 0.10),
            P("FootThumb", 0.0, 0.006, 0.04),
        ],
    ),
    row(
        "flexor_digitorum_longus_1",
        "flexor digitorum longus",
        RAJAGOPAL_LAI,
        211.6,
        0.0446,
        12.9,
        0.5,
        &["ankle: plantarflexion", "lateral toes: flexion"],
        &[
            P("Tibia", -0.01, -0.15, -0.02),
            P("Tibia", -0.02, -0.405, -0.010),
            P("Talus", -0.02, -0.035, -0.008),
            P("Talus", 0.017, -0.062, 0.10),
            P("FootPinky", 0.0, -0.012, 0.035),
        ],
    ),
    row(
        "flexor_digitorum_longus_2",
        "flexor digitorum longus",
        RAJAGOPAL_LAI,
        211.6,
        0.0446,
        12.9,
        0.5,
        &["ankle: plantarflexion", "medial toes: flexion"],
        &[
            P("Tibia", -0.012, -0.20, -0.02),
            P("Tibia", -0.022, -0.405, -0.010),
            P("Talus", -0.022, -0.035, -0.008),
            P("Talus", -0.012, -0.062, 0.10),
            P("FootThumb", 0.01, -0.012, 0.035),
        ],
    ),
    row(
        "flexor_hallucis_longus",
        "flexor hallucis longus",
        RAJAGOPAL_LAI,
        907.8,
        0.0527,
        14.8,
        0.5,
        &["ankle: plantarflexion", "medial toes: flexion"],
        &[
            P("Tibia", 0.03, -0.22, -0.025),
            P("Tibia", -0.015, -0.405, -0.016),
            P("Talus", -0.018, -0.038, -0.013),
            P("Talus", -0.02, -0.062, 0.10),
            P("FootThumb", 0.0, -0.012, 0.04),
        ],
    ),
    row(
        "extensor_digitorum_brevis",
        "extensor digitorum brevis",
        HORSMAN2007,
        120.0,
        0.05,
        10.0,
        0.45,
        &["lateral toes: extension"],
        &[
            P("Talus", 0.03, -0.045, 0.01),
            P("Talus", 0.017, -0.033, 0.105),
            P("FootPinky", 0.0, 0.006, 0.03),
        ],
    ),
    row(
        "flexor_digitorum_brevis",
        "flexor digitorum brevis",
        HORSMAN2007,
        180.0,
        0.045,
        10.0,
        0.5,
        &["lateral toes: flexion"],
        &[
            P("Talus", 0.0, -0.06, -0.04),
            P("Talus", 0.015, -0.062, 0.10),
            P("FootPinky", 0.0, -0.012, 0.03),
        ],
    ),
    row(
        "abductor_hallucis",
        "abductor hallucis",
        HORSMAN2007,
        200.0,
        0.045,
        15.0,
        0.5,
        &["medial toes: flexion"],
        &[
            P("Talus", -0.025, -0.055, -0.04),
            P("Talus", -0.03, -0.06, 0.10),
            P("FootThumb", -0.01, -0.01, 0.015),
        ],
    ),
    row(
        "flexor_hallucis_brevis",
        "flexor hallucis brevis",
        HORSMAN2007,
        150.0,
        0.03,
        15.0,
        0.5,
        &["medial toes: flexion"],
        &[
            P("Talus", -0.015, -0.06, 0.04),
            P("Talus", -0.02, -0.062, 0.105),
            P("FootThumb", 0.0, -0.012, 0.02),
        ],
    ),
];
