//! Trunk muscles (right side): abdominals, erector spinae, multifidus,
//! quadratus lumborum. Frames: the pelvis (see the hip table; the lumbar
//! joint is at (0, 0.0675, −0.0169) in it), the lumbar segment `Spine`
//! (origin at the lumbosacral joint, L1 at up 0.16, front of the abdomen at
//! fwd ≈ 0.095, back at −0.093) and the thorax `Torso` (origin at the
//! thoracolumbar joint, 12th rib level at up ≈ 0, sternum at fwd ≈ 0.11,
//! thoracic spinous processes at fwd −0.06…−0.10). Vertebral bodies lie on the
//! joint line (lat 0, fwd 0); the extensors sit 4–7 cm behind it and the
//! rectus abdominis 9–11 cm in front, via points on the lumbar segment keeping
//! those lever arms as the trunk bends.
//!
//! Parameters: erector spinae from Anderson & Pandy 1999 (2500 N per side,
//! divided among iliocostalis, longissimus and spinalis lines); obliques from
//! Anderson & Pandy 1999 (900 N each, three lines); rectus abdominis,
//! multifidus and quadratus lumborum from Christophy et al. 2012 (fascicles
//! lumped). Type I fractions: Johnson et al. 1973 (erector spinae 0.58,
//! rectus abdominis 0.46).

use super::{ANDERSON1999, CHRISTOPHY2012, P, Row, row};

pub(super) const ROWS: &[Row] = &[
    row("rectus_abdominis_1", "rectus abdominis", CHRISTOPHY2012, 250.0, 0.30, 0.0, 0.46, &["lumbar: flexion", "thoracic: flexion"],
        &[P("Pelvis", 0.025, -0.07, 0.06), P("Spine", 0.03, 0.06, 0.10), P("Torso", 0.05, 0.06, 0.11)]),
    row("rectus_abdominis_2", "rectus abdominis", CHRISTOPHY2012, 250.0, 0.30, 0.0, 0.46, &["lumbar: flexion", "thoracic: flexion"],
        &[P("Pelvis", 0.035, -0.065, 0.06), P("Spine", 0.05, 0.07, 0.095), P("Torso", 0.08, 0.04, 0.105)]),
    row("external_oblique_1", "external oblique", ANDERSON1999, 300.0, 0.12, 0.0, 0.58, &["lumbar: lateral bending"],
        &[P("Torso", 0.145, 0.06, 0.0), P("Pelvis", 0.135, 0.055, 0.0)]),
    row("external_oblique_2", "external oblique", ANDERSON1999, 300.0, 0.12, 0.0, 0.58, &["lumbar: flexion", "lumbar: lateral bending", "lumbar: contralateral rotation"],
        &[P("Torso", 0.14, 0.10, 0.05), P("Spine", 0.09, 0.07, 0.09), P("Pelvis", 0.03, -0.06, 0.065)]),
    row("external_oblique_3", "external oblique", ANDERSON1999, 300.0, 0.12, 0.0, 0.58, &["lumbar: flexion", "lumbar: contralateral rotation [-23, 10]"],
        &[P("Torso", 0.12, 0.14, 0.085), P("Spine", 0.05, 0.10, 0.10), P("Pelvis", 0.02, -0.055, 0.065)]),
    row("internal_oblique_1", "internal oblique", ANDERSON1999, 300.0, 0.10, 0.0, 0.5, &["lumbar: lateral bending"],
        &[P("Pelvis", 0.14, 0.055, -0.01), P("Torso", 0.13, 0.02, 0.0)]),
    row("internal_oblique_2", "internal oblique", ANDERSON1999, 300.0, 0.10, 0.0, 0.5, &["lumbar: flexion", "lumbar: lateral bending", "lumbar: ipsilateral rotation"],
        &[P("Pelvis", 0.135, 0.05, 0.03), P("Spine", 0.07, 0.10, 0.09), P("Torso", 0.08, 0.02, 0.10)]),
    row("internal_oblique_3", "internal oblique", ANDERSON1999, 300.0, 0.10, 0.0, 0.5, &["lumbar: flexion", "lumbar: ipsilateral rotation"],
        &[P("Pelvis", 0.12, 0.03, 0.055), P("Spine", 0.04, 0.09, 0.10), P("Torso", 0.05, 0.04, 0.11)]),
    row("iliocostalis_lumborum_1", "iliocostalis lumborum", ANDERSON1999, 450.0, 0.12, 0.0, 0.58, &["lumbar: extension", "lumbar: lateral bending"],
        &[P("Pelvis", 0.07, 0.05, -0.075), P("Spine", 0.055, 0.08, -0.075), P("Torso", 0.065, 0.06, -0.10)]),
    row("iliocostalis_lumborum_2", "iliocostalis lumborum", ANDERSON1999, 450.0, 0.12, 0.0, 0.58, &["lumbar: extension", "lumbar: lateral bending"],
        &[P("Pelvis", 0.08, 0.055, -0.07), P("Spine", 0.065, 0.07, -0.07), P("Torso", 0.08, 0.02, -0.09)]),
    row("longissimus_thoracis_1", "longissimus thoracis", ANDERSON1999, 450.0, 0.12, 0.0, 0.58, &["lumbar: extension", "thoracic: extension"],
        &[P("Pelvis", 0.03, 0.02, -0.085), P("Spine", 0.035, 0.08, -0.065), P("Torso", 0.03, 0.12, -0.075)]),
    row("longissimus_thoracis_2", "longissimus thoracis", ANDERSON1999, 450.0, 0.12, 0.0, 0.58, &["lumbar: extension", "thoracic: extension"],
        &[P("Pelvis", 0.04, 0.03, -0.085), P("Spine", 0.04, 0.10, -0.065), P("Torso", 0.035, 0.18, -0.07)]),
    row("longissimus_lumborum", "longissimus lumborum", ANDERSON1999, 400.0, 0.12, 0.0, 0.58, &["lumbar: extension"],
        &[P("Pelvis", 0.045, 0.04, -0.08), P("Spine", 0.03, 0.09, -0.04)]),
    row("spinalis_thoracis", "spinalis thoracis", ANDERSON1999, 300.0, 0.12, 0.0, 0.58, &["thoracic: extension"],
        &[P("Spine", 0.01, 0.12, -0.07), P("Torso", 0.01, 0.15, -0.075)]),
    row("multifidus_1", "multifidus", CHRISTOPHY2012, 200.0, 0.06, 0.0, 0.58, &["lumbar: extension"],
        &[P("Pelvis", 0.02, 0.0, -0.08), P("Spine", 0.005, 0.06, -0.06)]),
    row("multifidus_2", "multifidus", CHRISTOPHY2012, 200.0, 0.08, 0.0, 0.58, &["lumbar: extension"],
        &[P("Pelvis", 0.04, 0.02, -0.085), P("Spine", 0.008, 0.13, -0.06)]),
    row("multifidus_3", "multifidus", CHRISTOPHY2012, 200.0, 0.06, 0.0, 0.58, &["thoracic: extension"],
        &[P("Spine", 0.02, 0.12, -0.045), P("Torso", 0.005, 0.05, -0.065)]),
    row("quadratus_lumborum_1", "quadratus lumborum", CHRISTOPHY2012, 150.0, 0.08, 0.0, 0.5, &["lumbar: lateral bending"],
        &[P("Pelvis", 0.075, 0.055, -0.04), P("Spine", 0.045, 0.10, -0.02)]),
    row("quadratus_lumborum_2", "quadratus lumborum", CHRISTOPHY2012, 150.0, 0.10, 0.0, 0.5, &["lumbar: lateral bending", "thoracic: lateral bending"],
        &[P("Pelvis", 0.08, 0.055, -0.035), P("Torso", 0.065, 0.005, -0.04)]),
];
