//! Running the model: one run from a posture (with or without its frames), the
//! sweep over a posture set, the equations of motion as an ODE system, the recoil
//! event that ends a run, and the observer that keeps its statistics.

use nalgebra::{DVector, Vector3};

use super::*;

impl Model {
    /// Run `muscle` on `side` from `posture`.
    pub fn run(
        &self,
        posture: &Posture,
        muscle: Muscle,
        side: Side,
    ) -> Result<RunResult, SimError> {
        self.run_activation(
            posture,
            side,
            &Activation {
                muscles: vec![(muscle, side)],
            },
            muscle,
            None,
        )
    }

    /// Run and record every accepted step as a [`Frame`].
    pub fn run_recorded(
        &self,
        posture: &Posture,
        muscle: Muscle,
        side: Side,
    ) -> Result<(RunResult, Vec<Frame>), SimError> {
        let mut frames = Vec::new();
        let r = self.run_activation(
            posture,
            side,
            &Activation {
                muscles: vec![(muscle, side)],
            },
            muscle,
            Some(&mut |f| frames.push(f)),
        )?;
        Ok((r, frames))
    }

    /// Run every posture of `set` with each of `muscles` on `side`.
    pub fn sweep(
        &self,
        set: &PostureSet,
        muscles: &[Muscle],
        side: Side,
    ) -> Result<Vec<RunResult>, SimError> {
        self.sweep_on(set, muscles, side, 1)
    }

    /// [`Model::sweep`] with the independent runs spread over `threads` worker threads
    /// (at least one); the results are the same, in the same order (muscle, then
    /// posture), whatever the number of threads.
    pub fn sweep_on(
        &self,
        set: &PostureSet,
        muscles: &[Muscle],
        side: Side,
        threads: usize,
    ) -> Result<Vec<RunResult>, SimError> {
        let jobs: Vec<(&Posture, Muscle)> = muscles
            .iter()
            .flat_map(|m| set.postures.iter().map(move |p| (p, *m)))
            .collect();
        let threads = threads.clamp(1, jobs.len().max(1));
        if threads == 1 {
            return jobs.iter().map(|(p, m)| self.run(p, *m, side)).collect();
        }
        // Job i goes to worker i % threads; results are put back in job order.
        let mut slots: Vec<Option<Result<RunResult, SimError>>> =
            (0..jobs.len()).map(|_| None).collect();
        std::thread::scope(|scope| {
            let workers: Vec<_> = (0..threads)
                .map(|w| {
                    let jobs = &jobs;
                    scope.spawn(move || {
                        (w..jobs.len())
                            .step_by(threads)
                            .map(|i| (i, self.run(jobs[i].0, jobs[i].1, side)))
                            .collect::<Vec<_>>()
                    })
                })
                .collect();
            for worker in workers {
                for (i, r) in worker.join().expect("a sweep worker panicked") {
                    slots[i] = Some(r);
                }
            }
        });
        slots
            .into_iter()
            .map(|r| r.expect("every job ran"))
            .collect()
    }

    /// The general run: activate `activation`'s muscles, report angles of `side`,
    /// label the result with `label`, and give each accepted state to `record`.
    pub fn run_activation(
        &self,
        posture: &Posture,
        side: Side,
        activation: &Activation,
        label: Muscle,
        record: Option<&mut dyn FnMut(Frame)>,
    ) -> Result<RunResult, SimError> {
        let p = &self.params;
        let start0 = self.start(posture, side)?;
        let q0 = start0.coordinates;
        let nq = self.mb.nq();
        let nv = self.mb.nv();
        let v0 = vec![0.0; nv];
        let mut k = self.mb.kinematics_buffer();
        self.mb.kinematics(q0.as_slice(), &v0, &mut k);
        let muscles = self.muscle_springs(activation, &k);
        let start_frames = self.frames(&k, side);
        let heading = angles::heading(&start_frames.foot);
        let start_deg = angles::reported(&start_frames, side, &heading);
        let start = self.configuration_from(0.0, q0.as_slice(), &k);

        let mut y0 = vec![0.0; nq + nv];
        y0[..nq].copy_from_slice(q0.as_slice());
        let mut sys = Dynamics::new(self, muscles.clone());
        let mut event = RecoilEvent::new(self, muscles.clone());
        let mut obs = RunObserver {
            model: self,
            side,
            heading,
            k: self.mb.kinematics_buffer(),
            max_penetration: 0.0,
            min_knee: f64::INFINITY,
            last_min_knee: f64::INFINITY,
            record,
            contact_bodies: self.mb.ancestry(self.contacts.iter().map(|c| c.body)),
        };
        let control = StepControl {
            tolerance: p.tolerance,
            initial_step: p.initial_step_s,
            max_step: p.max_step_s,
            min_step: p.min_step_s,
            t_max: p.t_max_s,
            max_steps: p.max_steps,
        };
        let res = integrate::integrate(&mut sys, 0.0, &y0, &control, &mut event, &mut obs)?;
        let (qe, ve) = res.y.split_at(nq);
        self.mb.kinematics(qe, ve, &mut k);
        let end_deg = angles::reported(&self.frames(&k, side), side, &heading);
        let end = self.configuration_from(res.t, qe, &k);
        let IntegrationStats {
            steps,
            rejected_steps,
            function_evaluations,
            min_step_s,
            max_step_s,
        } = res.stats;
        Ok(RunResult {
            posture_set: posture.set.clone(),
            posture: posture.name.clone(),
            muscle: label,
            side,
            recoiled: res.reason == StopReason::Recoiled,
            stop_reason: res.reason,
            recoil_time_s: res.t,
            changes_deg: end_deg.minus(&start_deg),
            start_deg,
            end_deg,
            start,
            end,
            stats: RunStats {
                steps,
                rejected_steps,
                function_evaluations,
                max_penetration_m: obs.max_penetration,
                min_knee_flexion_deg: obs.min_knee.to_degrees(),
                end_min_knee_flexion_deg: obs.last_min_knee.to_degrees(),
                min_step_s,
                max_step_s,
            },
            swing_lift: start0.swing_lift,
        })
    }

    /// Total mechanical energy (J) of state (q, v) with the given muscle springs:
    /// kinetic + spring + twist + joint-stop + gravitational potential.
    pub fn energy(&self, q: &[f64], v: &[f64], muscles: &[SpringDamper]) -> f64 {
        let mut k = self.mb.kinematics_buffer();
        self.mb.kinematics(q, v, &mut k);
        let mut e = self.mb.kinetic_energy(&k);
        for s in self.springs.iter().chain(muscles.iter()) {
            e += s.potential_energy(&self.mb, &k);
        }
        for t in &self.twists {
            e += t.potential_energy(&self.mb, q);
        }
        for l in &self.limits {
            e += l.potential_energy(&self.mb, q);
        }
        for (i, b) in self.mb.bodies().iter().enumerate() {
            e += b.mass * self.params.gravity_m_s2 * k.com[i].z;
        }
        e
    }

    /// The activated muscle springs for `activation` at the start coordinates `q`.
    pub fn muscles_at(&self, activation: &Activation, q: &[f64]) -> Vec<SpringDamper> {
        let v = vec![0.0; self.mb.nv()];
        let mut k = self.mb.kinematics_buffer();
        self.mb.kinematics(q, &v, &mut k);
        self.muscle_springs(activation, &k)
    }

    /// The equations of motion with the given muscles, as an [`OdeSystem`].
    pub fn dynamics(&self, muscles: Vec<SpringDamper>) -> Dynamics<'_> {
        Dynamics::new(self, muscles)
    }
}

/// The model's equations of motion y′ = f(t, y), y = (q, v).
pub struct Dynamics<'a> {
    model: &'a Model,
    muscles: Vec<SpringDamper>,
    k: BodyKinematics,
    qf: DVector<f64>,
}

impl<'a> Dynamics<'a> {
    fn new(model: &'a Model, muscles: Vec<SpringDamper>) -> Self {
        let nv = model.mb.nv();
        Self {
            model,
            muscles,
            k: model.mb.kinematics_buffer(),
            qf: DVector::zeros(nv),
        }
    }
}

impl OdeSystem for Dynamics<'_> {
    fn derivative(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimError> {
        let md = self.model;
        let mb = &md.mb;
        let nq = mb.nq();
        let (q, v) = y.split_at(nq);
        mb.kinematics(q, v, &mut self.k);
        let k = &mut self.k;
        mb.clear_wrenches(k);
        let g = md.params.gravity_m_s2;
        if g != 0.0 {
            for (i, b) in mb.bodies().iter().enumerate() {
                let c = k.com[i];
                mb.add_body_force(k, i, &c, &Vector3::new(0.0, 0.0, -b.mass * g));
            }
        }
        for s in md.springs.iter().chain(self.muscles.iter()) {
            s.add_wrenches(mb, k);
        }
        if md.contact == ContactMode::On {
            md.contact_law.add_wrenches(mb, k, &md.contacts);
        }
        self.qf.fill(0.0);
        for tw in &md.twists {
            tw.apply(mb, q, v, &mut self.qf);
        }
        for l in &md.limits {
            l.apply(mb, q, v, &mut self.qf);
        }
        if !mb.accelerations(k, self.qf.as_mut_slice()) {
            return Err(SimError::SingularMassMatrix { time_s: t });
        }
        let (dq, dv) = dy.split_at_mut(nq);
        mb.qdot(q, v, dq);
        dv.copy_from_slice(self.qf.as_slice());
        if !dv.iter().all(|x| x.is_finite()) {
            return Err(SimError::NonFinite { time_s: t });
        }
        Ok(())
    }

    fn project(&mut self, y: &mut [f64]) {
        self.model.mb.normalize(&mut y[..self.model.mb.nq()]);
    }
}

/// g = max over not-yet-recoiled muscles of (L − L₀): crosses zero at the later of
/// the muscles' first recoils.
struct RecoilEvent<'a> {
    model: &'a Model,
    muscles: Vec<SpringDamper>,
    latched: Vec<bool>,
    k: BodyKinematics,
    /// The bodies the muscles' lengths depend on (their attachments' ancestry).
    bodies: Vec<usize>,
    /// The coordinates and muscle lengths of the last `value` call: the integrator
    /// accepts the state it has just evaluated, so `accept` need not recompute them.
    last_q: Vec<f64>,
    lengths: Vec<f64>,
}

impl<'a> RecoilEvent<'a> {
    fn new(model: &'a Model, muscles: Vec<SpringDamper>) -> Self {
        let bodies = model
            .mb
            .ancestry(muscles.iter().flat_map(|s| [s.body_a, s.body_b]));
        Self {
            model,
            latched: vec![false; muscles.len()],
            lengths: vec![f64::NAN; muscles.len()],
            muscles,
            k: model.mb.kinematics_buffer(),
            bodies,
            last_q: Vec::new(),
        }
    }

    /// The muscles' lengths at `q` into `self.lengths`.
    fn measure(&mut self, q: &[f64]) {
        if self.last_q.as_slice() == q {
            return;
        }
        let mb = &self.model.mb;
        mb.positions_of(&self.bodies, q, &mut self.k);
        for (s, len) in self.muscles.iter().zip(self.lengths.iter_mut()) {
            *len = s.length(mb, &self.k);
        }
        self.last_q.clear();
        self.last_q.extend_from_slice(q);
    }
}

impl Event for RecoilEvent<'_> {
    fn value(&mut self, _t: f64, y: &[f64]) -> f64 {
        self.measure(&y[..self.model.mb.nq()]);
        let mut g = f64::NEG_INFINITY;
        for ((s, l), len) in self.muscles.iter().zip(&self.latched).zip(&self.lengths) {
            if !l {
                g = g.max(len - s.natural_length);
            }
        }
        g
    }
    fn accept(&mut self, _t: f64, y: &[f64]) {
        self.measure(&y[..self.model.mb.nq()]);
        for ((s, l), len) in self
            .muscles
            .iter()
            .zip(self.latched.iter_mut())
            .zip(&self.lengths)
        {
            if *len <= s.natural_length {
                *l = true;
            }
        }
    }
}

struct RunObserver<'a, 'r> {
    model: &'a Model,
    side: Side,
    heading: Vector3<f64>,
    k: BodyKinematics,
    max_penetration: f64,
    min_knee: f64,
    last_min_knee: f64,
    record: Option<&'r mut dyn FnMut(Frame)>,
    /// The ancestry of the contact points' bodies (all the observer needs without a
    /// record).
    contact_bodies: Vec<usize>,
}

impl Observer for RunObserver<'_, '_> {
    fn observe(&mut self, t: f64, y: &[f64]) {
        let md = self.model;
        let mb = &md.mb;
        let (q, v) = y.split_at(mb.nq());
        if self.record.is_some() {
            mb.kinematics(q, v, &mut self.k);
        } else {
            mb.positions_of(&self.contact_bodies, q, &mut self.k);
        }
        for c in &md.contacts {
            let z = mb.point(&self.k, c.body, &c.local).z;
            self.max_penetration = self.max_penetration.max(-z);
        }
        let knee = q[mb.q_offset(index::SHANK_R)].min(q[mb.q_offset(index::SHANK_L)]);
        self.min_knee = self.min_knee.min(knee);
        self.last_min_knee = knee;
        if let Some(record) = self.record.as_mut() {
            let angles_deg =
                angles::reported(&md.frames(&self.k, self.side), self.side, &self.heading);
            record(Frame {
                configuration: md.configuration_from(t, q, &self.k),
                angles_deg,
            });
        }
    }
}
