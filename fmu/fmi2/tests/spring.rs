//! The glue on a model of its own: a mass on a spring, whose motion is known
//! in closed form, with a Real, an Integer and a Boolean of each causality.

use fmi2_export::{
    Access, Call, Causality, Fail, Mode, Model, ModelInfo, Slave, Snapshot, StepLimits, Table,
    Unit, Variable, description, si,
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

fmi2_export::variables! {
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
}

static UNITS: &[Unit] = &[si::M, si::N, si::N_PER_M, si::S];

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

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    fn set_start_time(&mut self, time: f64) {
        self.time = time;
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn step_limits(&self) -> StepLimits {
        StepLimits {
            resolution: 1e-9,
            longest: 1e3,
        }
    }

    fn do_step(&mut self, h: f64, _event: &mut dyn FnMut(String)) -> Result<(), String> {
        if self.time + h > self.breaks_after {
            return Err(format!("broke after {} s", self.breaks_after));
        }
        if !self.held {
            let w = self.omega();
            let (s, c) = (w * h).sin_cos();
            (self.x, self.v) = (c * self.x + s * self.v / w, -w * s * self.x + c * self.v);
        }
        self.time += h;
        self.steps += 1;
        Ok(())
    }

    fn hidden_state(&self) -> Vec<f64> {
        vec![self.x, self.v, self.time, self.steps as f64]
    }

    fn set_hidden_state(&mut self, values: &[f64]) -> Result<(), String> {
        let [x, v, time, steps] = values else {
            return Err("expected 4 values".into());
        };
        (self.x, self.v, self.time, self.steps) = (*x, *v, *time, *steps as i32);
        Ok(())
    }
}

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
    let t = s.model().time;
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
        Call::GetString | Call::SetString => s.no_strings(call, &[]),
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
        other => s.unsupported(other, "unsupported"),
    }
}

fn in_mode(mode: Mode) -> Slave<Spring> {
    let mut s = Slave::<Spring>::new(false).unwrap();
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

#[test]
fn every_call_is_refused_exactly_where_the_state_table_says() {
    for call in Call::ALL {
        for mode in Mode::ALL {
            let mut s = in_mode(mode);
            let result = invoke(&mut s, call);
            let refused_for_state = matches!(
                &result,
                Err(Fail::Refused(m)) if m.starts_with("not allowed in")
            );
            let allowed = call.allowed().contains(&mode);
            assert_eq!(
                refused_for_state,
                !allowed,
                "{} in {mode:?}: {result:?}",
                call.name()
            );
        }
    }
}

/// FMI 2.0's table of the Co-Simulation calling sequence (section 4.2.4),
/// written out by hand from the standard and restricted to the states this
/// slave can be in (it has no step in progress, failed or cancelled).
fn standard_table(call: Call) -> &'static [Mode] {
    use Mode::*;
    const ALL: &[Mode] = &[
        Instantiated,
        Initialization,
        StepComplete,
        Terminated,
        Error,
    ];
    const SET: &[Mode] = &[Instantiated, Initialization, StepComplete];
    const GET: &[Mode] = &[Initialization, StepComplete, Terminated, Error];
    match call {
        Call::SetDebugLogging | Call::Reset => ALL,
        Call::SetupExperiment | Call::EnterInitializationMode => &[Instantiated],
        Call::ExitInitializationMode => &[Initialization],
        Call::Terminate | Call::DoStep => &[StepComplete],
        Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => GET,
        Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => SET,
        Call::GetFMUstate
        | Call::SetFMUstate
        | Call::FreeFMUstate
        | Call::SerializedFMUstateSize
        | Call::SerializeFMUstate
        | Call::DeSerializeFMUstate => ALL,
        Call::GetDirectionalDerivative => GET,
        Call::SetRealInputDerivatives => SET,
        Call::GetRealOutputDerivatives => &[StepComplete, Terminated, Error],
        // Only while a step is in progress.
        Call::CancelStep => &[],
        Call::GetStatus
        | Call::GetRealStatus
        | Call::GetIntegerStatus
        | Call::GetBooleanStatus
        | Call::GetStringStatus => &[StepComplete, Terminated],
    }
}

#[test]
fn the_table_is_the_standards_but_for_two_stated_choices() {
    // Refused where the standard allows: an instance in the error state
    // has no state worth saving.
    let narrower = [(Call::GetFMUstate, Mode::Error)];
    // Allowed where the standard does not say: after a step broke, the
    // master may ask for the last successful time (the step's start).
    let wider = [
        (Call::GetStatus, Mode::Error),
        (Call::GetRealStatus, Mode::Error),
        (Call::GetIntegerStatus, Mode::Error),
        (Call::GetBooleanStatus, Mode::Error),
        (Call::GetStringStatus, Mode::Error),
    ];
    for call in Call::ALL {
        for mode in Mode::ALL {
            let standard = standard_table(call).contains(&mode);
            let expected =
                (standard && !narrower.contains(&(call, mode))) || wider.contains(&(call, mode));
            assert_eq!(
                call.allowed().contains(&mode),
                expected,
                "{} in {mode:?}",
                call.name()
            );
        }
    }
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

impl Model for Clash {
    const INFO: ModelInfo = INFO;
    fn variables() -> &'static [Variable<Self>] {
        CLASHING
    }
    fn set_start_time(&mut self, time: f64) {
        self.0.set_start_time(time)
    }
    fn time(&self) -> f64 {
        self.0.time
    }
    fn step_limits(&self) -> StepLimits {
        self.0.step_limits()
    }
    fn do_step(&mut self, h: f64, event: &mut dyn FnMut(String)) -> Result<(), String> {
        self.0.do_step(h, event)
    }
    fn hidden_state(&self) -> Vec<f64> {
        self.0.hidden_state()
    }
    fn set_hidden_state(&mut self, values: &[f64]) -> Result<(), String> {
        self.0.set_hidden_state(values)
    }
}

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
