//! Elbow and wrist muscles (right side). Frames: the humerus `Arm` (origin
//! at the glenohumeral centre, elbow centre at (0, −0.3171, 0); epicondyles
//! at lat ±0.035–0.04, up −0.30…−0.31), the forearm `ForeArm` (origin at the
//! elbow centre, wrist at (0, −0.2446, 0); held mid-prone: the radius and
//! thumb forward, the ulna behind; radial tuberosity (0.005, −0.035, 0.02),
//! ulnar tuberosity (0, −0.03, 0.012), olecranon (0, 0.022, −0.016)) and the
//! `Hand` (origin at the wrist; palm facing medially (lat < 0), thumb forward).
//! The elbow flexors have no via point on the humerus, so that the line from
//! the proximal origin stays in front of the elbow axis to full flexion.
//!
//! Forearm rotation is lumped into the wrist's ball joint: pronator teres
//! (which inserts on the forearm segment) acts at the elbow only.
//!
//! Parameters: Holzbaur et al. 2005 (brachialis split in two; the finger
//! flexors and extensor lumped over the four fingers).

use super::{HOLZBAUR2005, P, Row, row};

pub(super) const ROWS: &[Row] = &[
    row("biceps_brachii_long", "biceps brachii", HOLZBAUR2005, 624.3, 0.1157, 0.0, 0.5, &["elbow: flexion"],
        &[P("Shoulder", 0.145, 0.015, 0.0), P("Arm", 0.012, 0.0, 0.028), P("ForeArm", 0.005, -0.035, 0.02)]),
    row("biceps_brachii_short", "biceps brachii", HOLZBAUR2005, 435.6, 0.1321, 0.0, 0.5, &["elbow: flexion", "shoulder: flexion [-55, 86]"],
        &[P("Shoulder", 0.125, -0.01, 0.035), P("Arm", -0.005, -0.10, 0.03), P("ForeArm", 0.003, -0.035, 0.02)]),
    row("brachialis_1", "brachialis", HOLZBAUR2005, 493.7, 0.0858, 0.0, 0.5, &["elbow: flexion"],
        &[P("Arm", 0.0, -0.19, 0.015), P("ForeArm", 0.0, -0.03, 0.012)]),
    row("brachialis_2", "brachialis", HOLZBAUR2005, 493.7, 0.0858, 0.0, 0.5, &["elbow: flexion"],
        &[P("Arm", 0.005, -0.22, 0.018), P("ForeArm", -0.002, -0.032, 0.012)]),
    row("brachioradialis", "brachioradialis", HOLZBAUR2005, 261.3, 0.1726, 0.0, 0.5, &["elbow: flexion"],
        &[P("Arm", 0.03, -0.25, 0.005), P("ForeArm", 0.0, -0.23, 0.025)]),
    row("triceps_long", "triceps brachii", HOLZBAUR2005, 798.5, 0.134, 12.0, 0.4, &["elbow: extension"],
        &[P("Shoulder", 0.14, -0.03, -0.01), P("ForeArm", 0.0, 0.022, -0.016)]),
    row("triceps_lateral", "triceps brachii", HOLZBAUR2005, 624.3, 0.1138, 9.0, 0.4, &["elbow: extension"],
        &[P("Arm", 0.015, -0.08, -0.02), P("ForeArm", 0.005, 0.022, -0.016)]),
    row("triceps_medial", "triceps brachii", HOLZBAUR2005, 624.3, 0.1138, 9.0, 0.4, &["elbow: extension"],
        &[P("Arm", -0.005, -0.18, -0.02), P("ForeArm", -0.005, 0.022, -0.016)]),
    row("pronator_teres", "pronator teres", HOLZBAUR2005, 566.2, 0.0492, 10.0, 0.5, &["elbow: flexion"],
        &[P("Arm", -0.04, -0.295, 0.008), P("ForeArm", 0.01, -0.12, 0.02)]),
    row("flexor_carpi_radialis", "flexor carpi radialis", HOLZBAUR2005, 74.0, 0.0628, 3.0, 0.5, &["wrist: flexion", "wrist: radial deviation"],
        &[P("Arm", -0.04, -0.305, 0.005), P("ForeArm", -0.01, -0.22, 0.015), P("Hand", -0.01, -0.03, 0.015)]),
    row("flexor_carpi_ulnaris", "flexor carpi ulnaris", HOLZBAUR2005, 128.9, 0.0509, 12.0, 0.5, &["wrist: flexion", "wrist: ulnar deviation"],
        &[P("Arm", -0.04, -0.31, -0.005), P("ForeArm", -0.01, -0.22, -0.015), P("Hand", -0.012, -0.015, -0.015)]),
    row("palmaris_longus", "palmaris longus", HOLZBAUR2005, 26.7, 0.0638, 4.0, 0.5, &["wrist: flexion"],
        &[P("Arm", -0.04, -0.308, 0.0), P("ForeArm", -0.014, -0.22, 0.0), P("Hand", -0.015, -0.04, 0.0)]),
    row("extensor_carpi_radialis_longus", "extensor carpi radialis longus", HOLZBAUR2005, 304.9, 0.081, 0.0, 0.5, &["wrist: extension", "wrist: radial deviation"],
        &[P("Arm", 0.035, -0.28, 0.005), P("ForeArm", 0.01, -0.22, 0.015), P("Hand", 0.01, -0.03, 0.015)]),
    row("extensor_carpi_radialis_brevis", "extensor carpi radialis brevis", HOLZBAUR2005, 100.5, 0.0585, 9.0, 0.5, &["wrist: extension", "wrist: radial deviation [-46, 35]"],
        &[P("Arm", 0.035, -0.31, 0.0), P("ForeArm", 0.01, -0.22, 0.01), P("Hand", 0.01, -0.03, 0.008)]),
    row("extensor_carpi_ulnaris", "extensor carpi ulnaris", HOLZBAUR2005, 93.2, 0.0622, 4.0, 0.5, &["wrist: extension", "wrist: ulnar deviation"],
        &[P("Arm", 0.035, -0.312, -0.005), P("ForeArm", 0.01, -0.22, -0.015), P("Hand", 0.008, -0.02, -0.018)]),
    row("flexor_digitorum_superficialis", "flexor digitorum superficialis", HOLZBAUR2005, 400.0, 0.07, 5.0, 0.5, &["wrist: flexion"],
        &[P("Arm", -0.04, -0.306, 0.002), P("ForeArm", -0.012, -0.22, 0.0), P("Hand", -0.012, -0.02, 0.0), P("Hand", -0.02, -0.12, 0.0)]),
    row("flexor_digitorum_profundus", "flexor digitorum profundus", HOLZBAUR2005, 500.0, 0.075, 7.0, 0.5, &["wrist: flexion"],
        &[P("ForeArm", -0.01, -0.04, -0.01), P("ForeArm", -0.011, -0.22, -0.002), P("Hand", -0.011, -0.02, -0.002), P("Hand", -0.02, -0.125, 0.0)]),
    row("extensor_digitorum", "extensor digitorum", HOLZBAUR2005, 120.0, 0.07, 3.0, 0.5, &["wrist: extension"],
        &[P("Arm", 0.035, -0.311, 0.0), P("ForeArm", 0.012, -0.22, 0.0), P("Hand", 0.015, -0.02, 0.0), P("Hand", 0.012, -0.12, 0.0)]),
    row("abductor_pollicis_longus", "abductor pollicis longus", HOLZBAUR2005, 59.5, 0.0686, 7.5, 0.5, &["wrist: radial deviation"],
        &[P("ForeArm", 0.005, -0.12, 0.0), P("ForeArm", 0.0, -0.225, 0.022), P("Hand", 0.0, -0.02, 0.03)]),
    row("extensor_pollicis_longus", "extensor pollicis longus", HOLZBAUR2005, 39.5, 0.054, 6.0, 0.5, &["wrist: extension"],
        &[P("ForeArm", 0.01, -0.13, -0.005), P("ForeArm", 0.012, -0.225, 0.01), P("Hand", 0.005, -0.05, 0.035)]),
    row("flexor_pollicis_longus", "flexor pollicis longus", HOLZBAUR2005, 77.2, 0.0459, 7.0, 0.5, &["wrist: flexion"],
        &[P("ForeArm", -0.005, -0.12, 0.01), P("ForeArm", -0.012, -0.225, 0.008), P("Hand", -0.01, -0.06, 0.035)]),
];
