//! The car as an FMU: the variable table that joins the physics of
//! [`crate::model`] to the FMI glue of `fmu_export`. Names follow Table 1
//! of the paper. Value references: parameters from 0, inputs from 100,
//! outputs from 200, the velocities (continuous states that are not
//! outputs) from 300 and the state derivatives from 310, in state order.

use std::cell::OnceCell;

use crate::model::{Car, Component, MAX_SUBSTEPS, Outputs, Regime, STATES};
use fmu_export::{Model, ModelInfo, StepLimits, Unit, si};

/// The car plus a cache of its outputs, so that reading 24 outputs after a
/// step evaluates the model once, not 24 times.
#[derive(Default)]
pub struct Suspension {
    pub car: Car,
    /// Model Exchange: the regime as of the last event mode, held while the
    /// importer's solver integrates up to the next event. `None` (a
    /// Co-Simulation run): the time says.
    held: Option<Regime>,
    /// Borrowed, not copied, by each output's getter.
    cache: OnceCell<Outputs>,
}

/// A copy starts with no outputs cached: the glue copies the car to save an
/// FMU state and before a set, to put it back if the set breaks, and the
/// copy's outputs are made again only if it is.
impl Clone for Suspension {
    fn clone(&self) -> Self {
        Suspension {
            car: self.car.clone(),
            held: self.held,
            cache: OnceCell::new(),
        }
    }
}

impl Suspension {
    pub fn outputs(&self) -> &Outputs {
        self.cache
            .get_or_init(|| self.car.outputs_in(self.regime()))
    }

    fn regime(&self) -> Regime {
        self.held
            .unwrap_or_else(|| self.car.regime_at(self.car.time))
    }

    /// Tells `event` of each time event passed between regimes `before`
    /// and `after`.
    fn announce(&self, before: Regime, after: Regime, event: &mut dyn FnMut(String)) {
        if before == after {
            return;
        }
        let newly = |was: bool, is: bool| is && !was;
        let p = &self.car.params;
        let fault = p.fault.time;
        if p.fault.reduction > 0.0 && newly(before.faulted, after.faulted) {
            event(format!(
                "t = {fault} s: the {} of corner {} weakens (fault_reduction = {})",
                p.fault.component.name(),
                p.fault.corner + 1,
                p.fault.reduction
            ));
        }
        let reached = [
            newly(before.front_step, after.front_step),
            newly(before.rear_step, after.rear_step),
        ];
        for message in p.road.step_events(&self.car.travel, p.wheelbase(), reached) {
            event(message);
        }
    }

    /// Called after anything changes: the outputs are stale, and the road's
    /// roughness must follow its parameters.
    fn touch(&mut self) {
        self.cache.take();
        self.car.sync_road();
    }
}

/// The latest time a time parameter may name, s: about four months.
const MAX_TIME: f64 = 1e7;

fmu_export::variables! {
    static VARIABLES: [Suspension] as s, then { s.touch() };

    /// Body (sprung) mass
    parameter M #0 (unit = "kg", min = 1e-3, max = 1e5) = s.car.params.body_mass;
    /// Unsprung mass, front left
    parameter m1 #1 (unit = "kg", min = 1e-3, max = 1e4) = s.car.params.wheel_mass[0];
    /// Unsprung mass, front right
    parameter m2 #2 (unit = "kg", min = 1e-3, max = 1e4) = s.car.params.wheel_mass[1];
    /// Unsprung mass, rear left
    parameter m3 #3 (unit = "kg", min = 1e-3, max = 1e4) = s.car.params.wheel_mass[2];
    /// Unsprung mass, rear right
    parameter m4 #4 (unit = "kg", min = 1e-3, max = 1e4) = s.car.params.wheel_mass[3];
    /// Roll inertia of the body
    parameter Ix #5 (unit = "kg.m2", min = 1e-3, max = 1e6) = s.car.params.roll_inertia;
    /// Pitch inertia of the body
    parameter Iy #6 (unit = "kg.m2", min = 1e-3, max = 1e6) = s.car.params.pitch_inertia;
    /// Linear spring stiffness, front left
    parameter k1 #7 (unit = "N/m", min = 0.0, max = 1e8) = s.car.params.k[0];
    /// Linear spring stiffness, front right
    parameter k2 #8 (unit = "N/m", min = 0.0, max = 1e8) = s.car.params.k[1];
    /// Linear spring stiffness, rear left
    parameter k3 #9 (unit = "N/m", min = 0.0, max = 1e8) = s.car.params.k[2];
    /// Linear spring stiffness, rear right
    parameter k4 #10 (unit = "N/m", min = 0.0, max = 1e8) = s.car.params.k[3];
    /// Cubic spring stiffness, front left
    parameter kn1 #11 (unit = "N/m3", min = 0.0, max = 1e12) = s.car.params.kn[0];
    /// Cubic spring stiffness, front right
    parameter kn2 #12 (unit = "N/m3", min = 0.0, max = 1e12) = s.car.params.kn[1];
    /// Cubic spring stiffness, rear left
    parameter kn3 #13 (unit = "N/m3", min = 0.0, max = 1e12) = s.car.params.kn[2];
    /// Cubic spring stiffness, rear right
    parameter kn4 #14 (unit = "N/m3", min = 0.0, max = 1e12) = s.car.params.kn[3];
    /// Damping in extension (deflection rate > 0), front left
    parameter be1 #15 (unit = "N.s/m", min = 0.0, max = 1e6) = s.car.params.be[0];
    /// Damping in extension (deflection rate > 0), front right
    parameter be2 #41 (unit = "N.s/m", min = 0.0, max = 1e6) = s.car.params.be[1];
    /// Damping in extension (deflection rate > 0), rear left
    parameter be3 #42 (unit = "N.s/m", min = 0.0, max = 1e6) = s.car.params.be[2];
    /// Damping in extension (deflection rate > 0), rear right
    parameter be4 #43 (unit = "N.s/m", min = 0.0, max = 1e6) = s.car.params.be[3];
    /// Damping in compression (deflection rate <= 0), front left
    parameter bc1 #16 (unit = "N.s/m", min = 0.0, max = 1e6) = s.car.params.bc[0];
    /// Damping in compression (deflection rate <= 0), front right
    parameter bc2 #44 (unit = "N.s/m", min = 0.0, max = 1e6) = s.car.params.bc[1];
    /// Damping in compression (deflection rate <= 0), rear left
    parameter bc3 #45 (unit = "N.s/m", min = 0.0, max = 1e6) = s.car.params.bc[2];
    /// Damping in compression (deflection rate <= 0), rear right
    parameter bc4 #46 (unit = "N.s/m", min = 0.0, max = 1e6) = s.car.params.bc[3];
    /// Tyre stiffness, front left
    parameter kt1 #17 (unit = "N/m", min = 0.0, max = 1e8) = s.car.params.kt[0];
    /// Tyre stiffness, front right
    parameter kt2 #18 (unit = "N/m", min = 0.0, max = 1e8) = s.car.params.kt[1];
    /// Tyre stiffness, rear left
    parameter kt3 #19 (unit = "N/m", min = 0.0, max = 1e8) = s.car.params.kt[2];
    /// Tyre stiffness, rear right
    parameter kt4 #20 (unit = "N/m", min = 0.0, max = 1e8) = s.car.params.kt[3];
    /// Centre of gravity to front axle
    parameter a #21 (unit = "m", min = 0.0, max = 10.0) = s.car.params.a;
    /// Centre of gravity to rear axle
    parameter b #22 (unit = "m", min = 0.0, max = 10.0) = s.car.params.b;
    /// Centre of gravity to left wheels
    parameter c #23 (unit = "m", min = 0.0, max = 10.0) = s.car.params.c;
    /// Centre of gravity to right wheels
    parameter d #24 (unit = "m", min = 0.0, max = 10.0) = s.car.params.d;
    /// Corner whose spring or damper weakens: 1 front left, 2 front right, 3 rear left, 4 rear
    /// right
    parameter fault_corner #26 (min = 1.0, max = 4.0): i32 = s.car.params.fault.corner as i32 + 1,
        set(v) { s.car.params.fault.corner = (v - 1) as usize };
    /// What weakens: 1 the spring (k and kn), 2 the damper (be and bc), 3 the tyre (kt)
    parameter fault_component #40 (min = 1.0, max = Component::ALL.len() as f64): i32 =
        s.car.params.fault.component.code(),
        // The range admits the codes of Component::ALL only.
        set(v) {
            s.car.params.fault.component =
                Component::from_code(v).unwrap_or(Component::Spring)
        };
    /// Fraction of the spring's k and kn, the damper's be and bc, or the tyre's kt lost from
    /// fault_time on
    parameter fault_reduction #27 (unit = "1", min = 0.0, max = 1.0) = s.car.params.fault.reduction;
    /// Instant the fault appears
    parameter fault_time #28 (unit = "s", min = 0.0, max = MAX_TIME) = s.car.params.fault.time;
    /// Amplitude of the sine road
    parameter road_amplitude #29 (unit = "m", min = 0.0, max = 1.0) = s.car.params.road.amplitude;
    /// Wavelength of the sine road
    parameter road_wavelength #30 (unit = "m", min = 0.01, max = 1e4) =
        s.car.params.road.wavelength;
    /// Height of the road step (negative: a step down)
    parameter step_height #31 (unit = "m", min = -1.0, max = 1.0) = s.car.params.road.step_height;
    /// Instant the front wheels reach the step; the rear ones meet it a + b further along the road
    parameter step_time #32 (unit = "s", min = 0.0, max = MAX_TIME) = s.car.params.road.step_time;
    /// Fixed internal RK4 step
    // At most 1 s, which the road and the wheel hop need resolved; at least
    // 1 us, below which a second takes a million substeps.
    parameter solver_step #33 (unit = "s", min = 1e-6, max = 1.0) = s.car.params.solver_step;
    /// ISO 8608 roughness added to the road: 0 none, 1..8 classes A-H (Gd(n0) = 16e-6 *
    /// 4^(class - 1) m3)
    parameter road_class #34 (min = 0.0, max = 8.0): i32 = s.car.params.road.class;
    /// ISO 8608 roughness by its displacement PSD at n0 = 0.1 cycles/m, used when road_class = 0;
    /// 0: none
    parameter road_gd0 #35 (unit = "m3", min = 0.0, max = 1.0) = s.car.params.road.gd0;
    /// Seed of the roughness' random phases; the left and right tracks are independent
    parameter road_seed #36: i32 = s.car.params.road.seed as u32 as i32,
        set(v) { s.car.params.road.seed = v as u32 as u64 };
    /// Whether the built-in road (sine, step, roughness) is under the wheels; false: only the
    /// road_ext inputs, a road from outside
    parameter road_built_in #39: bool = s.car.params.built_in_road;
    /// Whether the run starts at rest on the road, with no drop onto it: every wheel on the road
    /// under it, the body in static equilibrium on its springs; false (the paper's runs): every
    /// state zero, a car dropped onto the road
    parameter start_on_road #47: bool = s.car.params.start_on_road;
    /// Time the car drives the road before the run starts, from its start (on the road or
    /// dropped), so that the run starts in the state of a car that has been driving; 0: none
    // At most the substeps of one call at the longest solver_step, 1 s.
    parameter run_in #48 (unit = "s", min = 0.0, max = MAX_SUBSTEPS) = s.car.params.run_in;
    /// Driver's seat ahead of the centre of gravity
    parameter seat_x #37 (unit = "m", min = -10.0, max = 10.0) = s.car.params.seat_x;
    /// Driver's seat to the left of the centre of gravity (negative: to the right)
    parameter seat_y #38 (unit = "m", min = -10.0, max = 10.0) = s.car.params.seat_y;
    /// Forward speed; the road is read at the distance travelled, the rear wheels a + b behind
    /// the front ones
    input V #108 (unit = "m/s", min = 0.1, max = 100.0) = s.car.travel.speed,
        set(v) { s.car.set_speed(v) };
    /// Added to the road height under the front-left wheel
    input road_ext1 #100 (unit = "m", min = -1.0, max = 1.0) = s.car.inputs.road_ext[0];
    /// Added to the road height under the front-right wheel
    input road_ext2 #101 (unit = "m", min = -1.0, max = 1.0) = s.car.inputs.road_ext[1];
    /// Added to the road height under the rear-left wheel
    input road_ext3 #102 (unit = "m", min = -1.0, max = 1.0) = s.car.inputs.road_ext[2];
    /// Added to the road height under the rear-right wheel
    input road_ext4 #103 (unit = "m", min = -1.0, max = 1.0) = s.car.inputs.road_ext[3];
    /// Actuator force, front left (pushes body up, wheel down)
    input f1 #104 (unit = "N", min = -1e6, max = 1e6) = s.car.inputs.force[0];
    /// Actuator force, front right
    input f2 #105 (unit = "N", min = -1e6, max = 1e6) = s.car.inputs.force[1];
    /// Actuator force, rear left
    input f3 #106 (unit = "N", min = -1e6, max = 1e6) = s.car.inputs.force[2];
    /// Actuator force, rear right
    input f4 #107 (unit = "N", min = -1e6, max = 1e6) = s.car.inputs.force[3];
    /// Body heave at the centre of gravity, up positive
    output z #200 (unit = "m") = s.outputs().z;
    /// Body pitch
    output theta #201 (unit = "rad") = s.outputs().theta;
    /// Body roll
    output phi #202 (unit = "rad") = s.outputs().phi;
    /// Unsprung height, front left
    output y1 #203 (unit = "m") = s.outputs().y[0];
    /// Unsprung height, front right
    output y2 #204 (unit = "m") = s.outputs().y[1];
    /// Unsprung height, rear left
    output y3 #205 (unit = "m") = s.outputs().y[2];
    /// Unsprung height, rear right
    output y4 #206 (unit = "m") = s.outputs().y[3];
    /// Body heave acceleration z''
    output acc_body #207 (unit = "m/s2") = s.outputs().acc_body;
    /// Sprung-mass acceleration above the front-left wheel (the paper's measured signal)
    output acc_corner1 #208 (unit = "m/s2") = s.outputs().acc_corner[0];
    /// Sprung-mass acceleration above the front-right wheel
    output acc_corner2 #209 (unit = "m/s2") = s.outputs().acc_corner[1];
    /// Sprung-mass acceleration above the rear-left wheel
    output acc_corner3 #210 (unit = "m/s2") = s.outputs().acc_corner[2];
    /// Sprung-mass acceleration above the rear-right wheel
    output acc_corner4 #211 (unit = "m/s2") = s.outputs().acc_corner[3];
    /// Unsprung-mass acceleration, front left
    output acc_wheel1 #212 (unit = "m/s2") = s.outputs().acc_wheel[0];
    /// Unsprung-mass acceleration, front right
    output acc_wheel2 #213 (unit = "m/s2") = s.outputs().acc_wheel[1];
    /// Unsprung-mass acceleration, rear left
    output acc_wheel3 #214 (unit = "m/s2") = s.outputs().acc_wheel[2];
    /// Unsprung-mass acceleration, rear right
    output acc_wheel4 #215 (unit = "m/s2") = s.outputs().acc_wheel[3];
    /// Suspension deflection D1 = body corner height - wheel height, front left
    output defl1 #216 (unit = "m") = s.outputs().defl[0];
    /// Suspension deflection, front right
    output defl2 #217 (unit = "m") = s.outputs().defl[1];
    /// Suspension deflection, rear left
    output defl3 #218 (unit = "m") = s.outputs().defl[2];
    /// Suspension deflection, rear right
    output defl4 #219 (unit = "m") = s.outputs().defl[3];
    /// Road height under the front-left wheel, input included
    output road1 #220 (unit = "m") = s.outputs().road[0];
    /// Road height under the front-right wheel, input included
    output road2 #221 (unit = "m") = s.outputs().road[1];
    /// Road height under the rear-left wheel, input included
    output road3 #222 (unit = "m") = s.outputs().road[2];
    /// Road height under the rear-right wheel, input included
    output road4 #223 (unit = "m") = s.outputs().road[3];
    /// Vertical body acceleration under the driver's seat (seat_x, seat_y), for ISO 2631-1
    output acc_seat #224 (unit = "m/s2") = s.outputs().acc_seat;
    /// Vertical velocity of the body above the wheel, front left
    output vel_corner1 #225 (unit = "m/s") = s.outputs().vel_corner[0];
    /// Vertical velocity of the body above the wheel, front right
    output vel_corner2 #226 (unit = "m/s") = s.outputs().vel_corner[1];
    /// Vertical velocity of the body above the wheel, rear left
    output vel_corner3 #227 (unit = "m/s") = s.outputs().vel_corner[2];
    /// Vertical velocity of the body above the wheel, rear right
    output vel_corner4 #228 (unit = "m/s") = s.outputs().vel_corner[3];
    /// Suspension deflection rate (body corner velocity - wheel velocity), front left
    output defl_rate1 #229 (unit = "m/s") = s.outputs().defl_rate[0];
    /// Suspension deflection rate (body corner velocity - wheel velocity), front right
    output defl_rate2 #230 (unit = "m/s") = s.outputs().defl_rate[1];
    /// Suspension deflection rate (body corner velocity - wheel velocity), rear left
    output defl_rate3 #231 (unit = "m/s") = s.outputs().defl_rate[2];
    /// Suspension deflection rate (body corner velocity - wheel velocity), rear right
    output defl_rate4 #232 (unit = "m/s") = s.outputs().defl_rate[3];
    /// Body heave velocity z' (a continuous state)
    local v_z #300 (unit = "m/s") = s.car.state[7];
    /// Body pitch rate theta' (a continuous state)
    local v_theta #301 (unit = "rad/s") = s.car.state[8];
    /// Body roll rate phi' (a continuous state)
    local v_phi #302 (unit = "rad/s") = s.car.state[9];
    /// Unsprung velocity y1', front left (a continuous state)
    local v_y1 #303 (unit = "m/s") = s.car.state[10];
    /// Unsprung velocity y2', front right (a continuous state)
    local v_y2 #304 (unit = "m/s") = s.car.state[11];
    /// Unsprung velocity y3', rear left (a continuous state)
    local v_y3 #305 (unit = "m/s") = s.car.state[12];
    /// Unsprung velocity y4', rear right (a continuous state)
    local v_y4 #306 (unit = "m/s") = s.car.state[13];
    /// Derivative of z
    local "der(z)" #310 (unit = "m/s", derivative = 200) = s.outputs().rate[0];
    /// Derivative of theta
    local "der(theta)" #311 (unit = "rad/s", derivative = 201) = s.outputs().rate[1];
    /// Derivative of phi
    local "der(phi)" #312 (unit = "rad/s", derivative = 202) = s.outputs().rate[2];
    /// Derivative of y1
    local "der(y1)" #313 (unit = "m/s", derivative = 203) = s.outputs().rate[3];
    /// Derivative of y2
    local "der(y2)" #314 (unit = "m/s", derivative = 204) = s.outputs().rate[4];
    /// Derivative of y3
    local "der(y3)" #315 (unit = "m/s", derivative = 205) = s.outputs().rate[5];
    /// Derivative of y4
    local "der(y4)" #316 (unit = "m/s", derivative = 206) = s.outputs().rate[6];
    /// Derivative of v_z
    local "der(v_z)" #317 (unit = "m/s2", derivative = 300) = s.outputs().rate[7];
    /// Derivative of v_theta
    local "der(v_theta)" #318 (unit = "rad/s2", derivative = 301) = s.outputs().rate[8];
    /// Derivative of v_phi
    local "der(v_phi)" #319 (unit = "rad/s2", derivative = 302) = s.outputs().rate[9];
    /// Derivative of v_y1
    local "der(v_y1)" #320 (unit = "m/s2", derivative = 303) = s.outputs().rate[10];
    /// Derivative of v_y2
    local "der(v_y2)" #321 (unit = "m/s2", derivative = 304) = s.outputs().rate[11];
    /// Derivative of v_y3
    local "der(v_y3)" #322 (unit = "m/s2", derivative = 305) = s.outputs().rate[12];
    /// Derivative of v_y4
    local "der(v_y4)" #323 (unit = "m/s2", derivative = 306) = s.outputs().rate[13];
}

static UNITS: &[Unit] = &[
    si::ONE,
    si::KG,
    si::KG_M2,
    si::M,
    si::M3,
    si::M_PER_S,
    si::M_PER_S2,
    si::N,
    si::N_PER_M,
    si::N_PER_M3,
    si::N_S_PER_M,
    si::RAD,
    si::RAD_PER_S,
    si::RAD_PER_S2,
    si::S,
];

impl Model for Suspension {
    const INFO: ModelInfo = ModelInfo {
        model_name: "suspension",
        model_identifier: "suspension",
        description: "Nonlinear 7-DOF full-car suspension with a spring, damper or tyre fault (Table 1 of the paper)",
        version: env!("CARGO_PKG_VERSION"),
        events: "Time events: the fault appears, a wheel reaches the road step",
        units: UNITS,
        default_experiment: (0.0, 40.0, 0.01),
    };

    fn step_limits(&self) -> StepLimits {
        StepLimits {
            resolution: self.car.event_tolerance(),
            longest: MAX_SUBSTEPS * self.car.params.solver_step,
        }
    }

    fn validate(&self) -> Result<(), String> {
        self.car.validate()
    }

    fn start(&mut self) -> Result<(), String> {
        let started = self.car.start();
        self.touch();
        started
    }

    fn do_step(&mut self, time: f64, h: f64, event: &mut dyn FnMut(String)) -> Result<(), String> {
        self.car.time = time;
        let before = self.car.regime_at(time);
        // `advance` follows the road's parameters.
        let result = self.car.advance(h).map_err(|e| e.to_string());
        let after = self.car.regime_at(self.car.time);
        self.announce(before, after, event);
        // Made here, written over the last step's in place, rather than on
        // the first read, which moves them into the cache twice: the glue
        // reads them after every step.
        let regime = self.held.unwrap_or(after);
        match self.cache.get_mut() {
            Some(outputs) => *outputs = self.car.outputs_in(regime),
            None => self.cache = OnceCell::from(self.car.outputs_in(regime)),
        }
        result
    }

    fn set_continuous_states(&mut self, states: &[f64]) -> Result<(), String> {
        self.car.state = states
            .try_into()
            .map_err(|_| format!("expected {STATES} states, got {}", states.len()))?;
        self.cache.take();
        Ok(())
    }

    fn set_time(&mut self, time: f64) {
        self.car.time = time;
        self.cache.take();
    }

    fn next_time_event(&self) -> Option<f64> {
        self.car.next_event(self.regime())
    }

    fn update_discrete_states(&mut self, event: &mut dyn FnMut(String)) {
        let now = self.car.regime_at(self.car.time);
        self.announce(self.regime(), now, event);
        self.held = Some(now);
        self.cache.take();
    }

    /// The 14 states, where the car is along the road and the regime held
    /// (-1: none; else 4 faulted + 2 front step + 1 rear step).
    fn hidden_state(&self, into: &mut Vec<f64>) {
        let held = self.held.map_or(-1.0, |r| {
            f64::from(4 * u8::from(r.faulted) + 2 * u8::from(r.front_step) + u8::from(r.rear_step))
        });
        into.extend_from_slice(&self.car.state);
        into.extend_from_slice(&self.car.travel.hidden());
        into.push(held);
    }

    fn set_hidden_state(&mut self, values: &[f64]) -> Result<(), String> {
        let expected = STATES + 3 + 1;
        if values.len() != expected {
            return Err(format!(
                "expected {expected} numbers ({STATES} states, travel, regime), got {}",
                values.len()
            ));
        }
        if !values.iter().all(|v| v.is_finite()) {
            return Err("non-finite state or travel".into());
        }
        let (state, rest) = values.split_at(STATES);
        let (travel, held) = rest.split_at(3);
        let held = match held[0] {
            -1.0 => None,
            code if code.fract() == 0.0 && (0.0..8.0).contains(&code) => {
                let bits = code as u8;
                Some(Regime {
                    faulted: bits & 4 != 0,
                    front_step: bits & 2 != 0,
                    rear_step: bits & 1 != 0,
                })
            }
            code => return Err(format!("{code} is not a regime")),
        };
        self.car.state = state.try_into().expect("length checked");
        self.car
            .travel
            .set_hidden(travel.try_into().expect("length checked"));
        self.held = held;
        self.touch();
        Ok(())
    }
}
