//! The environment end to end: layout, determinism, termination, errors.

use csn_runtime::*;

fn torque_env(horizon: f64) -> Env {
    let cfg = EnvConfig {
        actuation: Actuation::Torques,
        horizon,
        ..Default::default()
    };
    Env::new(
        skeleton::builtin::humanoid(),
        None,
        cfg,
        Domain::gait_only(),
    )
    .unwrap()
}

/// An environment on the shipped model `a` (gait-only domain) with `cfg`.
fn shipped_env(a: &anatomy::Anatomy, cfg: EnvConfig) -> Env {
    Env::new(
        a.skeleton.clone(),
        Some(a.muscles.clone()),
        cfg,
        Domain::gait_only(),
    )
    .unwrap()
}

fn rollout(env: &mut Env, steps: usize) -> (Vec<Vec<f64>>, Vec<RewardTerms>) {
    let zero = vec![0.0; env.action_dim()];
    let mut states = vec![env.reset(Conditions::healthy(0), 0.1).unwrap()];
    let mut rewards = vec![];
    for _ in 0..steps {
        let out = env.step(&zero).unwrap();
        states.push(out.state);
        rewards.push(out.reward);
        if out.terminated.is_some() || out.truncated {
            break;
        }
    }
    (states, rewards)
}

#[test]
fn state_matches_its_layout_and_rewards_are_bounded() {
    let mut env = torque_env(10.0);
    let (states, rewards) = rollout(&mut env, 15);
    let layout = env.layout();
    let mut next = 0;
    for b in &layout.blocks {
        assert_eq!(b.offset, next, "block {} is not contiguous", b.name);
        next += b.len;
    }
    assert_eq!(layout.dim(), 3 + 1 + 15 * 23 + 3 * 50 + 8 + 10);
    for s in &states {
        assert_eq!(s.len(), layout.dim());
        assert!(s.iter().all(|x| x.is_finite()));
    }
    let gait = layout.block("gait").unwrap().offset;
    assert!(
        (states[0][gait] - 0.1).abs() < 1e-12,
        "phase enters the state"
    );
    for r in &rewards {
        for t in [r.head, r.stride, r.velocity, r.energy] {
            assert!((0.0..=1.0).contains(&t));
        }
        assert!((r.total - (r.head * r.stride * r.velocity + r.energy)).abs() < 1e-12);
    }
}

#[test]
fn same_seed_same_trajectory() {
    let (a, _) = rollout(&mut torque_env(10.0), 10);
    let (b, _) = rollout(&mut torque_env(10.0), 10);
    assert!(
        a.iter()
            .flatten()
            .zip(b.iter().flatten())
            .all(|(x, y)| x.to_bits() == y.to_bits())
    );
}

#[test]
fn horizon_truncates_and_then_step_is_refused() {
    let mut env = torque_env(0.2);
    let zero = vec![0.0; env.action_dim()];
    env.reset(Conditions::healthy(0), 0.6).unwrap();
    let mut last = None;
    for _ in 0..6 {
        last = Some(env.step(&zero).unwrap());
    }
    let last = last.unwrap();
    assert!(last.truncated && last.terminated.is_none());
    assert!(matches!(env.step(&zero), Err(EnvError::NotRunning)));
}

#[test]
fn bad_inputs_are_errors() {
    let mut env = torque_env(10.0);
    assert!(matches!(env.step(&[0.0; 3]), Err(EnvError::NotRunning)));
    let mut c = Conditions::healthy(0);
    c.cadence = 2.0;
    let e = env.reset(c, 0.0).unwrap_err().to_string();
    assert!(e.contains("gait.cadence") && e.contains('2'), "{e}");
    env.reset(Conditions::healthy(0), 0.0).unwrap();
    let e = env.step(&[0.0; 3]).unwrap_err().to_string();
    assert!(e.contains("length 3") && e.contains("51"), "{e}");
    let mut a = vec![0.0; env.action_dim()];
    a[4] = f64::NAN;
    assert!(env.step(&a).unwrap_err().to_string().contains("action[4]"));
}

/// Muscle mode on the shipped model: the exact QP drives 316 muscles.
#[test]
fn muscle_mode_drives_the_skeleton_with_bounded_activations() {
    let a = anatomy::Anatomy::shipped().unwrap();
    let n = a.muscles.len();
    let mut env = shipped_env(&a, EnvConfig::default());
    env.reset(Conditions::healthy(n), 0.1).unwrap();
    let zero = vec![0.0; env.action_dim()];
    let capacity = env.layout().block("joint_capacity").unwrap().clone();
    for _ in 0..5 {
        let out = env.step(&zero).unwrap();
        assert!(out.terminated.is_none(), "{:?}", out.terminated);
        assert!(env.activations().iter().all(|a| (0.0..=1.0).contains(a)));
        assert!(
            env.activations().iter().any(|a| *a > 1e-2),
            "muscles are used"
        );
        assert!(out.reward.energy < 1.0);
        // The joint capacity block is filled from the muscles.
        assert!(
            out.state[capacity.offset..capacity.offset + capacity.len]
                .iter()
                .any(|x| x.abs() > 0.1)
        );
    }
}

/// The coordination problems of muscle mode are recorded one in `every`,
/// the last kept one being the step's final solve.
#[test]
fn coordination_problems_are_recorded() {
    let a = anatomy::Anatomy::shipped().unwrap();
    let (n, packed) = (a.muscles.len(), a.muscles.total_related_dofs());
    let mut env = Env::new(
        a.skeleton.clone(),
        Some(a.muscles.clone()),
        EnvConfig::default(),
        Domain::gait_only(),
    )
    .unwrap();
    env.reset(Conditions::healthy(n), 0.1).unwrap();
    let zero = vec![0.0; env.action_dim()];
    env.record_coordination(Some(3));
    // Two control steps of 16 simulation steps, a QP every 2: solves 1..=16, kept 1, 4, ..., 16.
    env.step(&zero).unwrap();
    env.step(&zero).unwrap();
    let samples = env.take_coordination_samples();
    assert_eq!(samples.len(), 6);
    let n_act = env.action_dim() - 1;
    for s in &samples {
        assert_eq!(
            (
                s.jc_packed.len(),
                s.passive.len(),
                s.tau_des.len(),
                s.activations.len()
            ),
            (packed, n_act, n_act, n)
        );
    }
    assert_eq!(samples[5].activations, env.activations());
    assert!(env.take_coordination_samples().is_empty());
    env.record_coordination(None);
    env.step(&zero).unwrap();
    assert!(env.take_coordination_samples().is_empty());
}

/// Phase-based mirroring: the state seen at (mirror(q), mirror(v), φ + 0.5)
/// equals the state at (q, v, φ), apart from the foothold target, which is
/// the environment's own bookkeeping.
#[test]
fn mirrored_pose_half_a_cycle_later_gives_the_same_state() {
    let mut env = torque_env(10.0);
    env.reset(Conditions::healthy(0), 0.1).unwrap();
    let model = env.model().clone();
    let mut rng = skeleton::SplitMix64::new(5);
    let q = skeleton::random_configuration(&model, &mut rng, 0.4);
    let v = skeleton::random_vector(&mut rng, model.nv, 1.0);
    let a = env
        .set_state(
            &q,
            &v,
            PhaseClock {
                cycle: 0,
                t_hat: 0.25,
                phi: 0.2,
            },
        )
        .unwrap();
    let qm = model
        .mirror(&q, skeleton::JointVector::Configuration)
        .unwrap();
    let vm = model.mirror(&v, skeleton::JointVector::Tangent).unwrap();
    let b = env
        .set_state(
            &qm,
            &vm,
            PhaseClock {
                cycle: 0,
                t_hat: 0.75,
                phi: 0.7,
            },
        )
        .unwrap();
    let foothold = env.layout().block("gait").unwrap().offset + 5;
    let mut worst = 0.0f64;
    for k in 0..a.len() {
        if (foothold..foothold + 3).contains(&k) {
            continue;
        }
        worst = worst.max((a[k] - b[k]).abs());
    }
    assert!(worst < 1e-12, "mirrored state differs by {worst}");
    // Without mirroring the two states differ.
    assert!(
        a.iter()
            .zip(
                &env.set_state(
                    &qm,
                    &vm,
                    PhaseClock {
                        cycle: 0,
                        t_hat: 0.25,
                        phi: 0.2
                    }
                )
                .unwrap()
            )
            .any(|(x, y)| (x - y).abs() > 1e-3)
    );
}

#[test]
fn pose_optimisation_lowers_the_objective_within_the_rom() {
    use csn_runtime::initial_pose::{PoseOptimization, PoseProblem};
    let model = skeleton::builtin::humanoid();
    let reference = motion::reference_gait::reference_cycle(&model, &Default::default()).unwrap();
    let foot = model.body_index("TalusL").unwrap();
    for phase in [0.1, 0.3, 0.6] {
        let q0 = reference.pose_at(&model, phase);
        let mut p = PoseProblem::new(&model, None, foot, PoseOptimization::default());
        let (q, f0, f1) = p.solve(&q0);
        assert!(f1 < f0, "phase {phase}: objective {f0} -> {f1}");
        let mut projected = q.clone();
        p.project(&mut projected);
        assert_eq!(projected, q, "left the ROM");
        model.check_configuration(&q).unwrap();
    }
}

/// A linear policy `out = W s` with a fixed pseudo-random W.
struct Linear {
    input: usize,
    output: usize,
    w: Vec<f64>,
}

impl Network for Linear {
    fn input_dim(&self) -> usize {
        self.input
    }
    fn output_dim(&self) -> usize {
        self.output
    }
    fn forward(&mut self, s: &[f64]) -> Result<Vec<f64>, NetworkError> {
        Ok((0..self.output)
            .map(|o| {
                (0..self.input)
                    .map(|i| self.w[o * self.input + i] * s[i])
                    .sum()
            })
            .collect())
    }
}

fn linear(input: usize, output: usize, seed: u64) -> Linear {
    let mut rng = skeleton::SplitMix64::new(seed);
    Linear {
        input,
        output,
        w: (0..input * output)
            .map(|_| rng.uniform(-0.01, 0.01))
            .collect(),
    }
}

/// A one-network cascade is exactly its base network driving the environment.
#[test]
fn one_network_cascade_equals_its_base_policy() {
    let mut a = torque_env(10.0);
    let mut b = torque_env(10.0);
    let dim = a.layout().dim();
    let n_act = a.model().n_actuated();
    let mut policy = linear(dim, n_act + 1, 9);
    let mut csn = Csn::new(
        vec![Node {
            name: "base".into(),
            children: vec![],
            policy: Box::new(linear(dim, n_act + 1, 9)),
        }],
        n_act,
        Default::default(),
    )
    .unwrap();
    let mut sa = a.reset(Conditions::healthy(0), 0.1).unwrap();
    b.reset(Conditions::healthy(0), 0.1).unwrap();
    for _ in 0..8 {
        let act = policy.forward(&sa).unwrap();
        let oa = a.step(&act).unwrap();
        let (ob, decision) = b.step_csn(&mut csn, &[Domain::gait_only()]).unwrap();
        assert_eq!(decision.alpha, vec![1.0]);
        assert!(
            oa.state
                .iter()
                .zip(&ob.state)
                .all(|(x, y)| x.to_bits() == y.to_bits())
        );
        sa = oa.state;
        if oa.terminated.is_some() {
            break;
        }
    }
}

/// A network that gives NaN from its `fail_at`-th call on (a broken policy file).
struct FailsMidRun {
    inner: Linear,
    calls: usize,
    fail_at: usize,
}

impl Network for FailsMidRun {
    fn input_dim(&self) -> usize {
        self.inner.input
    }
    fn output_dim(&self) -> usize {
        self.inner.output
    }
    fn forward(&mut self, s: &[f64]) -> Result<Vec<f64>, NetworkError> {
        self.calls += 1;
        let mut out = self.inner.forward(s)?;
        if self.calls >= self.fail_at {
            out[3] = f64::NAN;
        }
        Ok(out)
    }
}

/// A policy that fails mid-run is an error of the step naming the network,
/// not a fall or an instability; no step was taken, so the episode can go on.
#[test]
fn a_policy_failing_mid_run_is_an_error_not_a_termination() {
    let mut env = torque_env(10.0);
    let dim = env.layout().dim();
    let n_act = env.model().n_actuated();
    let policy = FailsMidRun {
        inner: linear(dim, n_act + 1, 9),
        calls: 0,
        fail_at: 4,
    };
    let mut csn = Csn::new(
        vec![Node {
            name: "base".into(),
            children: vec![],
            policy: Box::new(policy),
        }],
        n_act,
        Default::default(),
    )
    .unwrap();
    env.reset(Conditions::healthy(0), 0.1).unwrap();
    for _ in 0..3 {
        let (out, _) = env.step_csn(&mut csn, &[Domain::gait_only()]).unwrap();
        assert!(out.terminated.is_none());
    }
    let Err(err) = env.step_csn(&mut csn, &[Domain::gait_only()]) else {
        panic!("the fourth decision fails")
    };
    assert!(matches!(err, EnvError::Policy(_)), "{err:?}");
    assert!(
        err.to_string().contains("CSN node 'base'") && err.to_string().contains("non-finite"),
        "{err}"
    );
    let before = env.time();
    assert!(env.step(&vec![0.0; env.action_dim()]).is_ok() && env.time() > before);
}

/// Body-proportion conditions rescale and retarget the model at reset.
#[test]
fn body_conditions_rescale_the_model() {
    let a = anatomy::Anatomy::shipped().unwrap();
    let n = a.muscles.len();
    let cfg = EnvConfig {
        actuation: Actuation::Torques,
        pose_optimization: None,
        ..Default::default()
    };
    let mut env = Env::with_anatomy(a, cfg.clone(), Domain::body_and_gait()).unwrap();
    let com_height = |env: &mut Env, c: Conditions| {
        let s = env.reset(c, 0.1).unwrap();
        let body = env.layout().block("body").unwrap().clone();
        (
            s[env.layout().block("com_height").unwrap().offset],
            s[body.offset..body.offset + body.len].to_vec(),
        )
    };
    let (h0, b0) = com_height(&mut env, Conditions::healthy(n));
    assert!(b0.iter().all(|x| *x == 1.0));
    let mut tall = Conditions::healthy(n);
    for p in [
        "body.thigh_l",
        "body.thigh_r",
        "body.shank_l",
        "body.shank_r",
    ] {
        tall.body.set(p, 1.1).unwrap();
    }
    let (h1, b1) = com_height(&mut env, tall);
    assert!(h1 > h0 + 0.03, "COM {h0} -> {h1}");
    assert_eq!(b1.iter().filter(|x| **x == 1.1).count(), 4);
    let zero = vec![0.0; env.action_dim()];
    assert!(env.step(&zero).unwrap().state.iter().all(|x| x.is_finite()));
    // Back to the reference body.
    let (h2, _) = com_height(&mut env, Conditions::healthy(n));
    assert!((h2 - h0).abs() < 1e-12);
    // An environment without a retargeter refuses body conditions.
    let mut plain = torque_env(10.0);
    let mut c = Conditions::healthy(0);
    c.body.set("body.head", 0.9).unwrap();
    assert!(
        plain
            .reset(c, 0.1)
            .unwrap_err()
            .to_string()
            .contains("with_anatomy")
    );
}

/// Conditions changed during an episode take effect in place: the state is
/// kept, a body change rescales the model and keeps the feet on the ground.
#[test]
fn conditions_change_in_place() {
    let a = anatomy::Anatomy::shipped().unwrap();
    let n = a.muscles.len();
    let soleus = a.muscles.unit_index("L_soleus_1").unwrap();
    let cfg = EnvConfig {
        actuation: Actuation::Torques,
        pose_optimization: None,
        ..Default::default()
    };
    let mut env = Env::with_anatomy(a, cfg, Domain::body_and_gait()).unwrap();
    assert!(matches!(
        env.set_conditions(Conditions::healthy(n)),
        Err(EnvError::NotRunning)
    ));
    env.reset(Conditions::healthy(n), 0.1).unwrap();
    let zero = vec![0.0; env.action_dim()];
    env.step(&zero).unwrap();
    let (q0, v0) = (env.state_qv().0.to_vec(), env.state_qv().1.to_vec());
    let (t0, stride0) = (env.time(), env.reference().unwrap().stride);
    let f_max0 = env.muscle_data().unwrap().params()[soleus].f_max;
    let mut c = Conditions::healthy(n);
    c.weakness[soleus] = 0.5;
    env.set_conditions(c.clone()).unwrap();
    assert_eq!(
        env.muscle_data().unwrap().params()[soleus].f_max,
        0.5 * f_max0
    );
    assert_eq!(
        (env.state_qv().0, env.state_qv().1, env.time()),
        (&q0[..], &v0[..], t0)
    );
    let tibia = env.model().body_index("TibiaL").unwrap();
    let thigh0 = env.model().bodies[tibia].placement.pos.length();
    c.body.set("body.thigh_l", 0.9).unwrap();
    c.body.set("body.thigh_r", 0.9).unwrap();
    env.set_conditions(c.clone()).unwrap();
    assert!((env.model().bodies[tibia].placement.pos.length() - 0.9 * thigh0).abs() < 1e-12);
    assert!(
        env.state_qv().0[1] < q0[1] - 0.02,
        "root lowered with the shorter thighs"
    );
    assert!(env.reference().unwrap().stride < stride0);
    assert_eq!(env.conditions(), &c);
    assert!(env.step(&zero).unwrap().state.iter().all(|x| x.is_finite()));
    // An insole under the left foot: the reference is kept, the left foot's contact boxes grow 4 cm downward.
    let talus = env.model().body_index("TalusL").unwrap();
    let box_height = |env: &Env| env.model().bodies[talus].contact_boxes[0].size.y;
    let (before, stride) = (box_height(&env), env.reference().unwrap().stride);
    c.footwear.insole[0] = 0.04;
    env.set_conditions(c.clone()).unwrap();
    assert!((box_height(&env) - before - 0.04).abs() < 1e-12);
    assert_eq!(env.reference().unwrap().stride, stride);
    assert!(env.step(&zero).unwrap().state.iter().all(|x| x.is_finite()));
    c.stride = 2.0;
    assert!(
        env.set_conditions(c)
            .unwrap_err()
            .to_string()
            .contains("gait.stride")
    );
}

/// A state knocked over or dropped ends the episode by the configured rules,
/// the fall threshold relative to the episode's own start.
#[test]
fn tilt_and_relative_fall_terminate() {
    let mut env = torque_env(10.0);
    let zero = vec![0.0; env.action_dim()];
    env.reset(Conditions::healthy(0), 0.1).unwrap();
    let (q0, v0) = (env.state_qv().0.to_vec(), env.state_qv().1.to_vec());
    let clock = env.clock();
    let start_com = skeleton::center_of_mass(env.model(), &{
        let mut d = skeleton::Data::new(env.model());
        skeleton::forward_kinematics(env.model(), &mut d, &q0, &v0);
        d
    });
    // Tilted 70° forward about the x axis (the root's quaternion is q[3..7], x y z w).
    let mut q = q0;
    let tilt = glam::DQuat::from_rotation_x(70f64.to_radians());
    q[3..7].copy_from_slice(&tilt.to_array());
    env.set_state(&q, &v0, clock).unwrap();
    let out = env.step(&zero).unwrap();
    assert!(
        matches!(out.terminated, Some(Termination::Tilt { angle }) if angle > 1.0),
        "{:?}",
        out.terminated
    );
    // A threshold of 99.9 % of the start height: the first dip of the COM is a fall, named with that threshold.
    let cfg = EnvConfig {
        actuation: Actuation::Torques,
        fall_height_ratio: 0.999,
        ..Default::default()
    };
    let mut strict = Env::new(
        skeleton::builtin::humanoid(),
        None,
        cfg,
        Domain::gait_only(),
    )
    .unwrap();
    strict.reset(Conditions::healthy(0), 0.1).unwrap();
    let fall = (0..30)
        .find_map(|_| strict.step(&zero).unwrap().terminated)
        .expect("the COM dips within a second");
    match fall {
        Termination::Fall {
            com_height,
            threshold,
        } => {
            assert!(
                (threshold - 0.999 * start_com.y).abs() < 1e-9 && com_height < threshold,
                "{com_height} {threshold}"
            );
            let text = fall.to_string();
            assert!(
                text.starts_with("fall (COM at ") && text.contains("below"),
                "{text}"
            );
        }
        other => panic!("expected a fall, got {other:?}"),
    }
    // The unchanged start state does not end.
    env.reset(Conditions::healthy(0), 0.1).unwrap();
    assert!(env.step(&zero).unwrap().terminated.is_none());
}

/// Torque mode's capacity clip taken once per control step against the clip
/// of every simulation step, on the shipped model from the reference state:
/// the joint coordinates (angles; ball-joint quaternion entries) stay within
/// [`CLIP_TRACKING_TOLERANCE`] of each other over 0.2 s.
#[test]
fn torque_capacity_per_control_step_tracks_the_per_step_clip() {
    let a = anatomy::Anatomy::shipped().unwrap();
    let run = |capacity: TorqueCapacity| {
        let cfg = EnvConfig {
            actuation: Actuation::Torques,
            pose_optimization: None,
            torque_capacity: capacity,
            ..Default::default()
        };
        let mut env = Env::with_anatomy(a.clone(), cfg, Domain::gait_only()).unwrap();
        let zero = vec![0.0; env.action_dim()];
        env.reset(Conditions::healthy(a.muscles.len()), 0.1)
            .unwrap();
        let mut qs = vec![];
        for _ in 0..6 {
            let out = env.step(&zero).unwrap();
            assert!(out.terminated.is_none(), "{:?}", out.terminated);
            qs.push(env.state_qv().0.to_vec());
        }
        qs
    };
    let (once, every) = (
        run(TorqueCapacity::EveryControlStep),
        run(TorqueCapacity::EverySimulationStep),
    );
    let worst = once
        .iter()
        .zip(&every)
        .flat_map(|(x, y)| x[7..].iter().zip(&y[7..]).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max);
    println!("largest configuration difference over 0.2 s: {worst:.2e}");
    assert!(worst < CLIP_TRACKING_TOLERANCE, "{worst}");
    assert!(once != every, "the two clips are different computations");
}

/// How far (rad, or quaternion entries) the once-per-control-step clip may
/// lead the body from the per-step clip in six control steps. They part
/// because the elastic tendons' capacity moves within a control step with
/// the fibre velocity and the tendon's stretch, which a clip taken once per
/// step does not follow; a regression bound, above what the shipped model
/// gives (`docs/design.md`), so that a change parting them further fails.
const CLIP_TRACKING_TOLERANCE: f64 = 0.15;

/// The built-in humanoid with both knee axes tilted 8° out of ±x about the
/// vertical, mirror images of each other (as another lab's knee axes may be).
fn humanoid_with_oblique_knees() -> skeleton::Model {
    let tilt = 8f64.to_radians();
    let mut specs = skeleton::builtin::humanoid_specs();
    for s in &mut specs {
        match s.name.as_str() {
            "TibiaL" => s.joint.axis = Some([tilt.cos(), 0.0, tilt.sin()]),
            "TibiaR" => s.joint.axis = Some([tilt.cos(), 0.0, -tilt.sin()]),
            _ => {}
        }
    }
    skeleton::Model::from_specs(&specs, glam::DVec3::new(0.0, -9.81, 0.0), "oblique knees").unwrap()
}

/// Revolute knees about axes other than x: the reference cycle drives them
/// as sagittal hinges (flexion about +x on its curve), mirroring holds, and
/// the environment simulates from either half of the cycle.
#[test]
fn revolute_axes_off_x_simulate() {
    let model = humanoid_with_oblique_knees();
    model
        .mirror_available()
        .expect("the tilted axes are mirror images");
    let cycle = motion::reference_gait::reference_cycle(&model, &Default::default()).unwrap();
    let knee = &model.bodies[model.body_index("TibiaL").unwrap()];
    let skeleton::JointKind::Revolute { axis } = knee.joint else {
        panic!("TibiaL is revolute")
    };
    assert!((axis.x - 8f64.to_radians().cos()).abs() < 1e-12);
    let peak = cycle
        .frames
        .iter()
        .map(|q| (q[knee.idx_q] * axis.x).to_degrees())
        .fold(f64::MIN, f64::max);
    assert!(
        (55.0..70.0).contains(&peak),
        "knee flexion about +x peaks at {peak}°"
    );
    let cfg = EnvConfig {
        actuation: Actuation::Torques,
        ..Default::default()
    };
    let mut env = Env::new(model, None, cfg, Domain::gait_only()).unwrap();
    for phase in [0.1, 0.6] {
        env.reset(Conditions::healthy(0), phase).unwrap();
        for _ in 0..10 {
            let out = env.step(&vec![0.0; env.action_dim()]).unwrap();
            assert!(out.state.iter().all(|x| x.is_finite()));
            assert!(
                out.terminated.is_none(),
                "phase {phase}: {:?}",
                out.terminated
            );
        }
    }
}

/// How close the mean of a control step's frame means comes to the control
/// step's own mean: the same sums, added in another order.
const FRAME_MEAN_TOLERANCE_N: f64 = 1e-9;

#[test]
fn frames_at_a_finer_rate_split_the_control_step() {
    let mut coarse = torque_env(10.0);
    let mut fine = torque_env(10.0);
    for hz in [0.0, -30.0, f64::NAN, 100.0, 45.0, 960.0] {
        let e = fine.set_frame_rate(hz).unwrap_err().to_string();
        assert!(e.contains("frame rate"), "{hz}: {e}");
    }
    fine.set_frame_rate(120.0).unwrap();
    assert_eq!(fine.frame_rate(), 120.0);
    let zero = vec![0.0; coarse.action_dim()];
    coarse.reset(Conditions::healthy(0), 0.1).unwrap();
    fine.reset(Conditions::healthy(0), 0.1).unwrap();
    for step in 0..20 {
        let mut coarse_frames = vec![];
        let out = coarse
            .step_observed(&zero, &mut |e| {
                coarse_frames.push((
                    e.time(),
                    e.state_qv().0.to_vec(),
                    e.frame_contacts().to_vec(),
                ))
            })
            .unwrap();
        let mut frames = vec![];
        fine.step_observed(&zero, &mut |e| {
            frames.push((
                e.time(),
                e.state_qv().0.to_vec(),
                e.frame_contacts().to_vec(),
            ))
        })
        .unwrap();
        assert_eq!(coarse_frames.len(), 1);
        assert_eq!(frames.len(), 4, "step {step}");
        let (t, q, contacts) = &coarse_frames[0];
        // The last frame is the control step's end, bit for bit; the frames are evenly spaced.
        assert_eq!(frames[3].0.to_bits(), t.to_bits());
        assert!(
            frames[3]
                .1
                .iter()
                .zip(q)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        for w in frames.windows(2) {
            assert!((w[1].0 - w[0].0 - 1.0 / 120.0).abs() < 1e-12);
        }
        // The frames' mean forces average to the control step's.
        for (b, c) in contacts.iter().enumerate() {
            let mean = frames.iter().map(|f| f.2[b].force).sum::<glam::DVec3>() / 4.0;
            assert!(
                (mean - c.force).abs().max_element() < FRAME_MEAN_TOLERANCE_N,
                "step {step}, body {b}"
            );
        }
        if out.terminated.is_some() {
            assert!(step > 3, "the zero action stands a few control steps");
            break;
        }
    }
}

/// How far two capacity distances at one state may part: the second call's
/// fibre-tendon balances start from the first's solution and end within the
/// balance's own tolerance, not on the same bits.
const CAPACITY_REPEAT_TOLERANCE: f64 = 1e-9;

/// The capacity distance is a function of the state and the two domains: it
/// leaves the simulation's muscle state alone, so a muscle-mode rollout that
/// asks for it at every control step is bit-identical to one that does not,
/// and asking twice gives the same distance.
#[test]
fn capacity_distance_leaves_the_simulation_alone() {
    let a = anatomy::Anatomy::shipped().unwrap();
    let n = a.muscles.len();
    let soleus: Vec<usize> = a
        .muscles
        .unit_names()
        .iter()
        .enumerate()
        .filter(|(_, name)| name.contains("soleus"))
        .map(|(i, _)| i)
        .collect();
    let child = Domain::gait_only();
    let parent = Domain {
        muscles: soleus.clone(),
        ..Domain::gait_only()
    };
    let mut conditions = Conditions::healthy(n);
    for &u in &soleus {
        conditions.contracture[u] = 0.85;
    }
    let rollout = |ask: bool| {
        let mut env = shipped_env(&a, EnvConfig::default());
        env.reset(conditions.clone(), 0.1).unwrap();
        let zero = vec![0.0; env.action_dim()];
        let mut distances = vec![];
        let mut states = vec![];
        for _ in 0..4 {
            if ask {
                let d = env.capacity_distance(&parent, &child).unwrap();
                let again = env.capacity_distance(&parent, &child).unwrap();
                assert!(
                    (again - d).abs() <= CAPACITY_REPEAT_TOLERANCE * d,
                    "{d} then {again}"
                );
                assert_eq!(env.capacity_distance(&child, &parent).unwrap(), 0.0);
                distances.push(d);
            }
            states.push(env.step(&zero).unwrap().state);
        }
        (states, distances)
    };
    let (plain, _) = rollout(false);
    let (asked, distances) = rollout(true);
    assert!(
        distances.iter().all(|d| *d > 0.0),
        "a contracted soleus changes the capacity: {distances:?}"
    );
    assert!(
        plain
            .iter()
            .flatten()
            .zip(asked.iter().flatten())
            .all(|(x, y)| x.to_bits() == y.to_bits())
    );
}

/// [`the_step_reproduces_its_recorded_trajectories`]'s hashes (muscle mode, torque mode).
const RECORDED_TRAJECTORY_HASHES: [u64; 2] = [0x7752_0589_2373_cd1a, 0x17d3_d91b_0775_2669];

/// FNV-1a over the bits of every configuration of a rollout.
fn trajectory_hash(states: &[Vec<f64>]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for x in states.iter().flatten() {
        for b in x.to_bits().to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// The 480 Hz data flow's regression check: up to half a second of zero
/// action on the shipped model from phase 0.1 (until it falls), in muscle
/// mode (exact QP) and in torque mode, gives the configurations recorded when the step seam was drawn
/// (docs/design.md), bit for bit. A deliberate change of the physics changes
/// these hashes: print the new ones (`--nocapture`) and say why in the commit.
#[test]
fn the_step_reproduces_its_recorded_trajectories() {
    let a = anatomy::Anatomy::shipped().unwrap();
    let n = a.muscles.len();
    let mut hashes = vec![];
    for actuation in [Actuation::Muscles, Actuation::Torques] {
        let cfg = EnvConfig {
            actuation,
            ..Default::default()
        };
        let mut env = shipped_env(&a, cfg);
        env.reset(Conditions::healthy(n), 0.1).unwrap();
        let zero = vec![0.0; env.action_dim()];
        let mut qs = vec![];
        for _ in 0..15 {
            let out = env.step(&zero).unwrap();
            qs.push(env.state_qv().0.to_vec());
            if out.terminated.is_some() {
                break;
            }
        }
        hashes.push(trajectory_hash(&qs));
    }
    println!("trajectory hashes (muscles, torques): {hashes:#018x?}");
    assert_eq!(hashes, RECORDED_TRAJECTORY_HASHES);
}
