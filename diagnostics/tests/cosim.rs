//! The master's inputs through the car's FMU.

use diagnostics::kernel::sim::cosim::{Fmu, RunSpec, Schedule};

fn ramp_run(input: &str) -> RunSpec {
    RunSpec {
        start_values: vec![("V".into(), 8.0)],
        inputs: vec![Schedule::ramp(input, (1.0, 8.0), (3.0, 25.0))],
        stop_time: 4.0,
        step: 0.01,
        channels: vec!["V".into(), "acc_corner1".into()],
    }
}

#[test]
fn a_scheduled_input_is_set_before_every_step_and_held_over_it() {
    let fmu = Fmu::open(&interop::fmu_path()).unwrap();
    let series = fmu.simulate(&ramp_run("V"), "ramp").unwrap();
    let speed = series.channel("V").unwrap();
    // Each sample follows a step, over which the speed at its start held.
    for (i, v) in speed.iter().enumerate().skip(1) {
        let t0 = series.time[i - 1];
        let expected = (8.0 + 17.0 * (t0 - 1.0) / 2.0).clamp(8.0, 25.0);
        assert!(
            (v - expected).abs() < 1e-9,
            "t = {}: V = {v}, not {expected}",
            t0
        );
    }
    assert_eq!((speed[0], speed[speed.len() - 1]), (8.0, 25.0));
}

#[test]
fn a_schedule_of_a_parameter_or_of_no_variable_is_refused_by_name() {
    let fmu = Fmu::open(&interop::fmu_path()).unwrap();
    let e = fmu.simulate(&ramp_run("M"), "p").unwrap_err().to_string();
    assert_eq!(e, "'M' is not a Real input of the FMU");
    let e = fmu
        .simulate(&ramp_run("nothing"), "n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("has no variable 'nothing'"), "{e}");
}

#[test]
fn a_stop_time_between_two_steps_ends_the_run_at_the_step_before_it() {
    let fmu = Fmu::open(&interop::fmu_path()).unwrap();
    let run = RunSpec {
        start_values: vec![],
        inputs: vec![],
        stop_time: 1.0,
        step: 0.0137,
        channels: vec!["acc_corner1".into()],
    };
    let series = fmu.simulate(&run, "odd").unwrap();
    assert_eq!(series.time.len(), 73);
    assert_eq!(series.time[72], 72.0 * 0.0137);
}
