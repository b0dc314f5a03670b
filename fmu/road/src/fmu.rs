//! The road as an FMU: parameters as the car names them, the speed an
//! input, outputs `road1..4`. Value references: parameters from 0, inputs
//! from 100, outputs from 200.

use fmu_export::{Model, ModelInfo, StepLimits, Unit, si};

use crate::profile::{Profile, Road};
use crate::travel::Travel;

/// Within this of a step's time, a wheel has reached it, s: the rounding of
/// masters that add up step sizes (the car's, at its default solver step).
pub const EVENT_TOLERANCE: f64 = 1e-9;
/// The latest time a time parameter may name, s: about four months.
const MAX_TIME: f64 = 1e7;

/// The road at a time.
#[derive(Clone, Debug, PartialEq)]
pub struct RoadFmu {
    pub road: Road,
    /// The car's speed and where it is along the road.
    pub travel: Travel,
    /// Front axle to rear axle of the car, m.
    pub wheelbase: f64,
    pub time: f64,
    profile: Profile,
}

impl Default for RoadFmu {
    /// The paper's road under the paper's car at 10 m/s. The wheelbase is
    /// the car's a + b summed as the car sums it (2.5999999999999996 m), so
    /// that the rear wheels' road is the car's own to the last bit.
    fn default() -> Self {
        let road = Road::default();
        RoadFmu {
            profile: Profile::new(&road),
            road,
            travel: Travel::new(10.0),
            wheelbase: 1.2 + 1.4,
            time: 0.0,
        }
    }
}

impl RoadFmu {
    /// Whether the front and the rear wheels have reached the step at `t`.
    fn steps_reached(&self, t: f64) -> [bool; 2] {
        self.road
            .step_times(&self.travel, self.wheelbase)
            .map(|at| t >= at - EVENT_TOLERANCE)
    }

    /// Height under each wheel now, m.
    pub fn heights(&self) -> [f64; 4] {
        let steps = self.steps_reached(self.time);
        self.profile
            .heights(&self.road, &self.travel, self.wheelbase, self.time, steps)
    }

    fn touch(&mut self) {
        self.profile.sync(&self.road);
    }
}

fmu_export::variables! {
    static VARIABLES: [RoadFmu] as r, then { r.touch() };

    /// Forward speed of the car; the road is read at the distance travelled
    input V #100 (unit = "m/s", min = 0.01, max = 100.0) = r.travel.speed,
        set(v) { r.travel.set_speed(v, r.time, r.road.step_time) };
    /// Front axle to rear axle: the rear wheels meet the front's road a wheelbase further on
    parameter wheelbase #1 (unit = "m", min = 0.1, max = 20.0) = r.wheelbase;
    /// Amplitude of the sine road
    parameter road_amplitude #2 (unit = "m", min = 0.0, max = 1.0) = r.road.amplitude;
    /// Wavelength of the sine road
    parameter road_wavelength #3 (unit = "m", min = 0.01, max = 1e4) = r.road.wavelength;
    /// Height of the road step (negative: a step down)
    parameter step_height #4 (unit = "m", min = -1.0, max = 1.0) = r.road.step_height;
    /// Instant the front wheels reach the step; the rear ones meet it a wheelbase further on
    parameter step_time #5 (unit = "s", min = 0.0, max = MAX_TIME) = r.road.step_time;
    /// ISO 8608 roughness: 0 none, 1..8 classes A-H (Gd(n0) = 16e-6 * 4^(class - 1) m3)
    parameter road_class #6 (min = 0.0, max = 8.0): i32 = r.road.class;
    /// ISO 8608 roughness by its displacement PSD at n0 = 0.1 cycles/m, used when road_class = 0;
    /// 0: none
    parameter road_gd0 #7 (unit = "m3", min = 0.0, max = 1.0) = r.road.gd0;
    /// Seed of the roughness' random phases; the left and right tracks are independent
    parameter road_seed #8: i32 = r.road.seed as u32 as i32,
        set(v) { r.road.seed = v as u32 as u64 };
    /// Road height under the front-left wheel
    output road1 #200 (unit = "m") = r.heights()[0];
    /// Road height under the front-right wheel
    output road2 #201 (unit = "m") = r.heights()[1];
    /// Road height under the rear-left wheel
    output road3 #202 (unit = "m") = r.heights()[2];
    /// Road height under the rear-right wheel
    output road4 #203 (unit = "m") = r.heights()[3];
}

static UNITS: &[Unit] = &[si::M, si::M3, si::M_PER_S, si::S];

impl Model for RoadFmu {
    const INFO: ModelInfo = ModelInfo {
        model_name: "road",
        model_identifier: "road",
        description: "The road under a car's four wheels: sine, step and ISO 8608 roughness, the rear wheels a wheelbase behind",
        version: env!("CARGO_PKG_VERSION"),
        events: "Time events: a wheel reaches the road step",
        units: UNITS,
        default_experiment: (0.0, 40.0, 0.01),
    };

    fn validate(&self) -> Result<(), String> {
        self.road.validate()
    }

    fn start(&mut self) -> Result<(), String> {
        self.travel.start(self.time);
        Ok(())
    }

    fn step_limits(&self) -> StepLimits {
        StepLimits {
            resolution: EVENT_TOLERANCE,
            longest: MAX_TIME,
        }
    }

    fn set_time(&mut self, time: f64) {
        self.time = time;
    }

    fn do_step(&mut self, time: f64, h: f64, event: &mut dyn FnMut(String)) -> Result<(), String> {
        let before = self.steps_reached(time);
        self.time = time + h;
        let after = self.steps_reached(self.time);
        let reached = [after[0] && !before[0], after[1] && !before[1]];
        for message in self.road.step_events(&self.travel, self.wheelbase, reached) {
            event(message);
        }
        Ok(())
    }

    /// Where the car is along the road.
    fn hidden_state(&self, into: &mut Vec<f64>) {
        into.extend_from_slice(&self.travel.hidden());
    }

    fn set_hidden_state(&mut self, values: &[f64]) -> Result<(), String> {
        if !values.iter().all(|v| v.is_finite()) {
            return Err("expected a finite travel".into());
        }
        let travel = values
            .try_into()
            .map_err(|_| format!("expected 3 numbers, got {}", values.len()))?;
        self.travel.set_hidden(travel);
        self.touch();
        Ok(())
    }
}
