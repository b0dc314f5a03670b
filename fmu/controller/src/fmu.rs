//! The controller as an FMU: inputs named as the car's outputs they read,
//! outputs named as the car's inputs they drive. Value references:
//! parameters from 0, inputs from 100, outputs from 200.

use fmu_export::{Model, ModelInfo, StepLimits, Unit, si};

use crate::{CORNERS, Skyhook};

/// The law and its inputs. The law has no state: each output is the law of
/// the inputs now, whatever the time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Controller {
    pub law: Skyhook,
    pub vel_corner: [f64; CORNERS],
    pub defl_rate: [f64; CORNERS],
}

impl Controller {
    pub fn forces(&self) -> [f64; CORNERS] {
        self.law.forces(&self.vel_corner, &self.defl_rate)
    }
}

/// Velocities an input may take, m/s: far beyond any car's.
const MAX_SPEED: f64 = 1e3;

fmu_export::variables! {
    static VARIABLES: [Controller] as c;

    /// Skyhook damping: of the body's vertical velocity above each wheel
    parameter c_sky #0 (unit = "N.s/m", min = 0.0, max = 1e6) = c.law.c_sky;
    /// Groundhook damping: of each wheel's vertical velocity
    parameter c_ground #1 (unit = "N.s/m", min = 0.0, max = 1e6) = c.law.c_ground;
    /// Largest force an actuator gives
    parameter force_limit #2 (unit = "N", min = 0.0, max = 1e6) = c.law.force_limit;
    /// false: every force is 0, the passive car in the same system
    parameter enabled #3: bool = c.law.enabled;
    /// Body vertical velocity above the front-left wheel
    input vel_corner1 #100 (unit = "m/s", min = -MAX_SPEED, max = MAX_SPEED) = c.vel_corner[0];
    /// Body vertical velocity above the front-right wheel
    input vel_corner2 #101 (unit = "m/s", min = -MAX_SPEED, max = MAX_SPEED) = c.vel_corner[1];
    /// Body vertical velocity above the rear-left wheel
    input vel_corner3 #102 (unit = "m/s", min = -MAX_SPEED, max = MAX_SPEED) = c.vel_corner[2];
    /// Body vertical velocity above the rear-right wheel
    input vel_corner4 #103 (unit = "m/s", min = -MAX_SPEED, max = MAX_SPEED) = c.vel_corner[3];
    /// Suspension deflection rate, front left
    input defl_rate1 #104 (unit = "m/s", min = -MAX_SPEED, max = MAX_SPEED) = c.defl_rate[0];
    /// Suspension deflection rate, front right
    input defl_rate2 #105 (unit = "m/s", min = -MAX_SPEED, max = MAX_SPEED) = c.defl_rate[1];
    /// Suspension deflection rate, rear left
    input defl_rate3 #106 (unit = "m/s", min = -MAX_SPEED, max = MAX_SPEED) = c.defl_rate[2];
    /// Suspension deflection rate, rear right
    input defl_rate4 #107 (unit = "m/s", min = -MAX_SPEED, max = MAX_SPEED) = c.defl_rate[3];
    /// Actuator force, front left (positive: body up, wheel down)
    output f1 #200 (unit = "N") = c.forces()[0];
    /// Actuator force, front right
    output f2 #201 (unit = "N") = c.forces()[1];
    /// Actuator force, rear left
    output f3 #202 (unit = "N") = c.forces()[2];
    /// Actuator force, rear right
    output f4 #203 (unit = "N") = c.forces()[3];
    /// Whether any actuator is at its force limit
    output saturated #204: bool = c.law.saturated(&c.vel_corner, &c.defl_rate);
}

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

    fn step_limits(&self) -> StepLimits {
        StepLimits {
            resolution: 1e-9,
            longest: LONGEST,
        }
    }

    fn do_step(&mut self, _: f64, _: f64, _: &mut dyn FnMut(String)) -> Result<(), String> {
        Ok(())
    }
}
