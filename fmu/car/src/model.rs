//! The paper's nonlinear 7-DOF full-car model (Section 2.2, Eq. 1-9, Table 1),
//! with the conventions below (the paper's equations have sign typos). Pure
//! physics: nothing here knows about FMI.
//!
//! Corners are 1 front-left, 2 front-right, 3 rear-left, 4 rear-right (index
//! 0..4 here). Heights are measured from static equilibrium, so gravity drops
//! out, as in the paper.

use nalgebra::{SMatrix, SVector};
use road::Reader;
pub use road::{Profile, Road, Travel};

/// Number of wheels.
pub const CORNERS: usize = 4;
/// Generalised coordinates: body heave z, pitch theta, roll phi, wheels y1..y4.
pub const DOF: usize = 7;
/// Continuous states: the coordinates and their velocities.
pub const STATES: usize = 2 * DOF;
/// The most RK4 substeps one call to [`Car::advance`] may be asked for: it
/// bounds the work of one communication step or run-in (0.11-0.18 s of
/// CPU, measured through fmpy on a rough road).
pub const MAX_SUBSTEPS: f64 = 2e5;

/// Everything that stays fixed during a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Body (sprung) mass M, kg.
    pub body_mass: f64,
    /// Unsprung masses m1..m4, kg.
    pub wheel_mass: [f64; CORNERS],
    /// Roll inertia Ix, kg m2.
    pub roll_inertia: f64,
    /// Pitch inertia Iy, kg m2.
    pub pitch_inertia: f64,
    /// Linear spring stiffness k1..k4, N/m.
    pub k: [f64; CORNERS],
    /// Cubic spring stiffness kn1..kn4, N/m3.
    pub kn: [f64; CORNERS],
    /// Damping in extension (deflection rate > 0) be1..be4, N s/m.
    pub be: [f64; CORNERS],
    /// Damping in compression bc1..bc4, N s/m.
    pub bc: [f64; CORNERS],
    /// Tyre stiffness kt1..kt4, N/m.
    pub kt: [f64; CORNERS],
    /// CG to front axle, m.
    pub a: f64,
    /// CG to rear axle, m.
    pub b: f64,
    /// CG to left track, m.
    pub c: f64,
    /// CG to right track, m.
    pub d: f64,
    /// The driver's seat: ahead of the centre of gravity, m.
    pub seat_x: f64,
    /// The driver's seat: to the left of the centre of gravity, m.
    pub seat_y: f64,
    pub fault: Fault,
    pub road: Road,
    /// Whether `road` is under the wheels. Off, the wheels see only the
    /// `road_ext` inputs: a road from outside, such as a road FMU's.
    pub built_in_road: bool,
    /// Fixed internal RK4 step, s.
    pub solver_step: f64,
    /// Whether a run starts at rest on the road ([`Car::settle`]), the
    /// default, so that a recording from its start shows no drop; or with
    /// every state zero, a car dropped onto the road, as the paper's runs
    /// start.
    pub start_on_road: bool,
    /// Seconds of road the car drives before the run starts, from that
    /// start, so that it starts as a car that has been driving; 0: none.
    pub run_in: f64,
}

/// A weakened spring, damper or tyre: from `time` on, `corner`'s spring (k
/// and kn), damper (be and bc) or tyre (kt) is scaled by `1 - reduction`.
#[derive(Clone, Debug, PartialEq)]
pub struct Fault {
    /// Corner index 0..4 (FMI's `fault_corner` 1..4 minus one).
    pub corner: usize,
    pub component: Component,
    /// Fraction of stiffness or damping lost, 0..1.
    pub reduction: f64,
    /// Instant the fault appears, s.
    pub time: f64,
}

/// What a fault weakens.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Component {
    Spring,
    Damper,
    /// A soft or punctured tyre.
    Tyre,
}

impl Component {
    pub const ALL: [Component; 3] = [Component::Spring, Component::Damper, Component::Tyre];

    /// FMI's `fault_component`: 1 spring, 2 damper, 3 tyre.
    pub fn code(self) -> i32 {
        match self {
            Component::Spring => 1,
            Component::Damper => 2,
            Component::Tyre => 3,
        }
    }

    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.code() == code)
    }

    pub fn name(self) -> &'static str {
        match self {
            Component::Spring => "spring",
            Component::Damper => "damper",
            Component::Tyre => "tyre",
        }
    }
}

/// The speed a car drives at until it is told another, m/s.
pub const DEFAULT_SPEED: f64 = 10.0;

impl Default for Params {
    /// Table 1 of the paper on a 5 mm, 5 m sine road at 10 m/s; no fault
    /// until a reduction is set (then at corner 1 from t = 20 s).
    fn default() -> Self {
        Params {
            body_mass: 1000.0,
            wheel_mass: [25.0, 25.0, 45.0, 45.0],
            roll_inertia: 550.0,
            pitch_inertia: 1848.0,
            k: [15000.0, 15000.0, 17000.0, 17000.0],
            kn: [15000.0, 15000.0, 17000.0, 17000.0],
            be: [1500.0; CORNERS],
            bc: [1000.0; CORNERS],
            kt: [250_000.0; CORNERS],
            a: 1.2,
            b: 1.4,
            c: 0.7,
            d: 0.8,
            seat_x: 0.3,
            seat_y: 0.35,
            fault: Fault {
                corner: 0,
                component: Component::Spring,
                reduction: 0.0,
                time: 20.0,
            },
            road: Road::default(),
            built_in_road: true,
            solver_step: 1e-3,
            start_on_road: true,
            run_in: 0.0,
        }
    }
}

impl Params {
    /// Longitudinal lever arm of each corner (x = a, a, -b, -b).
    pub fn lever_x(&self) -> [f64; CORNERS] {
        [self.a, self.a, -self.b, -self.b]
    }

    /// Lateral lever arm of each corner (l = -c, d, -c, d).
    pub fn lever_l(&self) -> [f64; CORNERS] {
        [-self.c, self.d, -self.c, self.d]
    }

    /// Front axle to rear axle, m.
    pub fn wheelbase(&self) -> f64 {
        self.a + self.b
    }

    /// Checks what a single range cannot: the model is defined for these.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("M", self.body_mass),
            ("Ix", self.roll_inertia),
            ("Iy", self.pitch_inertia),
            ("solver_step", self.solver_step),
        ];
        for (name, value) in positive {
            if !is_positive(value) {
                return Err(format!("{name} must be > 0, got {value}"));
            }
        }
        if let Some(i) = self.wheel_mass.iter().position(|m| !is_positive(*m)) {
            return Err(format!(
                "m{} must be > 0, got {}",
                i + 1,
                self.wheel_mass[i]
            ));
        }
        if !(self.run_in >= 0.0 && self.run_in <= MAX_SUBSTEPS * self.solver_step) {
            return Err(format!(
                "run_in must be within 0..{} s, {MAX_SUBSTEPS} solver steps, got {}",
                MAX_SUBSTEPS * self.solver_step,
                self.run_in
            ));
        }
        if self.fault.corner >= CORNERS {
            return Err(format!(
                "fault_corner must be 1..4, got {}",
                self.fault.corner + 1
            ));
        }
        self.road.validate()?;
        if !(0.0..=1.0).contains(&self.fault.reduction) {
            return Err(format!(
                "fault_reduction must be in 0..1, got {}",
                self.fault.reduction
            ));
        }
        Ok(())
    }
}

/// False for zero, negative numbers and NaN.
fn is_positive(value: f64) -> bool {
    value > 0.0
}

/// Signals from outside, held constant over a communication step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    /// Added to the road height under each wheel, m.
    pub road_ext: [f64; CORNERS],
    /// Actuator forces f1..f4, N (positive pushes body up, wheel down).
    pub force: [f64; CORNERS],
}

/// Everything the model reports at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    pub z: f64,
    pub theta: f64,
    pub phi: f64,
    pub y: [f64; CORNERS],
    /// Body heave acceleration z'', m/s2.
    pub acc_body: f64,
    /// Sprung-mass acceleration above each wheel, z_bi'', m/s2.
    pub acc_corner: [f64; CORNERS],
    /// Unsprung-mass accelerations y_i'', m/s2.
    pub acc_wheel: [f64; CORNERS],
    /// Suspension deflection D_i = z_bi - y_i, m.
    pub defl: [f64; CORNERS],
    /// Vertical velocity of the body above each wheel, z_bi', m/s.
    pub vel_corner: [f64; CORNERS],
    /// Suspension deflection rate D_i' = z_bi' - y_i', m/s.
    pub defl_rate: [f64; CORNERS],
    /// Road height under each wheel, inputs included, m.
    pub road: [f64; CORNERS],
    /// Body (floor) acceleration under the driver's seat, m/s2.
    pub acc_seat: f64,
    /// The time derivative of [`Car::state`]: the velocities, then the
    /// generalised accelerations `[z'', theta'', phi'', y1''..y4'']`.
    pub rate: [f64; STATES],
}

/// The integration failed: the state is no longer a number.
#[derive(Clone, Debug, PartialEq)]
pub struct NonFinite {
    pub time: f64,
}

impl std::fmt::Display for NonFinite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the state became non-finite at t = {} s", self.time)
    }
}

/// Which side of each time event the forces are on: the car's discrete
/// state. [`Car::advance`] reads it off the time, constant within a substep
/// because substeps end exactly at events; a solver outside that takes
/// events itself holds it between them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Regime {
    pub faulted: bool,
    pub front_step: bool,
    pub rear_step: bool,
}

/// The car: parameters, inputs, its travel along the road, time and the 14
/// continuous states `[z, theta, phi, y1..y4, z', theta', phi', y1'..y4']`.
#[derive(Clone, Debug, PartialEq)]
pub struct Car {
    pub params: Params,
    pub inputs: Inputs,
    /// The forward speed (an input, held over a step) and the distance it
    /// has taken the car; change the speed with [`Car::set_speed`].
    pub travel: Travel,
    pub time: f64,
    pub state: [f64; STATES],
    /// The road made from `params.road`; [`Car::advance`] and
    /// [`Car::sync_road`] remake it when those parameters change.
    profile: Profile,
}

impl Default for Car {
    fn default() -> Self {
        Car::new(Params::default())
    }
}

impl Car {
    /// Every state zero at t = 0: at rest on a road of height 0; a run's
    /// [`Car::start`] puts it on the road it has.
    pub fn new(params: Params) -> Self {
        let mut car = Car {
            params,
            inputs: Inputs::default(),
            travel: Travel::new(DEFAULT_SPEED),
            time: 0.0,
            state: [0.0; STATES],
            profile: Profile::default(),
        };
        car.sync_road();
        car
    }

    /// From now on the car drives at `speed`, m/s.
    pub fn set_speed(&mut self, speed: f64) {
        let step_time = self.params.road.step_time;
        self.travel.set_speed(speed, self.time, step_time);
    }

    /// Starts a run at the current time: the car has driven at its speed
    /// since t = 0, and, if `start_on_road`, stands on the road as
    /// [`Car::settle`] puts it; with a `run_in`, it does so that long
    /// before and drives the road up to now. A start refused leaves the car
    /// as it was.
    pub fn start(&mut self) -> Result<(), String> {
        let before = (self.travel, self.state);
        let now = self.time;
        let started = self.start_from(now);
        self.time = now;
        self.travel.start(now);
        if started.is_err() {
            (self.travel, self.state) = before;
        }
        started
    }

    fn start_from(&mut self, now: f64) -> Result<(), String> {
        let run_in = self.params.run_in;
        self.time = now - run_in;
        self.travel.start(self.time);
        if self.params.start_on_road {
            self.settle()?;
        }
        if run_in > 0.0 {
            self.advance(run_in)
                .map_err(|e| format!("the run-in failed: {e}"))?;
        }
        Ok(())
    }

    /// Puts the car at rest on the road: every wheel on the road under it,
    /// the body in static equilibrium on its springs (Newton's method),
    /// every velocity zero. Where the four road heights are not in one
    /// plane the body cannot follow the road's warp, and the springs push
    /// the wheels by it.
    pub fn settle(&mut self) -> Result<(), String> {
        self.sync_road();
        let regime = self.regime_at(self.time);
        let forces = Forces::new(&self.params, &self.inputs, regime);
        let road = self.road_at(self.time, regime);
        let mut body = [0.0; 3];
        let mut converged = false;
        for _ in 0..NEWTON_ITERATIONS {
            let (residual, stiffness) = forces.on_body(&body, &road);
            if residual.amax() == 0.0 {
                converged = true;
                break;
            }
            let step = stiffness
                .lu()
                .solve(&-residual)
                .ok_or_else(no_equilibrium)?;
            body = std::array::from_fn(|i| body[i] + step[i]);
            if step.amax() <= SETTLED {
                converged = true;
                break;
            }
        }
        if !converged || !body.iter().all(|v| v.is_finite()) {
            return Err(no_equilibrium());
        }
        // Nothing changes until the equilibrium is found.
        self.state = [0.0; STATES];
        self.state[..3].copy_from_slice(&body);
        self.state[3..DOF].copy_from_slice(&road);
        Ok(())
    }

    /// The parameters and the speed are ones the model is defined for.
    pub fn validate(&self) -> Result<(), String> {
        let speed = self.travel.speed;
        if !is_positive(speed) {
            return Err(format!("V must be > 0, got {speed}"));
        }
        self.params.validate()
    }

    /// Remakes the road's roughness if its parameters changed.
    pub fn sync_road(&mut self) {
        self.profile.sync(&self.params.road);
    }

    /// Tolerance within which an instant counts as an event time: absorbs
    /// the rounding of masters that add up step sizes. A step shorter than
    /// this does not integrate.
    pub fn event_tolerance(&self) -> f64 {
        1e-6 * self.params.solver_step
    }

    /// Time events: the fault appears, the front wheels reach the step,
    /// the rear wheels reach it.
    pub fn events(&self) -> [f64; 3] {
        let p = &self.params;
        let [front, rear] = p.road.step_times(&self.travel, p.wheelbase());
        [p.fault.time, front, rear]
    }

    /// Whether `t` lies within [`Car::advance`]'s tolerance of event time `e`
    /// or after it.
    pub fn reached(&self, t: f64, e: f64) -> bool {
        t >= e - self.event_tolerance()
    }

    /// The regime of instant `t`: every event reached by then is passed.
    pub fn regime_at(&self, t: f64) -> Regime {
        self.regime_among(self.events(), t)
    }

    /// The regime of instant `t` among the time events `events`.
    fn regime_among(&self, [fault, front, rear]: [f64; 3], t: f64) -> Regime {
        Regime {
            faulted: self.reached(t, fault),
            front_step: self.reached(t, front),
            rear_step: self.reached(t, rear),
        }
    }

    /// The earliest time event that `regime` has not passed and that
    /// changes something (a fault that weakens, a step of some height).
    pub fn next_event(&self, regime: Regime) -> Option<f64> {
        let p = &self.params;
        let [fault, front, rear] = self.events();
        let step = p.built_in_road && p.road.step_height != 0.0;
        [
            (fault, !regime.faulted && p.fault.reduction > 0.0),
            (front, !regime.front_step && step),
            (rear, !regime.rear_step && step),
        ]
        .into_iter()
        .filter(|(_, pending)| *pending)
        .map(|(time, _)| time)
        .reduce(f64::min)
    }

    /// Road height under each wheel at `t`, inputs included.
    fn road_at(&self, t: f64, regime: Regime) -> [f64; CORNERS] {
        self.ground().at(t, regime)
    }

    /// The road under the wheels while the speed and the inputs hold.
    fn ground(&self) -> Ground<'_> {
        Ground::new(&self.params, &self.profile, &self.travel, &self.inputs)
    }

    /// The outputs at the current time and state.
    pub fn outputs(&self) -> Outputs {
        self.outputs_in(self.regime_at(self.time))
    }

    /// The outputs at the current time and state, with the forces of
    /// `regime`.
    pub fn outputs_in(&self, regime: Regime) -> Outputs {
        let road = self.road_at(self.time, regime);
        let forces = Forces::new(&self.params, &self.inputs, regime);
        let s = &self.state;
        let attitude = Attitude::of(s[1], s[2]);
        let (acc, defl) = forces.accelerations(s, attitude, &road);
        let Attitude { sth, cth, sph, cph } = attitude;
        let (x, l) = (self.params.lever_x(), self.params.lever_l());
        // Vertical acceleration of the body point ahead by x and at lateral
        // lever l: the second derivative of z + x sin(theta) + l sin(phi).
        let pitch = cth * acc[1] - sth * s[8] * s[8];
        let roll = cph * acc[2] - sph * s[9] * s[9];
        let point = |x: f64, l: f64| acc[0] + x * pitch + l * roll;
        let vel_corner: [f64; CORNERS] =
            std::array::from_fn(|i| body_point(s, attitude, x[i], l[i]).1);
        Outputs {
            z: s[0],
            theta: s[1],
            phi: s[2],
            y: [s[3], s[4], s[5], s[6]],
            acc_body: acc[0],
            acc_corner: std::array::from_fn(|i| point(x[i], l[i])),
            acc_wheel: [acc[3], acc[4], acc[5], acc[6]],
            defl,
            vel_corner,
            defl_rate: std::array::from_fn(|i| vel_corner[i] - s[10 + i]),
            road,
            // The left is at negative lateral lever, as for the left wheels.
            acc_seat: point(self.params.seat_x, -self.params.seat_y),
            rate: rate(s, &acc),
        }
    }

    /// Integrates from `time` to `time + h` by classical RK4: whole substeps of
    /// `solver_step` plus one shorter last one, each substep ending exactly at
    /// any time event it would cross.
    pub fn advance(&mut self, h: f64) -> Result<(), NonFinite> {
        self.sync_road();
        let dt = self.params.solver_step;
        let eps = self.event_tolerance();
        let start = self.time;
        let end = start + h;
        let mut t = start;
        let mut k = 0u64;
        let mut last_road = None;
        // The speed holds over the step, so the events stay where they are,
        // and the forces change only where the regime does. A step with no
        // event where `reached` could turn or a substep could end at it
        // keeps its first regime and whole substeps.
        let events = self.events();
        let eventful = events.iter().any(|&e| {
            let turns = start < e - eps && e - eps < end;
            let splits = e > start + eps && e < end - eps;
            turns || splits
        });
        let mut regime = self.regime_among(events, t);
        let mut forces = Forces::new(&self.params, &self.inputs, regime);
        let ground = Ground::new(&self.params, &self.profile, &self.travel, &self.inputs);
        while t < end - eps {
            let mut grid = start + (k + 1) as f64 * dt;
            if grid > end - eps {
                grid = end;
            }
            let event = if eventful {
                events
                    .into_iter()
                    .filter(|&e| e > t + eps && e < grid - eps)
                    .fold(f64::INFINITY, f64::min)
            } else {
                f64::INFINITY
            };
            let target = if event.is_finite() {
                event
            } else {
                k += 1;
                grid
            };
            if eventful {
                let now = self.regime_among(events, t);
                if now != regime {
                    regime = now;
                    forces = Forces::new(&self.params, &self.inputs, regime);
                }
            }
            let road = |t: f64| ground.at(t, regime);
            let (state, reached) =
                rk4(&self.state, t, target - t, &forces, regime, road, last_road);
            self.state = state;
            last_road = Some(reached);
            t = target;
            if !self.state.iter().all(|v| v.is_finite()) {
                self.time = t;
                return Err(NonFinite { time: t });
            }
        }
        self.time = end;
        Ok(())
    }
}

/// One RK4 step from state `s0` at `t0` with the `forces` of `regime`, that
/// of `t0`, on the road `road` gives; the caller guarantees no event inside
/// (t0, t0 + h). `last` is the road at the end of the substep before: this
/// one's start when neither the instant nor the regime differs, which saves
/// two of a substep's six sines, bit for bit. The instants are compared
/// rather than assumed equal: `t0 + (t1 - t0)` is `t1` when the difference
/// is exact, which rounding does not promise.
#[inline]
fn rk4(
    s0: &[f64; STATES],
    t0: f64,
    h: f64,
    forces: &Forces,
    regime: Regime,
    road: impl Fn(f64) -> [f64; CORNERS],
    last: Option<RoadAt>,
) -> ([f64; STATES], RoadAt) {
    let road0 = match last {
        Some(r) if r.time == t0 && r.regime == regime => r.heights,
        _ => road(t0),
    };
    let road_mid = road(t0 + 0.5 * h);
    let road1 = road(t0 + h);
    let f = |s: &[f64; STATES], road: &[f64; CORNERS]| {
        let attitude = Attitude::of(s[1], s[2]);
        rate(s, &forces.accelerations(s, attitude, road).0)
    };
    let axpy = |a: f64, k: &[f64; STATES]| std::array::from_fn(|i| s0[i] + a * k[i]);
    let k1 = f(s0, &road0);
    let k2 = f(&axpy(0.5 * h, &k1), &road_mid);
    let k3 = f(&axpy(0.5 * h, &k2), &road_mid);
    let k4 = f(&axpy(h, &k3), &road1);
    let state = std::array::from_fn(|i| s0[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
    let reached = RoadAt {
        time: t0 + h,
        regime,
        heights: road1,
    };
    (state, reached)
}

/// The road under the wheels, the `road_ext` inputs added, while the speed
/// and the inputs hold.
struct Ground<'a> {
    /// The built-in road, if it is under the wheels.
    built_in: Option<Reader<'a>>,
    road_ext: [f64; CORNERS],
}

impl<'a> Ground<'a> {
    fn new(p: &Params, profile: &'a Profile, travel: &Travel, inputs: &Inputs) -> Self {
        Ground {
            built_in: p
                .built_in_road
                .then(|| profile.reader(&p.road, travel, p.wheelbase())),
            road_ext: inputs.road_ext,
        }
    }

    /// Road height under each wheel at `t`, with the steps of `regime`.
    #[inline]
    fn at(&self, t: f64, regime: Regime) -> [f64; CORNERS] {
        let built_in = match &self.built_in {
            Some(reader) => reader.heights(t, [regime.front_step, regime.rear_step]),
            None => [0.0; CORNERS],
        };
        std::array::from_fn(|i| built_in[i] + self.road_ext[i])
    }
}

/// The road under the wheels at `time`, with the steps of `regime`.
#[derive(Clone, Copy)]
struct RoadAt {
    time: f64,
    regime: Regime,
    heights: [f64; CORNERS],
}

/// Newton's method's most steps towards the static equilibrium; it takes
/// a handful from a car at rest.
const NEWTON_ITERATIONS: usize = 100;
/// A Newton step this small (m, rad) is the equilibrium to rounding.
const SETTLED: f64 = 1e-13;

fn no_equilibrium() -> String {
    "the body has no static equilibrium on its springs (too few of k1..k4 above 0 to hold its \
     heave, pitch and roll); set start_on_road = false to start from zero"
        .into()
}

/// The time derivative of state `s` whose accelerations are `acc`.
#[inline]
fn rate(s: &[f64; STATES], acc: &[f64; DOF]) -> [f64; STATES] {
    let mut ds = [0.0; STATES];
    ds[..DOF].copy_from_slice(&s[DOF..]);
    ds[DOF..].copy_from_slice(acc);
    ds
}

/// The sines and cosines of a state's pitch and roll, worked out once per
/// state: the forces and the outputs both need them.
#[derive(Clone, Copy)]
struct Attitude {
    sth: f64,
    cth: f64,
    sph: f64,
    cph: f64,
}

impl Attitude {
    #[inline]
    fn of(pitch: f64, roll: f64) -> Self {
        let (sth, cth) = pitch.sin_cos();
        let (sph, cph) = roll.sin_cos();
        Attitude { sth, cth, sph, cph }
    }
}

/// Height and vertical velocity of the body point ahead by `x` and at
/// lateral lever `l`, in state `s` of attitude `a`.
#[inline]
fn body_point(s: &[f64; STATES], a: Attitude, x: f64, l: f64) -> (f64, f64) {
    let Attitude { sth, cth, sph, cph } = a;
    (
        s[0] + x * sth + l * sph,
        s[7] + x * cth * s[8] + l * cph * s[9],
    )
}

/// The force laws with the constants of one regime resolved.
struct Forces {
    x: [f64; CORNERS],
    l: [f64; CORNERS],
    k: [f64; CORNERS],
    kn: [f64; CORNERS],
    be: [f64; CORNERS],
    bc: [f64; CORNERS],
    kt: [f64; CORNERS],
    inv_wheel_mass: [f64; CORNERS],
    inv_body_mass: f64,
    inv_pitch_inertia: f64,
    inv_roll_inertia: f64,
    force: [f64; CORNERS],
}

impl Forces {
    fn new(p: &Params, inputs: &Inputs, regime: Regime) -> Self {
        let (mut k, mut kn, mut kt) = (p.k, p.kn, p.kt);
        let (mut be, mut bc) = (p.be, p.bc);
        if regime.faulted {
            let (keep, i) = (1.0 - p.fault.reduction, p.fault.corner);
            match p.fault.component {
                Component::Spring => {
                    k[i] *= keep;
                    kn[i] *= keep;
                }
                Component::Damper => {
                    be[i] *= keep;
                    bc[i] *= keep;
                }
                Component::Tyre => kt[i] *= keep,
            }
        }
        Forces {
            x: p.lever_x(),
            l: p.lever_l(),
            k,
            kn,
            be,
            bc,
            kt,
            inv_wheel_mass: p.wheel_mass.map(|m| 1.0 / m),
            inv_body_mass: 1.0 / p.body_mass,
            inv_pitch_inertia: 1.0 / p.pitch_inertia,
            inv_roll_inertia: 1.0 / p.roll_inertia,
            force: inputs.force,
        }
    }

    /// The force of corner `i`'s spring at deflection `d` (Eq. 1-9's
    /// linear plus cubic law).
    #[inline]
    fn spring(&self, i: usize, d: f64) -> f64 {
        self.k[i] * d + self.kn[i] * d * d * d
    }

    /// The heave force and the pitch and roll moments on a body at rest at
    /// `[z, theta, phi]` with its wheels at `wheels` (no velocity, so no
    /// damping), and their derivatives in `[z, theta, phi]`: the body stands
    /// in static equilibrium where they vanish.
    fn on_body(
        &self,
        body: &[f64; 3],
        wheels: &[f64; CORNERS],
    ) -> (SVector<f64, 3>, SMatrix<f64, 3, 3>) {
        let Attitude { sth, cth, sph, cph } = Attitude::of(body[1], body[2]);
        let mut force = SVector::<f64, 3>::zeros();
        let mut stiffness = SMatrix::<f64, 3, 3>::zeros();
        for (i, wheel) in wheels.iter().enumerate() {
            let d = body[0] + self.x[i] * sth + self.l[i] * sph - wheel;
            let spring = self.spring(i, d);
            let tangent = self.k[i] + 3.0 * self.kn[i] * d * d;
            // Where the spring pulls the body, and how its deflection moves
            // with the body.
            let arms = SVector::<f64, 3>::new(1.0, self.x[i], self.l[i]);
            let moves = SVector::<f64, 3>::new(1.0, self.x[i] * cth, self.l[i] * cph);
            force += arms * (self.force[i] - spring);
            stiffness -= arms * moves.transpose() * tangent;
        }
        (force, stiffness)
    }

    /// Generalised accelerations `[z'', theta'', phi'', y1''..y4'']` and the
    /// suspension deflections in state `s` of attitude `attitude`, from Eq.
    /// 1-9.
    #[inline]
    fn accelerations(
        &self,
        s: &[f64; STATES],
        attitude: Attitude,
        road: &[f64; CORNERS],
    ) -> ([f64; DOF], [f64; CORNERS]) {
        let mut acc = [0.0; DOF];
        let mut defl = [0.0; CORNERS];
        let (mut heave, mut pitch, mut roll) = (0.0, 0.0, 0.0);
        for i in 0..CORNERS {
            let (body, body_rate) = body_point(s, attitude, self.x[i], self.l[i]);
            let d = body - s[3 + i];
            let rate = body_rate - s[10 + i];
            let spring = self.spring(i, d);
            let damper = if rate > 0.0 { self.be[i] } else { self.bc[i] } * rate;
            let on_body = self.force[i] - spring - damper;
            heave += on_body;
            pitch += self.x[i] * on_body;
            roll += self.l[i] * on_body;
            let tyre = self.kt[i] * (s[3 + i] - road[i]);
            acc[3 + i] = (spring + damper - tyre - self.force[i]) * self.inv_wheel_mass[i];
            defl[i] = d;
        }
        acc[0] = heave * self.inv_body_mass;
        acc[1] = attitude.cth * pitch * self.inv_pitch_inertia;
        acc[2] = attitude.cph * roll * self.inv_roll_inertia;
        (acc, defl)
    }
}
