//! The car as an FMU: the variable table that joins the physics of
//! [`crate::model`] to the FMI glue of `fmi2_export`. Names follow Table 1
//! of the paper. Value references: parameters from 0, inputs
//! from 100, outputs from 200.

use std::cell::OnceCell;

use crate::model::{Car, Component, MAX_SUBSTEPS, Outputs, STATES};
use fmi2_export::{Causality, Model, ModelInfo, StepLimits, Unit, Variable, si};

/// The car plus a cache of its outputs, so that reading 24 outputs after a
/// step evaluates the model once, not 24 times.
#[derive(Default)]
pub struct Suspension {
    pub car: Car,
    /// Borrowed, not copied, by each output's getter.
    cache: OnceCell<Outputs>,
}

/// A copy starts with no outputs cached: the glue copies the car before
/// every step, to put it back if the step breaks, and the copy's outputs
/// are made again only if it is.
impl Clone for Suspension {
    fn clone(&self) -> Self {
        Suspension {
            car: self.car.clone(),
            cache: OnceCell::new(),
        }
    }
}

impl Suspension {
    pub fn outputs(&self) -> &Outputs {
        self.cache.get_or_init(|| self.car.outputs())
    }

    /// Called after anything changes: the outputs are stale, and the road's
    /// roughness must follow its parameters.
    fn touch(&mut self) {
        self.cache.take();
        self.car.sync_road();
    }
}

macro_rules! parameter {
    ($name:literal, $vr:literal, $unit:literal, $desc:literal, $($field:tt)+) => {
        Variable::real(
            $name,
            $vr,
            Causality::Parameter,
            $unit,
            $desc,
            |s: &Suspension| s.car.$($field)+,
            Some(|s: &mut Suspension, v| {
                s.car.$($field)+ = v;
                s.touch();
            }),
        )
    };
}

macro_rules! input {
    ($name:literal, $vr:literal, $unit:literal, $desc:literal, $($field:tt)+) => {
        Variable::real(
            $name,
            $vr,
            Causality::Input,
            $unit,
            $desc,
            |s: &Suspension| s.car.inputs.$($field)+,
            Some(|s: &mut Suspension, v| {
                s.car.inputs.$($field)+ = v;
                s.touch();
            }),
        )
    };
}

macro_rules! output {
    ($name:literal, $vr:literal, $unit:literal, $desc:literal, $($field:tt)+) => {
        Variable::real(
            $name,
            $vr,
            Causality::Output,
            $unit,
            $desc,
            |s: &Suspension| s.outputs().$($field)+,
            None,
        )
    };
}

const NONNEGATIVE: Option<f64> = Some(0.0);
/// The latest time a time parameter may name, s: about four months.
const MAX_TIME: f64 = 1e7;

static VARIABLES: &[Variable<Suspension>] = &[
    parameter!("M", 0, "kg", "Body (sprung) mass", params.body_mass)
    .range(Some(1e-3), Some(1e5)),
    parameter!(
        "m1",
        1,
        "kg",
        "Unsprung mass, front left",
        params.wheel_mass[0]
    )
    .range(Some(1e-3), Some(1e4)),
    parameter!(
        "m2",
        2,
        "kg",
        "Unsprung mass, front right",
        params.wheel_mass[1]
    )
    .range(Some(1e-3), Some(1e4)),
    parameter!(
        "m3",
        3,
        "kg",
        "Unsprung mass, rear left",
        params.wheel_mass[2]
    )
    .range(Some(1e-3), Some(1e4)),
    parameter!(
        "m4",
        4,
        "kg",
        "Unsprung mass, rear right",
        params.wheel_mass[3]
    )
    .range(Some(1e-3), Some(1e4)),
    parameter!(
        "Ix",
        5,
        "kg.m2",
        "Roll inertia of the body",
        params.roll_inertia
    )
    .range(Some(1e-3), Some(1e6)),
    parameter!(
        "Iy",
        6,
        "kg.m2",
        "Pitch inertia of the body",
        params.pitch_inertia
    )
    .range(Some(1e-3), Some(1e6)),
    parameter!(
        "k1",
        7,
        "N/m",
        "Linear spring stiffness, front left",
        params.k[0]
    )
    .range(NONNEGATIVE, Some(1e8)),
    parameter!(
        "k2",
        8,
        "N/m",
        "Linear spring stiffness, front right",
        params.k[1]
    )
    .range(NONNEGATIVE, Some(1e8)),
    parameter!(
        "k3",
        9,
        "N/m",
        "Linear spring stiffness, rear left",
        params.k[2]
    )
    .range(NONNEGATIVE, Some(1e8)),
    parameter!(
        "k4",
        10,
        "N/m",
        "Linear spring stiffness, rear right",
        params.k[3]
    )
    .range(NONNEGATIVE, Some(1e8)),
    parameter!(
        "kn1",
        11,
        "N/m3",
        "Cubic spring stiffness, front left",
        params.kn[0]
    )
    .range(NONNEGATIVE, Some(1e12)),
    parameter!(
        "kn2",
        12,
        "N/m3",
        "Cubic spring stiffness, front right",
        params.kn[1]
    )
    .range(NONNEGATIVE, Some(1e12)),
    parameter!(
        "kn3",
        13,
        "N/m3",
        "Cubic spring stiffness, rear left",
        params.kn[2]
    )
    .range(NONNEGATIVE, Some(1e12)),
    parameter!(
        "kn4",
        14,
        "N/m3",
        "Cubic spring stiffness, rear right",
        params.kn[3]
    )
    .range(NONNEGATIVE, Some(1e12)),
    parameter!(
        "be1",
        15,
        "N.s/m",
        "Damping in extension (deflection rate > 0), front left",
        params.be[0]
    )
    .range(NONNEGATIVE, Some(1e6)),
    parameter!(
        "be2",
        41,
        "N.s/m",
        "Damping in extension (deflection rate > 0), front right",
        params.be[1]
    )
    .range(NONNEGATIVE, Some(1e6)),
    parameter!(
        "be3",
        42,
        "N.s/m",
        "Damping in extension (deflection rate > 0), rear left",
        params.be[2]
    )
    .range(NONNEGATIVE, Some(1e6)),
    parameter!(
        "be4",
        43,
        "N.s/m",
        "Damping in extension (deflection rate > 0), rear right",
        params.be[3]
    )
    .range(NONNEGATIVE, Some(1e6)),
    parameter!(
        "bc1",
        16,
        "N.s/m",
        "Damping in compression (deflection rate <= 0), front left",
        params.bc[0]
    )
    .range(NONNEGATIVE, Some(1e6)),
    parameter!(
        "bc2",
        44,
        "N.s/m",
        "Damping in compression (deflection rate <= 0), front right",
        params.bc[1]
    )
    .range(NONNEGATIVE, Some(1e6)),
    parameter!(
        "bc3",
        45,
        "N.s/m",
        "Damping in compression (deflection rate <= 0), rear left",
        params.bc[2]
    )
    .range(NONNEGATIVE, Some(1e6)),
    parameter!(
        "bc4",
        46,
        "N.s/m",
        "Damping in compression (deflection rate <= 0), rear right",
        params.bc[3]
    )
    .range(NONNEGATIVE, Some(1e6)),
    parameter!("kt1", 17, "N/m", "Tyre stiffness, front left", params.kt[0])
    .range(NONNEGATIVE, Some(1e8)),
    parameter!(
        "kt2",
        18,
        "N/m",
        "Tyre stiffness, front right",
        params.kt[1]
    )
    .range(NONNEGATIVE, Some(1e8)),
    parameter!("kt3", 19, "N/m", "Tyre stiffness, rear left", params.kt[2])
    .range(NONNEGATIVE, Some(1e8)),
    parameter!("kt4", 20, "N/m", "Tyre stiffness, rear right", params.kt[3])
    .range(NONNEGATIVE, Some(1e8)),
    parameter!("a", 21, "m", "Centre of gravity to front axle", params.a)
    .range(NONNEGATIVE, Some(10.0)),
    parameter!("b", 22, "m", "Centre of gravity to rear axle", params.b)
    .range(NONNEGATIVE, Some(10.0)),
    parameter!("c", 23, "m", "Centre of gravity to left wheels", params.c)
    .range(NONNEGATIVE, Some(10.0)),
    parameter!("d", 24, "m", "Centre of gravity to right wheels", params.d)
    .range(NONNEGATIVE, Some(10.0)),
    Variable::integer(
        "fault_corner",
        26,
        Causality::Parameter,
        "Corner whose spring or damper weakens: 1 front left, 2 front right, 3 rear left, 4 rear right",
        |s: &Suspension| s.car.params.fault.corner as i32 + 1,
        Some(|s: &mut Suspension, v| {
            s.car.params.fault.corner = (v - 1) as usize;
            s.touch();
        }),
    )
    .range(Some(1.0), Some(4.0)),
    Variable::integer(
        "fault_component",
        40,
        Causality::Parameter,
        "What weakens: 1 the spring (k and kn), 2 the damper (be and bc), 3 the tyre (kt)",
        |s: &Suspension| s.car.params.fault.component.code(),
        Some(|s: &mut Suspension, v| {
            // The range admits the codes of Component::ALL only.
            s.car.params.fault.component = Component::from_code(v).unwrap_or(Component::Spring);
            s.touch();
        }),
    )
    .range(Some(1.0), Some(Component::ALL.len() as f64)),
    parameter!(
        "fault_reduction",
        27,
        "1",
        "Fraction of the spring's k and kn, the damper's be and bc, or the tyre's kt lost from fault_time on",
        params.fault.reduction
    )
    .range(Some(0.0), Some(1.0)),
    parameter!(
        "fault_time",
        28,
        "s",
        "Instant the fault appears",
        params.fault.time
    )
    .range(NONNEGATIVE, Some(MAX_TIME)),
    parameter!(
        "road_amplitude",
        29,
        "m",
        "Amplitude of the sine road",
        params.road.amplitude
    )
    .range(NONNEGATIVE, Some(1.0)),
    parameter!(
        "road_wavelength",
        30,
        "m",
        "Wavelength of the sine road",
        params.road.wavelength
    )
    .range(Some(0.01), Some(1e4)),
    parameter!(
        "step_height",
        31,
        "m",
        "Height of the road step (negative: a step down)",
        params.road.step_height
    )
    .range(Some(-1.0), Some(1.0)),
    parameter!(
        "step_time",
        32,
        "s",
        "Instant the front wheels reach the step; the rear ones meet it a + b further along the road",
        params.road.step_time
    )
    .range(NONNEGATIVE, Some(MAX_TIME)),
    parameter!(
        "solver_step",
        33,
        "s",
        "Fixed internal RK4 step",
        params.solver_step
    )
    // At most 1 s, which the road and the wheel hop need resolved; at least
    // 1 us, below which a second takes a million substeps.
    .range(Some(1e-6), Some(1.0)),
    Variable::integer(
        "road_class",
        34,
        Causality::Parameter,
        "ISO 8608 roughness added to the road: 0 none, 1..8 classes A-H (Gd(n0) = 16e-6 * 4^(class - 1) m3)",
        |s: &Suspension| s.car.params.road.class,
        Some(|s: &mut Suspension, v| {
            s.car.params.road.class = v;
            s.touch();
        }),
    )
    .range(Some(0.0), Some(8.0)),
    parameter!(
        "road_gd0",
        35,
        "m3",
        "ISO 8608 roughness by its displacement PSD at n0 = 0.1 cycles/m, used when road_class = 0; 0: none",
        params.road.gd0
    )
    .range(NONNEGATIVE, Some(1.0)),
    Variable::integer(
        "road_seed",
        36,
        Causality::Parameter,
        "Seed of the roughness' random phases; the left and right tracks are independent",
        |s: &Suspension| s.car.params.road.seed as u32 as i32,
        Some(|s: &mut Suspension, v| {
            s.car.params.road.seed = v as u32 as u64;
            s.touch();
        }),
    ),
    Variable::boolean(
        "road_built_in",
        39,
        Causality::Parameter,
        "Whether the built-in road (sine, step, roughness) is under the wheels; false: only the road_ext inputs, a road from outside",
        |s: &Suspension| s.car.params.built_in_road,
        Some(|s: &mut Suspension, v| {
            s.car.params.built_in_road = v;
            s.touch();
        }),
    ),
    parameter!(
        "seat_x",
        37,
        "m",
        "Driver's seat ahead of the centre of gravity",
        params.seat_x
    )
    .range(Some(-10.0), Some(10.0)),
    parameter!(
        "seat_y",
        38,
        "m",
        "Driver's seat to the left of the centre of gravity (negative: to the right)",
        params.seat_y
    )
    .range(Some(-10.0), Some(10.0)),
    Variable::real(
        "V",
        108,
        Causality::Input,
        "m/s",
        "Forward speed; the road is read at the distance travelled, the rear wheels a + b behind the front ones",
        |s: &Suspension| s.car.travel.speed,
        Some(|s: &mut Suspension, v| {
            s.car.set_speed(v);
            s.touch();
        }),
    )
    .range(Some(0.1), Some(100.0)),
    input!(
        "road_ext1",
        100,
        "m",
        "Added to the road height under the front-left wheel",
        road_ext[0]
    )
    .range(Some(-1.0), Some(1.0)),
    input!(
        "road_ext2",
        101,
        "m",
        "Added to the road height under the front-right wheel",
        road_ext[1]
    )
    .range(Some(-1.0), Some(1.0)),
    input!(
        "road_ext3",
        102,
        "m",
        "Added to the road height under the rear-left wheel",
        road_ext[2]
    )
    .range(Some(-1.0), Some(1.0)),
    input!(
        "road_ext4",
        103,
        "m",
        "Added to the road height under the rear-right wheel",
        road_ext[3]
    )
    .range(Some(-1.0), Some(1.0)),
    input!(
        "f1",
        104,
        "N",
        "Actuator force, front left (pushes body up, wheel down)",
        force[0]
    )
    .range(Some(-1e6), Some(1e6)),
    input!("f2", 105, "N", "Actuator force, front right", force[1])
    .range(Some(-1e6), Some(1e6)),
    input!("f3", 106, "N", "Actuator force, rear left", force[2])
    .range(Some(-1e6), Some(1e6)),
    input!("f4", 107, "N", "Actuator force, rear right", force[3])
    .range(Some(-1e6), Some(1e6)),
    output!(
        "z",
        200,
        "m",
        "Body heave at the centre of gravity, up positive",
        z
    ),
    output!("theta", 201, "rad", "Body pitch", theta),
    output!("phi", 202, "rad", "Body roll", phi),
    output!("y1", 203, "m", "Unsprung height, front left", y[0]),
    output!("y2", 204, "m", "Unsprung height, front right", y[1]),
    output!("y3", 205, "m", "Unsprung height, rear left", y[2]),
    output!("y4", 206, "m", "Unsprung height, rear right", y[3]),
    output!(
        "acc_body",
        207,
        "m/s2",
        "Body heave acceleration z''",
        acc_body
    ),
    output!(
        "acc_corner1",
        208,
        "m/s2",
        "Sprung-mass acceleration above the front-left wheel (the paper's measured signal)",
        acc_corner[0]
    ),
    output!(
        "acc_corner2",
        209,
        "m/s2",
        "Sprung-mass acceleration above the front-right wheel",
        acc_corner[1]
    ),
    output!(
        "acc_corner3",
        210,
        "m/s2",
        "Sprung-mass acceleration above the rear-left wheel",
        acc_corner[2]
    ),
    output!(
        "acc_corner4",
        211,
        "m/s2",
        "Sprung-mass acceleration above the rear-right wheel",
        acc_corner[3]
    ),
    output!(
        "acc_wheel1",
        212,
        "m/s2",
        "Unsprung-mass acceleration, front left",
        acc_wheel[0]
    ),
    output!(
        "acc_wheel2",
        213,
        "m/s2",
        "Unsprung-mass acceleration, front right",
        acc_wheel[1]
    ),
    output!(
        "acc_wheel3",
        214,
        "m/s2",
        "Unsprung-mass acceleration, rear left",
        acc_wheel[2]
    ),
    output!(
        "acc_wheel4",
        215,
        "m/s2",
        "Unsprung-mass acceleration, rear right",
        acc_wheel[3]
    ),
    output!(
        "defl1",
        216,
        "m",
        "Suspension deflection D1 = body corner height - wheel height, front left",
        defl[0]
    ),
    output!(
        "defl2",
        217,
        "m",
        "Suspension deflection, front right",
        defl[1]
    ),
    output!(
        "defl3",
        218,
        "m",
        "Suspension deflection, rear left",
        defl[2]
    ),
    output!(
        "defl4",
        219,
        "m",
        "Suspension deflection, rear right",
        defl[3]
    ),
    output!(
        "road1",
        220,
        "m",
        "Road height under the front-left wheel, input included",
        road[0]
    ),
    output!(
        "road2",
        221,
        "m",
        "Road height under the front-right wheel, input included",
        road[1]
    ),
    output!(
        "road3",
        222,
        "m",
        "Road height under the rear-left wheel, input included",
        road[2]
    ),
    output!(
        "road4",
        223,
        "m",
        "Road height under the rear-right wheel, input included",
        road[3]
    ),
    output!(
        "acc_seat",
        224,
        "m/s2",
        "Vertical body acceleration under the driver's seat (seat_x, seat_y), for ISO 2631-1",
        acc_seat
    ),
    output!(
        "vel_corner1",
        225,
        "m/s",
        "Vertical velocity of the body above the wheel, front left",
        vel_corner[0]
    ),
    output!(
        "vel_corner2",
        226,
        "m/s",
        "Vertical velocity of the body above the wheel, front right",
        vel_corner[1]
    ),
    output!(
        "vel_corner3",
        227,
        "m/s",
        "Vertical velocity of the body above the wheel, rear left",
        vel_corner[2]
    ),
    output!(
        "vel_corner4",
        228,
        "m/s",
        "Vertical velocity of the body above the wheel, rear right",
        vel_corner[3]
    ),
    output!(
        "defl_rate1",
        229,
        "m/s",
        "Suspension deflection rate (body corner velocity - wheel velocity), front left",
        defl_rate[0]
    ),
    output!(
        "defl_rate2",
        230,
        "m/s",
        "Suspension deflection rate (body corner velocity - wheel velocity), front right",
        defl_rate[1]
    ),
    output!(
        "defl_rate3",
        231,
        "m/s",
        "Suspension deflection rate (body corner velocity - wheel velocity), rear left",
        defl_rate[2]
    ),
    output!(
        "defl_rate4",
        232,
        "m/s",
        "Suspension deflection rate (body corner velocity - wheel velocity), rear right",
        defl_rate[3]
    ),
];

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

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    fn set_start_time(&mut self, time: f64) {
        self.car.time = time;
        self.touch();
    }

    fn step_limits(&self) -> StepLimits {
        StepLimits {
            resolution: self.car.event_tolerance(),
            longest: MAX_SUBSTEPS * self.car.params.solver_step,
        }
    }

    fn validate(&self) -> Result<(), String> {
        self.car.validate()
    }

    fn start(&mut self) {
        self.car.start();
        self.touch();
    }

    fn time(&self) -> f64 {
        self.car.time
    }

    fn do_step(&mut self, h: f64, event: &mut dyn FnMut(String)) -> Result<(), String> {
        let before = self.car.time;
        self.touch();
        let result = self.car.advance(h).map_err(|e| e.to_string());
        let after = self.car.time;
        let p = &self.car.params;
        let passed = |e: f64| !self.car.reached(before, e) && self.car.reached(after, e);
        let fault = p.fault.time;
        if p.fault.reduction > 0.0 && passed(fault) {
            event(format!(
                "t = {fault} s: the {} of corner {} weakens (fault_reduction = {})",
                p.fault.component.name(),
                p.fault.corner + 1,
                p.fault.reduction
            ));
        }
        for message in p.road.step_events(&self.car.travel, p.wheelbase(), passed) {
            event(message);
        }
        result
    }

    /// The time, the 14 states and where the car is along the road.
    fn hidden_state(&self) -> Vec<f64> {
        std::iter::once(self.car.time)
            .chain(self.car.state)
            .chain(self.car.travel.hidden())
            .collect()
    }

    fn set_hidden_state(&mut self, values: &[f64]) -> Result<(), String> {
        let expected = 1 + STATES + 3;
        if values.len() != expected {
            return Err(format!(
                "expected {expected} numbers (time, {STATES} states, travel), got {}",
                values.len()
            ));
        }
        if !values.iter().all(|v| v.is_finite()) {
            return Err("non-finite time, state or travel".into());
        }
        let (state, travel) = values[1..].split_at(STATES);
        self.car.state = state.try_into().expect("length checked");
        self.car
            .travel
            .set_hidden(travel.try_into().expect("length checked"));
        self.car.time = values[0];
        self.touch();
        Ok(())
    }
}
