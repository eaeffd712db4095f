//! Hip muscles (right side). Pelvis points are in the pelvis link frame, whose
//! origin lies midway between the hip centres and 5.06 cm above them; the
//! right hip centre is at (lat 0.0877, up −0.0506, fwd 0). Pelvic landmarks
//! used: ASIS (0.115, 0.015, 0.065), AIIS (0.10, −0.015, 0.055), iliac crest
//! (0.09–0.135, 0.045–0.055), PSIS (0.045, 0.02, −0.085), sacrum and coccyx
//! (0.01–0.03, −0.02…−0.075, −0.09), ischial tuberosity (0.065, −0.115,
//! −0.045), pubic crest (0.025, −0.075, 0.055), pelvic brim over the hip
//! (0.08, −0.035, 0.05). Femur points: origin at the hip centre; greater
//! trochanter (0.06, 0, −0.01), lesser trochanter (0.02, −0.065, −0.015),
//! gluteal tuberosity (0.045, −0.09…−0.13, −0.02), linea aspera (0.02–0.035,
//! −0.1…−0.28, −0.025), adductor tubercle (−0.03, −0.37, −0.01).
//!
//! Forces, fibre lengths and pennation: OpenSim's gait2392 model as distributed ([`GAIT2392`]); the
//! three gluteus maximus lines are each split in two (force halved); iliacus
//! and psoas are split in two; adductor magnus's third line is split into its
//! ischial and ischiocondylar parts; gemelli are Delp's `gem` split in two.
//! Obturators are from Horsman et al. 2007. Type I fractions: Johnson et al.
//! 1973 (gluteus maximus 0.52; 0.5 where not reported).
//! Psoas and iliacus wrap over the pelvic brim (a pelvis via point) and the
//! front of the femoral head (a femur via point); gluteus maximus runs over
//! via points behind the ischium / greater trochanter.

use super::{GAIT2392, HORSMAN2007, P, Row, row};

pub(super) const ROWS: &[Row] = &[
    row("gluteus_maximus_1", "gluteus maximus", GAIT2392, 286.5, 0.142, 5.0, 0.52, &["hip: extension [-103, 34]", "hip: abduction [-38, 29]", "hip: external rotation"],
        &[P("Pelvis", 0.11, 0.055, -0.055), P("Pelvis", 0.13, -0.06, -0.07), P("Femur", 0.065, -0.085, -0.015)]),
    row("gluteus_maximus_2", "gluteus maximus", GAIT2392, 286.5, 0.142, 5.0, 0.52, &["hip: extension [-103, 34]", "hip: abduction [-31, 29]", "hip: external rotation"],
        &[P("Pelvis", 0.08, 0.05, -0.075), P("Pelvis", 0.12, -0.065, -0.075), P("Femur", 0.06, -0.095, -0.015)]),
    row("gluteus_maximus_3", "gluteus maximus", GAIT2392, 409.5, 0.147, 0.0, 0.52, &["hip: extension", "hip: external rotation"],
        &[P("Pelvis", 0.045, 0.02, -0.09), P("Pelvis", 0.105, -0.075, -0.08), P("Femur", 0.05, -0.10, -0.02)]),
    row("gluteus_maximus_4", "gluteus maximus", GAIT2392, 409.5, 0.147, 0.0, 0.52, &["hip: extension", "hip: external rotation"],
        &[P("Pelvis", 0.03, -0.02, -0.095), P("Pelvis", 0.09, -0.085, -0.08), P("Femur", 0.045, -0.11, -0.02)]),
    row("gluteus_maximus_5", "gluteus maximus", GAIT2392, 276.0, 0.144, 5.0, 0.52, &["hip: extension", "hip: adduction", "hip: external rotation"],
        &[P("Pelvis", 0.02, -0.05, -0.09), P("Pelvis", 0.075, -0.10, -0.075), P("Femur", 0.04, -0.12, -0.02)]),
    row("gluteus_maximus_6", "gluteus maximus", GAIT2392, 276.0, 0.144, 5.0, 0.52, &["hip: extension", "hip: adduction", "hip: external rotation"],
        &[P("Pelvis", 0.01, -0.075, -0.08), P("Pelvis", 0.065, -0.115, -0.07), P("Femur", 0.04, -0.13, -0.02)]),
    row("gluteus_medius_1", "gluteus medius", GAIT2392, 819.0, 0.0535, 8.0, 0.5, &["hip: abduction", "hip: internal rotation [-46, 23]"],
        &[P("Pelvis", 0.135, 0.045, 0.03), P("Femur", 0.065, -0.005, 0.01)]),
    row("gluteus_medius_2", "gluteus medius", GAIT2392, 573.0, 0.0845, 0.0, 0.5, &["hip: abduction"],
        &[P("Pelvis", 0.14, 0.06, -0.01), P("Femur", 0.065, -0.005, -0.005)]),
    row("gluteus_medius_3", "gluteus medius", GAIT2392, 653.0, 0.0646, 19.0, 0.5, &["hip: abduction", "hip: extension [-103, 34]", "hip: external rotation"],
        &[P("Pelvis", 0.11, 0.05, -0.06), P("Femur", 0.06, -0.005, -0.02)]),
    row("gluteus_minimus_1", "gluteus minimus", GAIT2392, 270.0, 0.068, 10.0, 0.5, &["hip: abduction", "hip: internal rotation [-46, 19]"],
        &[P("Pelvis", 0.13, 0.01, 0.035), P("Femur", 0.06, -0.01, 0.02)]),
    row("gluteus_minimus_2", "gluteus minimus", GAIT2392, 285.0, 0.056, 0.0, 0.5, &["hip: abduction"],
        &[P("Pelvis", 0.135, 0.02, 0.0), P("Femur", 0.06, -0.005, 0.01)]),
    row("gluteus_minimus_3", "gluteus minimus", GAIT2392, 323.0, 0.038, 1.0, 0.5, &["hip: abduction"],
        &[P("Pelvis", 0.125, 0.015, -0.035), P("Femur", 0.06, -0.005, 0.0)]),
    row("iliacus_1", "iliacus", GAIT2392, 536.5, 0.100, 7.0, 0.5, &["hip: flexion"],
        &[P("Pelvis", 0.095, 0.035, 0.015), P("Pelvis", 0.085, -0.03, 0.055), P("Femur", 0.02, -0.07, -0.012)]),
    row("iliacus_2", "iliacus", GAIT2392, 536.5, 0.100, 7.0, 0.5, &["hip: flexion"],
        &[P("Pelvis", 0.12, 0.045, -0.005), P("Pelvis", 0.09, -0.03, 0.05), P("Femur", 0.022, -0.068, -0.012)]),
    row("psoas_1", "psoas major", GAIT2392, 556.5, 0.100, 8.0, 0.5, &["hip: flexion"],
        &[P("Spine", 0.03, 0.10, 0.0), P("Pelvis", 0.08, -0.035, 0.05), P("Femur", 0.02, -0.065, -0.015)]),
    row("psoas_2", "psoas major", GAIT2392, 556.5, 0.100, 8.0, 0.5, &["hip: flexion"],
        &[P("Spine", 0.035, 0.02, 0.01), P("Pelvis", 0.078, -0.035, 0.048), P("Femur", 0.02, -0.067, -0.015)]),
    row("tensor_fasciae_latae", "tensor fasciae latae", GAIT2392, 233.0, 0.095, 3.0, 0.5, &["hip: flexion", "hip: abduction", "hip: internal rotation [-46, 38]"],
        &[P("Pelvis", 0.125, 0.02, 0.055), P("Femur", 0.075, -0.06, 0.02), P("Tibia", 0.04, -0.03, 0.02)]),
    row("sartorius", "sartorius", GAIT2392, 156.0, 0.520, 0.0, 0.5, &["hip: flexion", "knee: flexion"],
        &[P("Pelvis", 0.115, 0.015, 0.065), P("Femur", -0.04, -0.36, -0.01), P("Tibia", -0.04, -0.04, -0.015), P("Tibia", -0.025, -0.085, 0.025)]),
    row("adductor_longus_1", "adductor longus", GAIT2392, 313.5, 0.138, 6.0, 0.5, &["hip: adduction"],
        &[P("Pelvis", 0.025, -0.075, 0.055), P("Femur", 0.03, -0.18, -0.015)]),
    row("adductor_longus_2", "adductor longus", GAIT2392, 313.5, 0.138, 6.0, 0.5, &["hip: adduction"],
        &[P("Pelvis", 0.03, -0.08, 0.05), P("Femur", 0.025, -0.24, -0.02)]),
    row("adductor_brevis_1", "adductor brevis", GAIT2392, 214.5, 0.133, 0.0, 0.5, &["hip: adduction"],
        &[P("Pelvis", 0.035, -0.095, 0.035), P("Femur", 0.035, -0.11, -0.02)]),
    row("adductor_brevis_2", "adductor brevis", GAIT2392, 214.5, 0.133, 0.0, 0.5, &["hip: adduction"],
        &[P("Pelvis", 0.04, -0.10, 0.03), P("Femur", 0.03, -0.15, -0.02)]),
    row("adductor_magnus_1", "adductor magnus", GAIT2392, 381.0, 0.087, 5.0, 0.5, &["hip: adduction"],
        &[P("Pelvis", 0.04, -0.115, 0.02), P("Femur", 0.04, -0.10, -0.025)]),
    row("adductor_magnus_2", "adductor magnus", GAIT2392, 343.0, 0.121, 3.0, 0.5, &["hip: adduction"],
        &[P("Pelvis", 0.05, -0.125, 0.0), P("Femur", 0.03, -0.20, -0.025)]),
    row("adductor_magnus_3", "adductor magnus", GAIT2392, 244.0, 0.131, 5.0, 0.5, &["hip: adduction [-46, 25]"],
        &[P("Pelvis", 0.055, -0.125, -0.025), P("Femur", 0.02, -0.28, -0.025)]),
    row("adductor_magnus_4", "adductor magnus", GAIT2392, 244.0, 0.131, 5.0, 0.5, &["hip: adduction [-46, 17]", "hip: extension [-115, 26]"],
        &[P("Pelvis", 0.06, -0.12, -0.04), P("Femur", -0.03, -0.37, -0.01)]),
    row("gracilis", "gracilis", GAIT2392, 162.0, 0.352, 3.0, 0.5, &["hip: adduction", "knee: flexion"],
        &[P("Pelvis", 0.035, -0.11, 0.025), P("Tibia", -0.04, -0.04, -0.02), P("Tibia", -0.025, -0.08, 0.02)]),
    row("pectineus_1", "pectineus", GAIT2392, 133.0, 0.100, 0.0, 0.5, &["hip: flexion [-73, 34]", "hip: adduction"],
        &[P("Pelvis", 0.045, -0.065, 0.05), P("Femur", 0.02, -0.08, -0.005)]),
    row("pectineus_2", "pectineus", GAIT2392, 133.0, 0.100, 0.0, 0.5, &["hip: flexion [-86, 34]", "hip: adduction"],
        &[P("Pelvis", 0.06, -0.055, 0.048), P("Femur", 0.022, -0.09, -0.008)]),
    row("piriformis", "piriformis", GAIT2392, 444.0, 0.026, 10.0, 0.5, &["hip: external rotation", "hip: abduction"],
        &[P("Pelvis", 0.03, -0.02, -0.06), P("Pelvis", 0.075, -0.03, -0.065), P("Femur", 0.055, 0.005, -0.01)]),
    row("gemellus_superior", "gemellus superior", GAIT2392, 82.0, 0.024, 0.0, 0.5, &["hip: external rotation"],
        &[P("Pelvis", 0.05, -0.075, -0.05), P("Femur", 0.045, -0.01, -0.02)]),
    row("gemellus_inferior", "gemellus inferior", GAIT2392, 82.0, 0.024, 0.0, 0.5, &["hip: external rotation"],
        &[P("Pelvis", 0.06, -0.095, -0.05), P("Femur", 0.045, -0.015, -0.02)]),
    row("obturator_internus", "obturator internus", HORSMAN2007, 250.0, 0.035, 0.0, 0.5, &["hip: external rotation"],
        &[P("Pelvis", 0.04, -0.085, 0.01), P("Pelvis", 0.055, -0.08, -0.055), P("Femur", 0.045, -0.012, -0.02)]),
    row("obturator_externus", "obturator externus", HORSMAN2007, 300.0, 0.04, 0.0, 0.5, &["hip: external rotation [-46, 10]", "hip: adduction"],
        &[P("Pelvis", 0.04, -0.10, 0.015), P("Femur", 0.04, -0.02, -0.045)]),
    row("quadratus_femoris", "quadratus femoris", GAIT2392, 381.0, 0.054, 0.0, 0.5, &["hip: external rotation", "hip: adduction"],
        &[P("Pelvis", 0.075, -0.105, -0.05), P("Femur", 0.045, -0.04, -0.03)]),
];
