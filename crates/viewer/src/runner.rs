//! The simulation thread: paces [`Simulation`] against the wall clock at the
//! chosen speed and publishes a [`Snapshot`] after every control step. The
//! UI talks to it only through channels (`send` never blocks, `poll` never
//! waits), so neither side ever blocks the other.

use crate::error::ViewerError;
use crate::simulation::{Drive, Simulation};
use crate::snapshot::Snapshot;
use csn_runtime::{Actuation, Conditions};
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, TryRecvError, channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Slowest and fastest simulation speed, × real time.
pub const SPEED_RANGE: (f64, f64) = (0.1, 4.0);
/// The simulation drops time rather than catch up when it falls this far behind, s.
const MAX_LAG: f64 = 0.25;

/// A request from the UI.
#[derive(Clone, Debug)]
pub enum Command {
    /// New conditions with their version number (echoed by [`Event::Applied`] and the snapshots).
    SetConditions(Conditions, u64),
    /// Run (true) or pause.
    Play(bool),
    /// One control step (while paused).
    Step,
    /// Restart the run with the current conditions.
    Reset,
    /// Simulation speed, × real time, within [`SPEED_RANGE`].
    Speed(f64),
    /// Physics or reference playback.
    Drive(Drive),
    /// Muscles or capacity-clipped torques.
    Actuation(Actuation),
    /// In muscle mode: the policy's muscle networks where its manifest lists them (true) or the exact QP.
    NetworkCoordinator(bool),
    /// Load a CSN manifest.
    LoadPolicy(PathBuf),
    /// Drop the policy (zero-action controller).
    UnloadPolicy,
    /// Write the run so far into a folder: motion exports and report (`Simulation::export`) against the given norms.
    Export(PathBuf, Box<gait_analysis::norms::Norms>),
}

/// A report from the simulation thread.
#[derive(Clone, Debug)]
pub enum Event {
    /// The state after a control step.
    Snapshot(Box<Snapshot>),
    /// Conditions `version` are in effect; applying them took `seconds` (rescale and retarget included).
    Applied {
        /// The version sent with the conditions.
        version: u64,
        /// Time spent in `Simulation::set_conditions`, s (wall clock).
        seconds: f64,
        /// CPU time of the simulation thread in it, s: the compute without
        /// the waits for a core (`None` where the platform has no thread clock).
        cpu_seconds: Option<f64>,
        /// When the change took effect in the simulation.
        at: Instant,
    },
    /// A command failed (the message names what and why).
    Error(String),
}

/// Real-time and compute factors over the last second of wall time.
struct Pacing {
    /// (wall time, simulated time, compute seconds so far).
    window: VecDeque<(Instant, f64, f64)>,
    compute: f64,
}

impl Pacing {
    fn record(&mut self, now: Instant, sim_time: f64, compute: f64) -> (f64, f64) {
        self.compute += compute;
        self.window.push_back((now, sim_time, self.compute));
        while self.window.len() > 2 && now.duration_since(self.window[0].0).as_secs_f64() > 1.0 {
            self.window.pop_front();
        }
        let (t0, s0, c0) = self.window[0];
        let wall = now.duration_since(t0).as_secs_f64();
        let (sim, cpu) = (sim_time - s0, self.compute - c0);
        (
            if wall > 0.0 { sim / wall } else { 0.0 },
            if cpu > 0.0 { sim / cpu } else { 0.0 },
        )
    }
}

/// The running simulation thread.
pub struct SimThread {
    commands: Sender<Command>,
    events: Receiver<Event>,
    handle: Option<JoinHandle<()>>,
}

impl SimThread {
    /// Starts `sim` on its own thread, playing at 1× real time.
    pub fn spawn(sim: Simulation) -> SimThread {
        let (commands, command_rx) = channel();
        let (event_tx, events) = channel();
        let handle = std::thread::Builder::new()
            .name("simulation".into())
            .spawn(move || run(sim, command_rx, event_tx))
            .expect("spawning the simulation thread");
        SimThread {
            commands,
            events,
            handle: Some(handle),
        }
    }

    /// Sends a command (never blocks; ignored once the thread has stopped).
    pub fn send(&self, c: Command) {
        let _ = self.commands.send(c);
    }

    /// Every event since the last call (never waits).
    pub fn poll(&self) -> Vec<Event> {
        let mut out = vec![];
        loop {
            match self.events.try_recv() {
                Ok(e) => out.push(e),
                Err(TryRecvError::Empty) => return out,
                Err(TryRecvError::Disconnected) => {
                    if out.is_empty() {
                        out.push(Event::Error("the simulation thread has stopped".into()));
                    }
                    return out;
                }
            }
        }
    }
}

impl Drop for SimThread {
    fn drop(&mut self) {
        // Closing the command channel ends the thread's loop.
        let (dead, _) = channel();
        self.commands = dead;
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

fn run(mut sim: Simulation, commands: Receiver<Command>, events: Sender<Event>) {
    let mut playing = true;
    let mut speed = 1.0;
    let mut origin = (Instant::now(), sim.time());
    let mut pacing = Pacing {
        window: VecDeque::new(),
        compute: 0.0,
    };
    let mut factors = (0.0, 0.0);
    let publish = |sim: &mut Simulation, factors: (f64, f64)| {
        events
            .send(Event::Snapshot(Box::new(
                sim.snapshot(factors.0, factors.1),
            )))
            .is_ok()
    };
    if !publish(&mut sim, factors) {
        return;
    }
    loop {
        // Commands: wait for one while paused, take what is there while playing.
        let mut pending = vec![];
        if playing {
            loop {
                match commands.try_recv() {
                    Ok(c) => pending.push(c),
                    Err(TryRecvError::Empty) => break,
                    Err(TryRecvError::Disconnected) => return,
                }
            }
        } else {
            match commands.recv_timeout(Duration::from_millis(50)) {
                Ok(c) => pending.push(c),
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => return,
            }
        }
        let (mut changed, mut rebase) = (false, false);
        for c in pending {
            // Conditions change in place, the run's clock going on: the pacing keeps its
            // origin and catches up the few ms the change took. Every other command restarts the pacing.
            rebase |= !matches!(c, Command::SetConditions(..));
            let result = match c {
                Command::SetConditions(conditions, version) => {
                    let (t, cpu) = (Instant::now(), thread_cpu_time());
                    sim.set_conditions(conditions, version).map(|()| {
                        let cpu_seconds = thread_cpu_time().zip(cpu).map(|(b, a)| b - a);
                        let _ = events.send(Event::Applied {
                            version,
                            seconds: t.elapsed().as_secs_f64(),
                            cpu_seconds,
                            at: Instant::now(),
                        });
                    })
                }
                Command::Play(p) => {
                    playing = p;
                    Ok(())
                }
                Command::Step => sim.advance(),
                Command::Reset => sim.reset(),
                Command::Speed(s) => {
                    if (SPEED_RANGE.0..=SPEED_RANGE.1).contains(&s) {
                        speed = s;
                        Ok(())
                    } else {
                        Err(ViewerError::Speed(s))
                    }
                }
                Command::Drive(d) => sim.set_drive(d),
                Command::Actuation(a) => sim.set_actuation(a),
                Command::NetworkCoordinator(prefer) => sim.set_network_coordinator(prefer),
                Command::LoadPolicy(p) => sim.load_policy(&p),
                Command::UnloadPolicy => sim.unload_policy(),
                Command::Export(dir, norms) => sim.export(&dir, &norms),
            };
            if let Err(e) = result {
                let _ = events.send(Event::Error(e.to_string()));
            }
            changed = true;
        }
        if rebase {
            origin = (Instant::now(), sim.time());
        }
        if changed && !publish(&mut sim, factors) {
            return;
        }
        if !playing {
            continue;
        }
        let due = origin.1 + origin.0.elapsed().as_secs_f64() * speed;
        if sim.time() + sim.dt() > due {
            std::thread::sleep(Duration::from_secs_f64(
                ((sim.time() + sim.dt() - due) / speed).min(0.002),
            ));
            continue;
        }
        let t = Instant::now();
        if let Err(e) = sim.advance() {
            let _ = events.send(Event::Error(format!("simulation stopped: {e}")));
            playing = false;
        }
        let now = Instant::now();
        factors = pacing.record(now, sim.time(), now.duration_since(t).as_secs_f64());
        if due - sim.time() > MAX_LAG {
            origin = (now, sim.time());
        }
        if !publish(&mut sim, factors) {
            return;
        }
    }
}

/// CPU time consumed by the calling thread, s.
#[cfg(unix)]
fn thread_cpu_time() -> Option<f64> {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid, writable timespec; the call only writes it.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0;
    ok.then_some(t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64)
}

/// CPU time consumed by the calling thread (no thread clock on this platform).
#[cfg(not(unix))]
fn thread_cpu_time() -> Option<f64> {
    None
}
