//! The controller as an FMU: inputs named as the car's outputs they read,
//! outputs named as the car's inputs they drive. Value references:
//! parameters from 0, inputs from 100, outputs from 200.

use fmi2_export::{Causality, Model, ModelInfo, StepLimits, Unit, Variable, si};

use crate::{CORNERS, Skyhook};

/// The law, its inputs and time. The law has no state: each output is the
/// law of the inputs now.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Controller {
    pub law: Skyhook,
    pub vel_corner: [f64; CORNERS],
    pub defl_rate: [f64; CORNERS],
    pub time: f64,
}

impl Controller {
    pub fn forces(&self) -> [f64; CORNERS] {
        self.law.forces(&self.vel_corner, &self.defl_rate)
    }
}

macro_rules! gain {
    ($name:literal, $vr:literal, $unit:literal, $desc:literal, $field:ident) => {
        Variable::real(
            $name,
            $vr,
            Causality::Parameter,
            $unit,
            $desc,
            |c: &Controller| c.law.$field,
            Some(|c: &mut Controller, v| c.law.$field = v),
        )
    };
}

macro_rules! input {
    ($name:literal, $vr:literal, $desc:literal, $field:ident[$i:literal]) => {
        Variable::real(
            $name,
            $vr,
            Causality::Input,
            "m/s",
            $desc,
            |c: &Controller| c.$field[$i],
            Some(|c: &mut Controller, v| c.$field[$i] = v),
        )
    };
}

macro_rules! force {
    ($name:literal, $vr:literal, $desc:literal, $i:literal) => {
        Variable::real(
            $name,
            $vr,
            Causality::Output,
            "N",
            $desc,
            |c: &Controller| c.forces()[$i],
            None,
        )
    };
}

/// Velocities an input may take, m/s: far beyond any car's.
const VELOCITY: (Option<f64>, Option<f64>) = (Some(-1e3), Some(1e3));

static VARIABLES: &[Variable<Controller>] = &[
    gain!(
        "c_sky",
        0,
        "N.s/m",
        "Skyhook damping: of the body's vertical velocity above each wheel",
        c_sky
    )
    .range(Some(0.0), Some(1e6)),
    gain!(
        "c_ground",
        1,
        "N.s/m",
        "Groundhook damping: of each wheel's vertical velocity",
        c_ground
    )
    .range(Some(0.0), Some(1e6)),
    gain!(
        "force_limit",
        2,
        "N",
        "Largest force an actuator gives",
        force_limit
    )
    .range(Some(0.0), Some(1e6)),
    Variable::boolean(
        "enabled",
        3,
        Causality::Parameter,
        "false: every force is 0, the passive car in the same system",
        |c: &Controller| c.law.enabled,
        Some(|c: &mut Controller, v| c.law.enabled = v),
    ),
    input!(
        "vel_corner1",
        100,
        "Body vertical velocity above the front-left wheel",
        vel_corner[0]
    )
    .range(VELOCITY.0, VELOCITY.1),
    input!(
        "vel_corner2",
        101,
        "Body vertical velocity above the front-right wheel",
        vel_corner[1]
    )
    .range(VELOCITY.0, VELOCITY.1),
    input!(
        "vel_corner3",
        102,
        "Body vertical velocity above the rear-left wheel",
        vel_corner[2]
    )
    .range(VELOCITY.0, VELOCITY.1),
    input!(
        "vel_corner4",
        103,
        "Body vertical velocity above the rear-right wheel",
        vel_corner[3]
    )
    .range(VELOCITY.0, VELOCITY.1),
    input!(
        "defl_rate1",
        104,
        "Suspension deflection rate, front left",
        defl_rate[0]
    )
    .range(VELOCITY.0, VELOCITY.1),
    input!(
        "defl_rate2",
        105,
        "Suspension deflection rate, front right",
        defl_rate[1]
    )
    .range(VELOCITY.0, VELOCITY.1),
    input!(
        "defl_rate3",
        106,
        "Suspension deflection rate, rear left",
        defl_rate[2]
    )
    .range(VELOCITY.0, VELOCITY.1),
    input!(
        "defl_rate4",
        107,
        "Suspension deflection rate, rear right",
        defl_rate[3]
    )
    .range(VELOCITY.0, VELOCITY.1),
    force!(
        "f1",
        200,
        "Actuator force, front left (positive: body up, wheel down)",
        0
    ),
    force!("f2", 201, "Actuator force, front right", 1),
    force!("f3", 202, "Actuator force, rear left", 2),
    force!("f4", 203, "Actuator force, rear right", 3),
    Variable::boolean(
        "saturated",
        204,
        Causality::Output,
        "Whether any actuator is at its force limit",
        |c: &Controller| c.law.saturated(&c.vel_corner, &c.defl_rate),
        None,
    ),
];

static UNITS: &[Unit] = &[si::M_PER_S, si::N, si::N_S_PER_M];

/// The longest step one call takes, s: the law has no state, so only the
/// clock bounds it.
const LONGEST: f64 = 1e7;

impl Model for Controller {
    const INFO: ModelInfo = ModelInfo {
        model_name: "controller",
        model_identifier: "controller",
        description: "Skyhook-groundhook control of a car's four suspension actuators, with a force limit",
        version: env!("CARGO_PKG_VERSION"),
        events: "None: the law has no events",
        units: UNITS,
        default_experiment: (0.0, 40.0, 0.01),
    };

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    fn set_start_time(&mut self, time: f64) {
        self.time = time;
    }

    fn validate(&self) -> Result<(), String> {
        Ok(())
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn step_limits(&self) -> StepLimits {
        StepLimits {
            resolution: 1e-9,
            longest: LONGEST,
        }
    }

    fn do_step(&mut self, h: f64, _event: &mut dyn FnMut(String)) -> Result<(), String> {
        self.time += h;
        Ok(())
    }

    fn hidden_state(&self) -> Vec<f64> {
        vec![self.time]
    }

    fn set_hidden_state(&mut self, values: &[f64]) -> Result<(), String> {
        match values {
            [time] if time.is_finite() => {
                self.time = *time;
                Ok(())
            }
            _ => Err("expected one finite time".into()),
        }
    }
}
