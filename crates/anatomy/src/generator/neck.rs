//! Neck muscles (right side). Frames: the thorax `Torso` (the cervicothoracic
//! joint at (0, 0.226, 0); manubrium (0.015, 0.20, 0.095); 1st rib
//! (0.05–0.06, 0.20, 0.01–0.03); upper thoracic spinous processes (0,
//! 0.15–0.19, −0.07…−0.08)), the cervical segment `Neck` (origin at the
//! cervicothoracic joint, atlanto-occipital joint at (0, 0.0675, 0.0169);
//! transverse processes at lat 0.025–0.04, spinous processes at fwd −0.04) and
//! the `Head` (origin at the atlanto-occipital joint; mastoid process (0.05,
//! 0.015, −0.015), superior nuchal line (0.02–0.05, 0.03–0.04, −0.06…−0.075),
//! basilar occiput (0.01, 0.005, 0.02)).
//!
//! Parameters: Vasavada, Li & Delp 1998 (rounded; their subject 1.75 m).

use super::{P, Row, VASAVADA1998, row};

pub(super) const ROWS: &[Row] = &[
    row("sternocleidomastoid_sternal", "sternocleidomastoid", VASAVADA1998, 90.0, 0.13, 0.0, 0.5, &["neck: flexion", "neck: lateral bending", "neck: contralateral rotation"],
        &[P("Torso", 0.015, 0.20, 0.095), P("Head", 0.05, 0.015, -0.015)]),
    row("sternocleidomastoid_clavicular", "sternocleidomastoid", VASAVADA1998, 70.0, 0.13, 0.0, 0.5, &["neck: flexion", "neck: lateral bending", "head: extension"],
        &[P("Torso", 0.045, 0.21, 0.045), P("Head", 0.055, 0.01, -0.015)]),
    row("splenius_capitis", "splenius capitis", VASAVADA1998, 110.0, 0.12, 0.0, 0.5, &["neck: extension", "neck: lateral bending", "neck: ipsilateral rotation [-18, 34]", "head: extension"],
        &[P("Torso", 0.0, 0.19, -0.07), P("Neck", 0.015, 0.03, -0.04), P("Head", 0.05, 0.025, -0.035)]),
    row("splenius_cervicis", "splenius cervicis", VASAVADA1998, 50.0, 0.12, 0.0, 0.5, &["neck: extension", "neck: lateral bending"],
        &[P("Torso", 0.0, 0.15, -0.08), P("Neck", 0.035, 0.05, 0.0)]),
    row("semispinalis_capitis", "semispinalis capitis", VASAVADA1998, 180.0, 0.10, 0.0, 0.5, &["neck: extension", "head: extension"],
        &[P("Torso", 0.025, 0.17, -0.05), P("Neck", 0.02, 0.03, -0.04), P("Head", 0.02, 0.03, -0.07)]),
    row("semispinalis_cervicis", "semispinalis cervicis", VASAVADA1998, 120.0, 0.08, 0.0, 0.5, &["neck: extension"],
        &[P("Torso", 0.025, 0.15, -0.05), P("Neck", 0.0, 0.055, -0.04)]),
    row("longus_colli", "longus colli", VASAVADA1998, 60.0, 0.08, 0.0, 0.5, &["neck: flexion"],
        &[P("Torso", 0.01, 0.19, 0.02), P("Neck", 0.005, 0.05, 0.02)]),
    row("longus_capitis", "longus capitis", VASAVADA1998, 50.0, 0.07, 0.0, 0.5, &["head: flexion"],
        &[P("Neck", 0.025, 0.025, 0.01), P("Head", 0.01, 0.005, 0.02)]),
    row("scalenus_anterior", "scalenus anterior", VASAVADA1998, 80.0, 0.06, 0.0, 0.5, &["neck: flexion", "neck: lateral bending"],
        &[P("Torso", 0.05, 0.20, 0.03), P("Neck", 0.03, 0.03, 0.01)]),
    row("scalenus_medius", "scalenus medius", VASAVADA1998, 90.0, 0.07, 0.0, 0.5, &["neck: lateral bending"],
        &[P("Torso", 0.06, 0.20, 0.01), P("Neck", 0.035, 0.04, 0.0)]),
    row("scalenus_posterior", "scalenus posterior", VASAVADA1998, 50.0, 0.07, 0.0, 0.5, &["neck: lateral bending"],
        &[P("Torso", 0.07, 0.19, -0.02), P("Neck", 0.035, 0.025, -0.01)]),
    row("rectus_capitis_posterior_major", "rectus capitis posterior major", VASAVADA1998, 40.0, 0.04, 0.0, 0.5, &["head: extension [-28, 34]"],
        &[P("Neck", 0.0, 0.055, -0.04), P("Head", 0.025, 0.02, -0.06)]),
    row("obliquus_capitis_superior", "obliquus capitis superior", VASAVADA1998, 30.0, 0.03, 0.0, 0.5, &["head: extension", "head: lateral bending"],
        &[P("Neck", 0.04, 0.06, 0.0), P("Head", 0.035, 0.025, -0.055)]),
];
