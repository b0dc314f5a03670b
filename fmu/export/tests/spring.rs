//! The glue on a model of its own: a mass on a spring, whose motion is known
//! in closed form, with a Real, an Integer and a Boolean of each causality,
//! and its position and velocity as Model Exchange's continuous states.

use fmu_export::{
    Access, Call, Causality, Fail, Interface, Mode, Model, ModelInfo, Slave, Snapshot, StepLimits,
    Table, Unit, Variable, Variables, Version, fmi2::description, si,
};

/// x'' = -(k / m) x, stepped by its exact propagator, so that after any
/// steps x = x0 cos(w t) and v = -x0 w sin(w t) to rounding.
#[derive(Clone, Debug, PartialEq)]
struct Spring {
    k: f64,
    m: f64,
    x0: f64,
    /// While held, the mass does not move.
    held: bool,
    /// A step that would end after this breaks.
    breaks_after: f64,
    push: f64,
    steps: i32,
    x: f64,
    v: f64,
    time: f64,
}

impl Default for Spring {
    fn default() -> Self {
        Spring {
            k: 4.0,
            m: 1.0,
            x0: 0.1,
            held: false,
            breaks_after: 1e6,
            push: 0.0,
            steps: 0,
            x: 0.1,
            v: 0.0,
            time: 0.0,
        }
    }
}

impl Spring {
    fn omega(&self) -> f64 {
        (self.k / self.m).sqrt()
    }
}

fmu_export::variables! {
    static VARIABLES: [Spring] as s;

    /// Stiffness
    parameter k #0 (unit = "N/m", min = 1e-3, max = 1e3) = s.k;
    /// Start position
    parameter x0 #1 (unit = "m") = s.x0, set(v) {
        s.x0 = v;
        s.x = v;
    };
    /// The mass is held still
    parameter held #2: bool = s.held;
    /// A step ending later breaks
    parameter breaks_after #3 (unit = "s") = s.breaks_after;
    /// Unused input
    input push #100 (unit = "N") = s.push;
    /// Position
    output x #200 (unit = "m") = s.x;
    /// Steps taken
    output steps #201: i32 = s.steps;
    /// Moving up
    output rising #202: bool = s.v > 0.0;
    /// Velocity
    local v #300 (unit = "m/s") = s.v;
    /// Derivative of x
    local "der(x)" #301 (unit = "m/s", derivative = 200) = s.v;
    /// Derivative of v
    local "der(v)" #302 (unit = "m/s2", derivative = 300) = -s.omega() * s.omega() * s.x;
}

static UNITS: &[Unit] = &[si::M, si::M_PER_S, si::M_PER_S2, si::N, si::N_PER_M, si::S];

const INFO: ModelInfo = ModelInfo {
    model_name: "spring",
    model_identifier: "spring",
    description: "A mass on a spring",
    version: "1",
    events: "None",
    units: UNITS,
    default_experiment: (0.0, 1.0, 0.1),
};

impl Model for Spring {
    const INFO: ModelInfo = INFO;

    fn set_time(&mut self, time: f64) {
        self.time = time;
    }

    fn step_limits(&self) -> StepLimits {
        StepLimits {
            resolution: 1e-9,
            longest: 1e3,
        }
    }

    fn do_step(&mut self, time: f64, h: f64, _: &mut dyn FnMut(String)) -> Result<(), String> {
        if time + h > self.breaks_after {
            return Err(format!("broke after {} s", self.breaks_after));
        }
        if !self.held {
            let w = self.omega();
            let (s, c) = (w * h).sin_cos();
            (self.x, self.v) = (c * self.x + s * self.v / w, -w * s * self.x + c * self.v);
        }
        self.time = time + h;
        self.steps += 1;
        Ok(())
    }

    fn set_continuous_states(&mut self, states: &[f64]) -> Result<(), String> {
        [self.x, self.v] = states.try_into().map_err(|_| "expected x and v")?;
        Ok(())
    }

    /// An event after `breaks_after` breaks the model: its position is lost.
    fn update_discrete_states(&mut self, _event: &mut dyn FnMut(String)) {
        if self.time > self.breaks_after {
            self.x = f64::NAN;
        }
    }

    fn hidden_state(&self, into: &mut Vec<f64>) {
        into.extend([self.x, self.v, self.steps as f64]);
    }

    fn set_hidden_state(&mut self, values: &[f64]) -> Result<(), String> {
        let [x, v, steps] = values else {
            return Err("expected 3 values".into());
        };
        (self.x, self.v, self.steps) = (*x, *v, *steps as i32);
        Ok(())
    }
}

const X0: u32 = 1;
const HELD: u32 = 2;
const BREAKS_AFTER: u32 = 3;
const X: u32 = 200;
const STEPS: u32 = 201;
const RISING: u32 = 202;

fn stepping() -> Slave<Spring> {
    let mut s = Slave::<Spring>::new(false).unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    s
}

fn real(s: &Slave<Spring>, vr: u32) -> f64 {
    let mut v = [0.0];
    s.get_real(&[vr], &mut v).unwrap();
    v[0]
}

fn boolean(s: &Slave<Spring>, vr: u32) -> bool {
    let mut v = [false];
    s.get_boolean(&[vr], &mut v).unwrap();
    v[0]
}

#[test]
fn the_mass_moves_as_the_closed_form_says() {
    let mut s = stepping();
    let h = 0.01;
    for n in 0..300 {
        s.do_step(n as f64 * h, h).unwrap();
    }
    let t = 300.0 * h;
    let exact = 0.1 * (2.0 * t).cos();
    assert!(
        (real(&s, X) - exact).abs() < 1e-12,
        "{} vs {exact}",
        real(&s, X)
    );
    let mut steps = [0];
    s.get_integer(&[STEPS], &mut steps).unwrap();
    assert_eq!(steps, [300]);
    // v = -0.2 sin(2t): at t = 3 s, sin(6) < 0, so the mass rises.
    assert!(boolean(&s, RISING));
}

/// What the glue checks after a step: the Real outputs only, by name.
#[test]
fn only_a_real_output_that_is_not_finite_stops_a_step() {
    let mut s = Spring::default();
    assert_eq!(s.non_finite_output(), None);
    // A non-finite local (v) or parameter (k) is no output.
    s.v = f64::INFINITY;
    s.k = f64::NAN;
    assert_eq!(s.non_finite_output(), None);
    s.x = f64::NEG_INFINITY;
    assert_eq!(s.non_finite_output(), Some(("x", f64::NEG_INFINITY)));
    s.x = f64::NAN;
    let (name, value) = s.non_finite_output().unwrap();
    assert!(name == "x" && value.is_nan(), "{name} = {value}");
}

/// An event that leaves an output non-finite is undone: the model is put
/// back through its hidden state, bit for bit, and what can be read is
/// the state before the event.
#[test]
fn a_change_that_breaks_the_model_is_undone() {
    let mut s = Slave::<Spring>::instantiate(Interface::ModelExchange, false).unwrap();
    s.set_real(&[X0, BREAKS_AFTER], &[0.2, 0.5]).unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    s.new_discrete_states().unwrap();
    s.enter_continuous_time_mode().unwrap();
    s.set_time(1.0).unwrap();
    s.set_continuous_states(&[0.1, -0.3]).unwrap();
    s.enter_event_mode().unwrap();
    let before = s.get_state().unwrap().serialize();
    // The event after breaks_after makes x NaN.
    let broken = s.new_discrete_states();
    assert!(
        matches!(&broken, Err(Fail::Broken(m)) if m.contains("output x NaN")),
        "{broken:?}"
    );
    assert_eq!(s.get_state().unwrap().serialize(), before);
    assert_eq!((real(&s, X), real(&s, 300)), (0.1, -0.3));
}

#[test]
fn a_c_boolean_is_0_or_1_and_anything_else_is_refused_by_name() {
    let initialized = |set: &dyn Fn(&mut Slave<Spring>)| {
        let mut s = Slave::<Spring>::new(false).unwrap();
        set(&mut s);
        s.setup_experiment(0.0, None).unwrap();
        s.enter_initialization_mode().unwrap();
        boolean(&s, HELD)
    };
    // As FMI 2.0's int and FMI 3.0's byte.
    assert!(initialized(&|s| s.set_c_boolean(&[HELD], &[1i32]).unwrap()));
    assert!(!initialized(&|s| s.set_c_boolean(&[HELD], &[0u8]).unwrap()));
    // -1443529216: a false in the first byte of an int whose others are
    // garbage.
    for garbage in [-1_443_529_216i32, 2, -1] {
        let held = initialized(&|s| {
            s.set_c_boolean(&[HELD], &[1i32]).unwrap();
            let refused = s.set_c_boolean(&[HELD], &[garbage]).unwrap_err();
            let words = format!("held = {garbage}: a Boolean is 0 (false) or 1 (true)");
            assert_eq!(refused.message(), words);
        });
        assert!(held, "a refused value sets nothing");
    }
    let mut s = Slave::<Spring>::new(false).unwrap();
    let refused = s.set_c_boolean(&[HELD], &[2u8]).unwrap_err();
    assert!(refused.message().contains("held = 2"), "{refused:?}");
    let refused = s.set_c_boolean(&[4242], &[2u8]).unwrap_err();
    assert!(refused.message().contains("unknown value reference 4242"));
}

#[test]
fn a_boolean_is_set_read_saved_and_restored() {
    let mut s = Slave::<Spring>::new(false).unwrap();
    s.set_boolean(&[HELD], &[true]).unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    assert!(boolean(&s, HELD));
    s.exit_initialization_mode().unwrap();
    s.do_step(0.0, 1.0).unwrap();
    assert_eq!(real(&s, X), 0.1, "a held mass does not move");
    // Through the serialized state, the Boolean survives.
    let bytes = s.get_state().unwrap().serialize();
    let mut other = Slave::<Spring>::new(false).unwrap();
    other
        .set_state(&Snapshot::deserialize(&bytes).unwrap())
        .unwrap();
    assert!(boolean(&other, HELD));
    // A parameter cannot be set after initialization, whatever its type.
    let refused = s.set_boolean(&[HELD], &[false]).unwrap_err();
    assert!(
        refused.message().contains("held is a fixed parameter"),
        "{refused:?}"
    );
    assert!(boolean(&s, HELD));
}

/// A saved state is checked as a whole before any value in it is read:
/// every bit flipped anywhere in it is refused, and the unflipped bytes are
/// taken. A state in the first form, without a checksum, is refused by name.
#[test]
fn a_saved_state_with_any_bit_flipped_is_refused() {
    let mut s = stepping();
    s.do_step(0.0, 0.1).unwrap();
    let bytes = s.get_state().unwrap().serialize();
    assert!(Snapshot::<Spring>::deserialize(&bytes).is_ok());
    for bit in 0..8 * bytes.len() {
        let mut flipped = bytes.clone();
        flipped[bit / 8] ^= 1 << (bit % 8);
        assert!(
            Snapshot::<Spring>::deserialize(&flipped).is_err(),
            "bit {bit} of {} flipped was taken",
            8 * bytes.len()
        );
    }
    let mut first_form = b"FMI2SNAP".to_vec();
    first_form.extend_from_slice(&bytes[12..]);
    let refused = Snapshot::<Spring>::deserialize(&first_form).unwrap_err();
    assert!(
        refused.message().contains("first form of saved states"),
        "{refused:?}"
    );
}

#[test]
fn each_type_is_read_and_written_only_as_itself() {
    let mut s = stepping();
    let mut r = [0.0];
    let mut b = [false];
    let mut i = [0];
    let messages = [
        s.get_real(&[RISING], &mut r).unwrap_err(),
        s.get_boolean(&[X], &mut b).unwrap_err(),
        s.get_integer(&[RISING], &mut i).unwrap_err(),
        s.get_boolean(&[STEPS], &mut b).unwrap_err(),
    ];
    let wanted = [
        "value reference 202 is Boolean, not Real",
        "value reference 200 is Real, not Boolean",
        "value reference 202 is Boolean, not Integer",
        "value reference 201 is Integer, not Boolean",
    ];
    for (got, want) in messages.iter().zip(wanted) {
        assert_eq!(got.message(), want);
    }
    let refused = s.set_boolean(&[RISING], &[true]).unwrap_err();
    assert_eq!(refused.message(), "rising is an output and cannot be set");
}

/// Calls `call` with harmless arguments; what it returns when the state
/// allows it is beside the point.
fn invoke(s: &mut Slave<Spring>, call: Call) -> Result<(), Fail> {
    let mut two = [0.0; 2];
    let t = s.time();
    match call {
        Call::SetDebugLogging => s.set_debug_logging(true, &[]),
        Call::SetupExperiment => s.setup_experiment(0.0, None),
        Call::EnterInitializationMode => s.enter_initialization_mode(),
        Call::ExitInitializationMode => s.exit_initialization_mode(),
        Call::Terminate => s.terminate(),
        Call::Reset => s.reset(),
        Call::GetReal => s.get_real(&[X], &mut [0.0]),
        Call::GetInteger => s.get_integer(&[STEPS], &mut [0]),
        Call::GetBoolean => s.get_boolean(&[RISING], &mut [false]),
        Call::GetString | Call::SetString => s.none_of_type(call, "String", &[]),
        Call::SetReal => s.set_real(&[100], &[1.0]),
        Call::SetInteger => s.set_integer(&[], &[]),
        Call::SetBoolean => s.set_boolean(&[], &[]),
        Call::GetFMUstate => s.get_state().map(drop),
        Call::SetFMUstate => {
            let fresh = Slave::<Spring>::new(false).unwrap().get_state().unwrap();
            s.set_state(&fresh)
        }
        Call::DoStep => s.do_step(t, 0.1),
        Call::GetRealStatus => s.last_successful_time().map(drop),
        Call::EnterEventMode => s.enter_event_mode(),
        Call::NewDiscreteStates => s.new_discrete_states().map(drop),
        Call::EnterContinuousTimeMode => s.enter_continuous_time_mode(),
        Call::CompletedIntegratorStep => s.completed_integrator_step().map(drop),
        Call::SetTime => s.set_time(t),
        Call::SetContinuousStates => s.set_continuous_states(&[0.1, 0.0]),
        Call::GetDerivatives => s.get_derivatives(&mut two),
        Call::GetEventIndicators => s.get_event_indicators(0),
        Call::GetContinuousStates => s.get_continuous_states(&mut two),
        Call::GetNominalsOfContinuousStates => s.get_nominals(&mut two),
        other => s.unsupported(other, "unsupported"),
    }
}

/// An instance that keeps `version`'s tables, brought to `mode`.
fn in_mode_of(version: Version, interface: Interface, mode: Mode) -> Slave<Spring> {
    let mut s = Slave::<Spring>::instantiate_in(version, interface, false).unwrap();
    if mode == Mode::Instantiated {
        return s;
    }
    s.set_real(&[BREAKS_AFTER], &[0.5]).unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    if mode == Mode::Initialization {
        return s;
    }
    s.exit_initialization_mode().unwrap();
    if interface == Interface::ModelExchange {
        if mode == Mode::Error {
            // An event after breaks_after breaks the model.
            s.new_discrete_states().unwrap();
            s.enter_continuous_time_mode().unwrap();
            s.set_time(1.0).unwrap();
            s.enter_event_mode().unwrap();
            let broken = s.new_discrete_states().map(drop);
            assert!(matches!(broken, Err(Fail::Broken(_))), "{broken:?}");
            s.finish(Call::NewDiscreteStates.name(), broken)
                .unwrap_err();
        } else if mode != Mode::EventMode {
            s.new_discrete_states().unwrap();
            s.enter_continuous_time_mode().unwrap();
            if mode == Mode::Terminated {
                s.terminate().unwrap();
            }
        }
        assert_eq!(s.mode(), mode);
        return s;
    }
    match mode {
        Mode::Terminated => s.terminate().unwrap(),
        Mode::Error => {
            // A model failure enters the error state as the C layer reports it.
            let broken = s.do_step(0.0, 1.0);
            assert!(matches!(broken, Err(Fail::Broken(_))), "{broken:?}");
            s.finish(Call::DoStep.name(), broken).unwrap_err();
        }
        _ => {}
    }
    assert_eq!(s.mode(), mode);
    s
}

const INTERFACES: [Interface; 2] = [Interface::CoSimulation, Interface::ModelExchange];

#[test]
fn every_call_is_refused_exactly_where_the_state_table_says() {
    for version in [Version::Fmi2, Version::Fmi3] {
        for interface in INTERFACES {
            for call in Call::ALL {
                for mode in Mode::of(interface) {
                    let mut s = in_mode_of(version, interface, mode);
                    let result = invoke(&mut s, call);
                    let refused =
                        |why: &str| matches!(&result, Err(Fail::Refused(m)) if m.contains(why));
                    let (ours, allowed) = (
                        call.interface().is_none_or(|i| i == interface),
                        call.allowed_in(version).contains(&mode),
                    );
                    assert_eq!(
                        (refused("not allowed in"), refused("function, and this is")),
                        (ours && !allowed, !ours),
                        "{} ({version:?}) in {interface:?} {mode:?}: {result:?}",
                        call.name()
                    );
                }
            }
        }
    }
}

/// Integrates the spring by classical RK4 through the Model Exchange
/// calls, as an importer's solver would, from `x0` over `n` steps of `h`.
fn integrate(x0: f64, n: usize, h: f64) -> Slave<Spring> {
    let mut s = Slave::<Spring>::instantiate(Interface::ModelExchange, false).unwrap();
    s.set_real(&[X0], &[x0]).unwrap();
    s.setup_experiment(0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    assert_eq!(s.new_discrete_states().unwrap(), None, "no time events");
    s.enter_continuous_time_mode().unwrap();
    let rate = |s: &mut Slave<Spring>, t: f64, x: [f64; 2]| {
        s.set_time(t).unwrap();
        s.set_continuous_states(&x).unwrap();
        let mut dx = [0.0; 2];
        s.get_derivatives(&mut dx).unwrap();
        dx
    };
    let mut x = [0.0; 2];
    s.get_continuous_states(&mut x).unwrap();
    for k in 0..n {
        let t = k as f64 * h;
        let along = |x: [f64; 2], a: f64, d: [f64; 2]| [x[0] + a * d[0], x[1] + a * d[1]];
        let k1 = rate(&mut s, t, x);
        let k2 = rate(&mut s, t + h / 2.0, along(x, h / 2.0, k1));
        let k3 = rate(&mut s, t + h / 2.0, along(x, h / 2.0, k2));
        let k4 = rate(&mut s, t + h, along(x, h, k3));
        x = std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
        s.set_time(t + h).unwrap();
        s.set_continuous_states(&x).unwrap();
        assert!(!s.completed_integrator_step().unwrap());
    }
    s
}

#[test]
fn an_importers_solver_moves_the_mass_as_the_closed_form_says() {
    let s = integrate(0.2, 1000, 3e-3);
    let t: f64 = 3.0;
    // RK4's error at h = 3 ms on w = 2 rad/s: about h^4 w^5 t / 120.
    assert!((real(&s, X) - 0.2 * (2.0 * t).cos()).abs() < 1e-9);
    assert!((real(&s, 300) + 0.4 * (2.0 * t).sin()).abs() < 1e-9);
    // The derivative rows read the right-hand side of the states.
    assert_eq!(real(&s, 301), real(&s, 300));
    assert_eq!(real(&s, 302), -4.0 * real(&s, X));
}

#[test]
fn model_exchange_refuses_what_no_solver_can_mean() {
    let mut s = integrate(0.1, 10, 0.1);
    let refusals = [
        s.set_time(f64::NAN).unwrap_err(),
        s.set_time(0.5).unwrap_err(),
        s.set_continuous_states(&[0.1, f64::INFINITY]).unwrap_err(),
        s.set_continuous_states(&[0.1]).unwrap_err(),
        s.get_derivatives(&mut [0.0; 3]).unwrap_err(),
        s.get_event_indicators(1).unwrap_err(),
        s.do_step(1.0, 0.1).unwrap_err(),
    ];
    let wanted = [
        "time must be finite, got NaN",
        "time 0.5 s is before 1 s, the last accepted point (an event or fmi2CompletedIntegratorStep)",
        "the state v must be finite, got inf",
        "nx = 1, and the model has 2 continuous states",
        "nx = 3, and the model has 2 continuous states",
        "ni = 1, and the model has no event indicators",
        "a Co-Simulation function, and this is a Model Exchange instance",
    ];
    for (got, want) in refusals.iter().zip(wanted) {
        assert_eq!(got, &Fail::Refused(want.into()));
    }
    // Nothing refused changed the model, and it goes on.
    assert_eq!(s.mode(), Mode::ContinuousTimeMode);
    assert!((s.time() - 1.0).abs() < 1e-12);
    assert_eq!(
        s.model().time,
        s.time(),
        "the model keeps the time it was told"
    );
    s.set_time(1.05).unwrap();
    // A state saved in Model Exchange is not one a Co-Simulation slave has.
    let saved = s.get_state().unwrap();
    let mut cs = stepping();
    assert_eq!(
        cs.set_state(&saved).unwrap_err().message(),
        "the state was saved by a Model Exchange instance, and this is a Co-Simulation one"
    );
    // Its bytes come back whole, the accepted point with them.
    let mut other = Slave::<Spring>::instantiate(Interface::ModelExchange, false).unwrap();
    other
        .set_state(&Snapshot::deserialize(&saved.serialize()).unwrap())
        .unwrap();
    assert_eq!(other.mode(), Mode::ContinuousTimeMode);
    assert!(other.set_time(0.5).is_err());
    assert_eq!(real(&other, X), real(&s, X));
}

#[test]
fn the_description_declares_model_exchange_from_the_derivative_rows() {
    let xml = description::model_description::<Spring>().unwrap();
    assert!(xml.contains("<ModelExchange"), "{xml}");
    // x is index 6, v index 9; their derivatives are 10 and 11.
    assert!(
        xml.contains(r#"name="der(x)" valueReference="301""#),
        "{xml}"
    );
    assert!(
        xml.contains(r#"<Real unit="m/s" derivative="6"/>"#),
        "{xml}"
    );
    assert!(
        xml.contains(r#"<Real unit="m/s2" derivative="9"/>"#),
        "{xml}"
    );
    let derivatives = xml.split("<Derivatives>").nth(1).unwrap();
    let derivatives = derivatives.split("</Derivatives>").next().unwrap();
    assert_eq!(derivatives.matches("<Unknown").collect::<Vec<_>>().len(), 2);
    assert!(derivatives.contains(r#"index="10""#) && derivatives.contains(r#"index="11""#));
}

/// `$model`, a wrapper of the spring, steps as the spring does under the
/// variable table it has.
macro_rules! spring_under {
    ($model:ident) => {
        impl Model for $model {
            const INFO: ModelInfo = INFO;
            fn set_time(&mut self, time: f64) {
                self.0.set_time(time)
            }
            fn step_limits(&self) -> StepLimits {
                self.0.step_limits()
            }
            fn do_step(
                &mut self,
                time: f64,
                h: f64,
                event: &mut dyn FnMut(String),
            ) -> Result<(), String> {
                self.0.do_step(time, h, event)
            }
            fn hidden_state(&self, into: &mut Vec<f64>) {
                self.0.hidden_state(into)
            }
            fn set_hidden_state(&mut self, values: &[f64]) -> Result<(), String> {
                self.0.set_hidden_state(values)
            }
        }
    };
}

/// The spring with a second variable at value reference 0.
#[derive(Clone, Default)]
struct Clash(Spring);

/// Built by hand: the compiler refuses the clash in a `variables!` table.
static CLASHING: &[Variable<Clash>] = &[
    Variable::new(
        "k",
        0,
        Causality::Parameter,
        "Stiffness",
        Access::Real {
            get: |s: &Clash| s.0.k,
            set: Some(|s: &mut Clash, v| s.0.k = v),
        },
    )
    .unit("N/m"),
    Variable::new(
        "x",
        0,
        Causality::Output,
        "Position",
        Access::Real {
            get: |s: &Clash| s.0.x,
            set: None,
        },
    )
    .unit("m"),
];

impl Variables for Clash {
    fn variables() -> &'static [Variable<Self>] {
        CLASHING
    }
}

spring_under!(Clash);

#[test]
fn a_duplicate_value_reference_is_refused_when_the_table_is_built() {
    let why = "value reference 0 is used by both k and x";
    assert_eq!(Table::<Clash>::new().err().as_deref(), Some(why));
    assert_eq!(Slave::<Clash>::new(false).err().as_deref(), Some(why));
    assert_eq!(
        description::model_description::<Clash>().err().as_deref(),
        Some(why)
    );
    // The sound table passes, and its description lists every variable.
    let xml = description::model_description::<Spring>().unwrap();
    assert_eq!(xml.matches("<ScalarVariable").count(), VARIABLES.len());
    assert!(xml.contains(r#"<Boolean start="false"/>"#), "{xml}");
    assert!(xml.contains(r#"name="rising" valueReference="202" description="Moving up" causality="output" variability="discrete""#));
}

/// The spring with its position at a value reference the table cannot
/// index.
#[derive(Clone, Default)]
struct Far(Spring);

static FAR: &[Variable<Far>] = &[Variable::new(
    "x",
    fmu_export::VR_LIMIT,
    Causality::Output,
    "Position",
    Access::Real {
        get: |s: &Far| s.0.x,
        set: None,
    },
)
.unit("m")];

impl Variables for Far {
    fn variables() -> &'static [Variable<Self>] {
        FAR
    }
}

spring_under!(Far);

#[test]
fn a_value_reference_past_the_limit_is_refused_when_the_table_is_built() {
    let why = "x has value reference 65536; they must be below 65536";
    assert_eq!(Table::<Far>::new().err().as_deref(), Some(why));
    assert_eq!(Slave::<Far>::new(false).err().as_deref(), Some(why));
    // Below it, every reference the table lacks, in its gaps and past its
    // last, is unknown.
    let table = Table::<Spring>::new().unwrap();
    for vr in [4, 99, 101, 199, 203, 299, 1 << 15, u32::MAX] {
        assert!(table.get(vr).is_none(), "{vr}");
    }
    for v in VARIABLES {
        assert_eq!(table.get(v.vr).map(|t| t.name), Some(v.name));
    }
}

/// The spring under a table whose derivative rows are misdeclared.
macro_rules! misdeclared {
    ($model:ident, $table:ident, $s:ident, { $($rows:tt)* }) => {
        #[derive(Clone, Default)]
        struct $model(Spring);

        fmu_export::variables! {
            static $table: [$model] as $s;
            $($rows)*
        }

        spring_under!($model);
    };
}

misdeclared!(OfNothing, OF_NOTHING, s, {
    /// Position
    output x #200 (unit = "m") = s.0.x;
    /// Derivative of a value reference no row has
    local "der(w)" #301 (unit = "m/s", derivative = 999) = s.0.v;
});

misdeclared!(OfAParameter, OF_A_PARAMETER, s, {
    /// Stiffness
    parameter k #0 (unit = "N/m") = s.0.k;
    /// Derivative of a parameter
    local "der(k)" #301 (unit = "m/s", derivative = 0) = s.0.v;
});

misdeclared!(Twice, TWICE, s, {
    /// Position
    output x #200 (unit = "m") = s.0.x;
    /// Derivative of x
    local "der(x)" #301 (unit = "m/s", derivative = 200) = s.0.v;
    /// Derivative of x again
    local "der(x)'" #302 (unit = "m/s", derivative = 200) = s.0.v;
});

#[test]
fn a_derivative_row_must_be_of_a_calculated_real_of_its_own() {
    let refused = [
        Table::<OfNothing>::new().err(),
        Table::<OfAParameter>::new().err(),
        Table::<Twice>::new().err(),
    ];
    let wanted = [
        "der(w) is the derivative of value reference 999, which is not in the table",
        "der(k) is the derivative of k: both must be calculated Reals",
        "x has two derivatives, der(x) and der(x)'",
    ];
    for (got, want) in refused.iter().zip(wanted) {
        assert_eq!(got.as_deref(), Some(want));
    }
    // Without continuous states there is no Model Exchange instance.
    let why = Slave::<Clash>::instantiate(Interface::ModelExchange, false).err();
    assert!(why.is_some());
}
