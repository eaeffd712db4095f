//! Shoulder girdle and glenohumeral muscles (right side). Frames: the thorax
//! `Torso` (see the neck table; ribs 1–9 laterally at lat 0.10–0.13, sternum at
//! fwd 0.11, thoracic spinous processes T1–T10 at (0, 0.22…0.05,
//! −0.06…−0.10)), the shoulder girdle `Shoulder` (clavicle and scapula; origin
//! at the sternoclavicular joint, glenohumeral centre at lat 0.1552;
//! acromion (0.165–0.17, 0.02, −0.005), coracoid (0.125, −0.01, 0.035),
//! scapular spine (0.045–0.13, 0–0.015, −0.05…−0.10), superior angle (0.05,
//! 0.03, −0.09), inferior angle (0.065–0.075, −0.125, −0.085), medial border
//! at lat 0.045–0.05, fwd −0.10) and the humerus `Arm` (origin at the
//! glenohumeral centre; greater tubercle (0.025, 0–0.02, −0.012…0.01), lesser
//! tubercle (0.008, 0, 0.022), intertubercular groove lips (0–0.015, −0.05,
//! 0.01–0.02), deltoid tuberosity (0.02, −0.13, 0)). The deltoid runs over via
//! points on the humeral head; the rotator cuff over points on the head's
//! posterior, anterior and superior faces.
//!
//! Parameters: girdle muscles from Garner & Pandy 2001 (rounded);
//! glenohumeral muscles from Holzbaur et al. 2005 (deltoid anterior and
//! posterior, infraspinatus, subscapularis and pectoralis major sternal split
//! in two, force divided). Type I fraction of the deltoid 0.57 (Johnson et al. 1973).

use super::{GARNER2001, HOLZBAUR2005, P, Row, row};

pub(super) const ROWS: &[Row] = &[
    row("trapezius_upper", "trapezius", GARNER2001, 150.0, 0.12, 0.0, 0.5, &["shoulder girdle: elevation"],
        &[P("Head", 0.02, 0.04, -0.075), P("Shoulder", 0.135, 0.02, 0.0)]),
    row("trapezius_middle", "trapezius", GARNER2001, 250.0, 0.10, 0.0, 0.5, &["shoulder girdle: retraction"],
        &[P("Torso", 0.0, 0.19, -0.07), P("Shoulder", 0.13, 0.015, -0.05)]),
    row("trapezius_lower", "trapezius", GARNER2001, 200.0, 0.12, 0.0, 0.5, &["shoulder girdle: depression", "shoulder girdle: retraction"],
        &[P("Torso", 0.0, 0.08, -0.095), P("Shoulder", 0.06, 0.0, -0.10)]),
    row("rhomboid_major", "rhomboid major", GARNER2001, 200.0, 0.10, 0.0, 0.5, &["shoulder girdle: retraction"],
        &[P("Torso", 0.0, 0.16, -0.08), P("Shoulder", 0.05, -0.07, -0.10)]),
    row("rhomboid_minor", "rhomboid minor", GARNER2001, 100.0, 0.08, 0.0, 0.5, &["shoulder girdle: retraction"],
        &[P("Torso", 0.0, 0.22, -0.065), P("Shoulder", 0.045, 0.0, -0.10)]),
    row("levator_scapulae", "levator scapulae", GARNER2001, 170.0, 0.12, 0.0, 0.5, &["shoulder girdle: elevation"],
        &[P("Neck", 0.035, 0.04, 0.0), P("Shoulder", 0.05, 0.03, -0.09)]),
    row("serratus_anterior_1", "serratus anterior", GARNER2001, 200.0, 0.10, 0.0, 0.5, &["shoulder girdle: protraction"],
        &[P("Torso", 0.10, 0.18, 0.03), P("Shoulder", 0.055, 0.02, -0.085)]),
    row("serratus_anterior_2", "serratus anterior", GARNER2001, 200.0, 0.12, 0.0, 0.5, &["shoulder girdle: protraction"],
        &[P("Torso", 0.13, 0.12, 0.03), P("Shoulder", 0.05, -0.06, -0.09)]),
    row("serratus_anterior_3", "serratus anterior", GARNER2001, 200.0, 0.14, 0.0, 0.5, &["shoulder girdle: protraction"],
        &[P("Torso", 0.13, 0.05, 0.02), P("Shoulder", 0.065, -0.12, -0.085)]),
    row("pectoralis_minor", "pectoralis minor", GARNER2001, 200.0, 0.12, 0.0, 0.5, &["shoulder girdle: depression", "shoulder girdle: protraction"],
        &[P("Torso", 0.07, 0.15, 0.10), P("Shoulder", 0.125, -0.01, 0.035)]),
    row("subclavius", "subclavius", GARNER2001, 80.0, 0.05, 0.0, 0.5, &["shoulder girdle: depression"],
        &[P("Torso", 0.05, 0.20, 0.04), P("Shoulder", 0.09, -0.002, 0.02)]),
    row("deltoid_anterior_1", "deltoid anterior", HOLZBAUR2005, 571.3, 0.0976, 22.0, 0.57, &["shoulder: flexion [-63, 86]"],
        &[P("Shoulder", 0.13, 0.015, 0.03), P("Arm", 0.02, -0.03, 0.035), P("Arm", 0.02, -0.13, 0.005)]),
    row("deltoid_anterior_2", "deltoid anterior", HOLZBAUR2005, 571.3, 0.0976, 22.0, 0.57, &["shoulder: flexion [-83, 86]"],
        &[P("Shoulder", 0.145, 0.018, 0.02), P("Arm", 0.027, -0.03, 0.03), P("Arm", 0.022, -0.13, 0.005)]),
    row("deltoid_middle", "deltoid middle", HOLZBAUR2005, 1142.6, 0.1078, 15.0, 0.57, &["shoulder: abduction [-88, 17]"],
        &[P("Shoulder", 0.17, 0.02, -0.005), P("Arm", 0.04, -0.03, 0.0), P("Arm", 0.022, -0.13, 0.0)]),
    row("deltoid_posterior_1", "deltoid posterior", HOLZBAUR2005, 130.0, 0.1367, 18.0, 0.57, &["shoulder: extension [-109, 66]", "shoulder: external rotation [-56, 86]"],
        &[P("Shoulder", 0.13, 0.015, -0.05), P("Arm", 0.02, -0.04, -0.032), P("Arm", 0.018, -0.13, -0.003)]),
    row("deltoid_posterior_2", "deltoid posterior", HOLZBAUR2005, 130.0, 0.1367, 18.0, 0.57, &["shoulder: extension [-115, 60]", "shoulder: external rotation [-55, 86]"],
        &[P("Shoulder", 0.11, 0.01, -0.07), P("Arm", 0.015, -0.045, -0.032), P("Arm", 0.016, -0.13, -0.004)]),
    row("supraspinatus", "supraspinatus", HOLZBAUR2005, 487.8, 0.0682, 7.0, 0.5, &["shoulder: abduction [-44, 17]"],
        &[P("Shoulder", 0.08, 0.02, -0.085), P("Shoulder", 0.155, 0.03, -0.005), P("Arm", 0.02, 0.02, 0.005)]),
    row("infraspinatus_1", "infraspinatus", HOLZBAUR2005, 605.4, 0.0755, 18.5, 0.5, &["shoulder: external rotation [-50, 86]"],
        &[P("Shoulder", 0.10, -0.05, -0.095), P("Arm", 0.012, -0.01, -0.03), P("Arm", 0.025, 0.0, -0.012)]),
    row("infraspinatus_2", "infraspinatus", HOLZBAUR2005, 605.4, 0.0755, 18.5, 0.5, &["shoulder: external rotation [-53, 86]"],
        &[P("Shoulder", 0.09, -0.08, -0.09), P("Arm", 0.01, -0.02, -0.03), P("Arm", 0.025, -0.008, -0.013)]),
    row("teres_minor", "teres minor", HOLZBAUR2005, 354.3, 0.0741, 24.0, 0.5, &["shoulder: external rotation [-45, 86]"],
        &[P("Shoulder", 0.12, -0.07, -0.075), P("Arm", 0.012, -0.025, -0.03), P("Arm", 0.025, -0.015, -0.015)]),
    row("teres_major", "teres major", HOLZBAUR2005, 425.4, 0.1624, 16.0, 0.5, &["shoulder: extension [-115, 43]", "shoulder: adduction", "shoulder: internal rotation [-41, 86]"],
        &[P("Shoulder", 0.075, -0.125, -0.085), P("Arm", 0.0, -0.05, 0.01)]),
    row("subscapularis_1", "subscapularis", HOLZBAUR2005, 688.9, 0.0873, 20.0, 0.5, &["shoulder: internal rotation [-42, 86]"],
        &[P("Shoulder", 0.09, -0.04, -0.075), P("Arm", -0.002, -0.01, 0.032), P("Arm", 0.008, 0.0, 0.022)]),
    row("subscapularis_2", "subscapularis", HOLZBAUR2005, 688.9, 0.0873, 20.0, 0.5, &["shoulder: internal rotation [-45, 86]"],
        &[P("Shoulder", 0.085, -0.08, -0.075), P("Arm", -0.002, -0.02, 0.03), P("Arm", 0.008, -0.008, 0.022)]),
    row("pectoralis_major_clavicular", "pectoralis major", HOLZBAUR2005, 364.4, 0.1442, 17.0, 0.5, &["shoulder: flexion [-88, 86]", "shoulder: adduction [-71, 17]", "shoulder: internal rotation [-60, 86]"],
        &[P("Shoulder", 0.06, 0.005, 0.015), P("Arm", 0.015, -0.06, 0.02)]),
    row("pectoralis_major_sternal_1", "pectoralis major", HOLZBAUR2005, 453.0, 0.1385, 26.0, 0.5, &["shoulder: adduction [-94, 17]", "shoulder: internal rotation [-80, 86]"],
        &[P("Torso", 0.015, 0.14, 0.11), P("Arm", 0.015, -0.055, 0.02)]),
    row("pectoralis_major_sternal_2", "pectoralis major", HOLZBAUR2005, 453.0, 0.1815, 25.0, 0.5, &["shoulder: adduction [-111, 17]", "shoulder: internal rotation [-82, 86]"],
        &[P("Torso", 0.03, 0.08, 0.105), P("Arm", 0.015, -0.05, 0.02)]),
    row("latissimus_dorsi_1", "latissimus dorsi", HOLZBAUR2005, 389.1, 0.2543, 25.0, 0.5, &["shoulder: extension [-115, 43]", "shoulder: adduction", "shoulder: internal rotation [-28, 86]"],
        &[P("Torso", 0.0, 0.05, -0.10), P("Torso", 0.13, 0.10, -0.07), P("Arm", 0.0, -0.05, 0.005)]),
    row("latissimus_dorsi_2", "latissimus dorsi", HOLZBAUR2005, 389.1, 0.2324, 19.0, 0.5, &["shoulder: extension [-115, 31]", "shoulder: adduction [-143, 13]", "shoulder: internal rotation [-26, 86]"],
        &[P("Spine", 0.02, 0.08, -0.08), P("Torso", 0.14, 0.06, -0.06), P("Arm", 0.0, -0.055, 0.005)]),
    row("latissimus_dorsi_3", "latissimus dorsi", HOLZBAUR2005, 281.7, 0.2789, 21.0, 0.5, &["shoulder: adduction [-143, 9]"],
        &[P("Pelvis", 0.08, 0.055, -0.06), P("Torso", 0.15, 0.02, -0.04), P("Arm", 0.002, -0.06, 0.005)]),
    row("coracobrachialis", "coracobrachialis", HOLZBAUR2005, 242.5, 0.0932, 0.0, 0.5, &["shoulder: flexion [-70, 86]", "shoulder: adduction [-110, 17]"],
        &[P("Shoulder", 0.125, -0.01, 0.035), P("Arm", -0.01, -0.15, 0.005)]),
];
