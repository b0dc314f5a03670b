//! A skyhook-groundhook controller for the car's four actuators, as an
//! FMI 2.0 Co-Simulation FMU: [`Skyhook`] is the control law, knowing
//! nothing of FMI; [`fmu`] is the variable table that makes it an FMU.

#![deny(unsafe_code)]

pub mod fmu;

/// Number of wheels.
pub const CORNERS: usize = 4;

/// The ideal skyhook-groundhook force at each corner: a damper from the
/// body to the sky and one from the wheel to the ground, saturated at the
/// actuator's limit. Positive forces push the body up and the wheel down,
/// as the car's `f1..4` do.
#[derive(Clone, Debug, PartialEq)]
pub struct Skyhook {
    /// Damping of the body's absolute velocity, N s/m.
    pub c_sky: f64,
    /// Damping of the wheel's absolute velocity, N s/m.
    pub c_ground: f64,
    /// Largest force an actuator gives, N.
    pub force_limit: f64,
    /// Off, every force is 0: the passive car in the same system.
    pub enabled: bool,
}

impl Default for Skyhook {
    fn default() -> Self {
        Skyhook {
            c_sky: 2500.0,
            c_ground: 0.0,
            force_limit: 2000.0,
            enabled: true,
        }
    }
}

impl Skyhook {
    /// The forces, N, for the body's vertical velocity above each wheel and
    /// the suspension deflection rate (body minus wheel), m/s.
    pub fn forces(
        &self,
        vel_corner: &[f64; CORNERS],
        defl_rate: &[f64; CORNERS],
    ) -> [f64; CORNERS] {
        if !self.enabled {
            return [0.0; CORNERS];
        }
        self.wanted(vel_corner, defl_rate)
            .map(|force| force.clamp(-self.force_limit, self.force_limit))
    }

    /// Whether any corner asks for more than the limit.
    pub fn saturated(&self, vel_corner: &[f64; CORNERS], defl_rate: &[f64; CORNERS]) -> bool {
        self.enabled
            && self
                .wanted(vel_corner, defl_rate)
                .iter()
                .any(|f| f.abs() > self.force_limit)
    }

    /// The forces before the limit.
    fn wanted(&self, vel_corner: &[f64; CORNERS], defl_rate: &[f64; CORNERS]) -> [f64; CORNERS] {
        std::array::from_fn(|i| {
            let wheel = vel_corner[i] - defl_rate[i];
            // The body's damper pulls it against its motion (+f is up on
            // the body); the wheel's pushes against its motion (+f is down
            // on the wheel).
            -self.c_sky * vel_corner[i] + self.c_ground * wheel
        })
    }
}

fmu_export::export_fmi2!(fmu::Controller);
